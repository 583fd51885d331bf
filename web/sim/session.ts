/**
 * The simulation of the page: the current scene document and the core's simulation made from
 * it — the full one (`Simulation`: the character walking with the fuzzy planner and the learned
 * policy) once a character is ready, else the thin-slice point agent (`World`). Edits arrive as
 * new documents; goals and obstacles go to the running simulation, a moved start restarts it.
 */
import { World, type AgentState } from '../bridge/core';
import { Simulation, type PureRlPlanner, type SimOutcome, type WalkingCharacter } from '../bridge/simulation';
import { cloneScene, type SceneDoc } from '../share/scene-doc';

export type Outcome = SimOutcome;

/**
 * One leg of agent 0's walk: from where it stood when it was given its goal (the start, or where
 * it was when the goal was moved) with how far it had walked by then. The path-length ratio is
 * what it walked on this leg over the shortest collision-free path of the leg.
 */
interface Leg {
  from: [number, number];
  walkedBefore: number;
  /** The shortest path's length, computed once per leg when first asked for (NaN: no path). */
  shortest?: number;
}

/**
 * What an edit of the scene changed, for `SimSession.applyScene`:
 * - `goal`: only agent 0's goal;
 * - `in-place`: obstacles or goals, which the running full simulation takes (`setScene`);
 * - `restart`: agent 0's start or the crowd's starts: the walk starts again;
 * - `rebuild`: obstacles of the point agent's World, rebuilt where the agent stands.
 */
export type SceneChange = { kind: 'goal' } | { kind: 'in-place'; goalMoved: boolean } | { kind: 'restart' } | { kind: 'rebuild' };

/**
 * What changed from `prev` to `next`, worked out by the page by comparing the two documents;
 * `inPlace`: the running simulation can take new obstacles and goals (the full one can).
 *
 * This is the one place the page guesses: once the core's `set_scene` says what it changed,
 * its answer replaces this comparison here and `applyScene` stays as it is.
 */
export function sceneChange(prev: SceneDoc, next: SceneDoc, inPlace: boolean): SceneChange {
  if (JSON.stringify({ ...prev, goal: null }) === JSON.stringify({ ...next, goal: null })) return { kind: 'goal' };
  // The crowd's starts: other agents' goals go to the running simulation like agent 0's.
  const starts = (d: SceneDoc): string => JSON.stringify((d.agents ?? []).map((a) => [a.position, a.heading_deg ?? 0]));
  const sameStarts = JSON.stringify(prev.agent) === JSON.stringify(next.agent) && starts(prev) === starts(next);
  const goalMoved = prev.goal[0] !== next.goal[0] || prev.goal[1] !== next.goal[1];
  if (sameStarts && inPlace) return { kind: 'in-place', goalMoved };
  return sameStarts ? { kind: 'rebuild' } : { kind: 'restart' };
}

export class SimSession {
  #doc: SceneDoc;
  #world: World | Simulation;
  readonly character: WalkingCharacter | undefined;
  /** The pure-RL baseline chooses the intervals instead of planner and policy, when set. */
  readonly pureRl: PureRlPlanner | undefined;
  /** Simulated time before the current World was built (edits that rebuild it keep the clock). */
  #timeOffset = 0;
  #leg: Leg;
  /** When agent 0's walk ended (reached, collision, stuck), s; undefined while it walks. */
  #endedAt: number | undefined;

  /** Throws the core's Error (naming the field) if the scene is invalid. */
  constructor(doc: SceneDoc, character?: WalkingCharacter, pureRl?: PureRlPlanner) {
    this.character = character;
    this.pureRl = character ? pureRl : undefined;
    this.#world = this.#build(doc);
    this.#doc = cloneScene(doc);
    this.#leg = { from: [...doc.agent.position], walkedBefore: 0 };
  }

  #build(doc: SceneDoc): World | Simulation {
    const json = JSON.stringify(doc);
    return this.character ? new Simulation(json, this.character, this.pureRl) : new World(json);
  }

  /** `fuzzy+RL`, `pure-RL` or `point agent` (the thin slice, before a character is ready). */
  get plannerName(): string {
    if (!this.character) return 'point agent';
    return this.pureRl ? 'pure-RL' : 'fuzzy+RL';
  }

  /**
   * Agent 0's path-length ratio once it has reached its goal: walked over the shortest
   * collision-free path of the current leg (undefined while walking, or with no path).
   */
  pathLengthRatio(walked: number | undefined): number | undefined {
    const sim = this.simulation;
    if (!sim || this.outcome !== 'reached' || walked === undefined) return undefined;
    this.#leg.shortest ??= sim.shortestPathLength(this.#leg.from, this.#doc.goal);
    const shortest = this.#leg.shortest;
    // A leg shorter than the goal radius (a goal dropped on the agent) has no meaningful ratio.
    if (!(shortest > 0.5)) return undefined;
    return (walked - this.#leg.walkedBefore) / shortest;
  }

  #startLeg(from: [number, number], walkedBefore: number): void {
    this.#leg = { from, walkedBefore };
    this.#endedAt = undefined;
  }

  /** When agent 0's walk (this leg) ended, s; undefined while it walks. */
  get endedAt(): number | undefined {
    return this.#endedAt;
  }

  #walked(): number {
    const r = this.simulation?.report(0) as { path_length_m?: number } | null | undefined;
    return r?.path_length_m ?? 0;
  }

  /** The full simulation, when this session walks a character. */
  get simulation(): Simulation | undefined {
    return this.#world instanceof Simulation ? this.#world : undefined;
  }

  get doc(): SceneDoc {
    return this.#doc;
  }

  get time(): number {
    return this.#timeOffset + this.#world.time;
  }

  get outcome(): Outcome {
    if (this.#world instanceof Simulation) return this.#world.outcome();
    return this.#world.reached ? 'reached' : 'running';
  }

  agent(): AgentState {
    return this.#world.agent();
  }

  step(dt: number): void {
    if (!(dt > 0)) return;
    this.#world.step(dt);
    if (this.#endedAt === undefined && this.outcome !== 'running') this.#endedAt = this.time;
  }

  /** Starts the walk again from the scene's start. */
  reset(): void {
    this.#replaceWorld(this.#doc);
    this.#timeOffset = 0;
    this.#startLeg([...this.#doc.agent.position], 0);
  }

  /**
   * Takes an edited scene. A new goal is given to the running world. Moving the start (or
   * another crowd) restarts the walk. Other edits (obstacles) go to the running full
   * simulation; the point agent's World has no call for them, so a new one is built with the
   * agent where it stands now, and the clock kept. Throws the core's Error if the edited scene
   * is invalid (the previous one stays).
   */
  applyScene(next: SceneDoc): void {
    const change = sceneChange(this.#doc, next, this.#world instanceof Simulation);
    if (change.kind === 'goal') {
      const a = this.#world.agent();
      this.#startLeg([a.x, a.y], this.#walked());
      this.#world.setGoal(next.goal[0], next.goal[1]);
    } else if (change.kind === 'in-place' && this.#world instanceof Simulation) {
      this.#world.setScene(JSON.stringify(next)); // throws before anything changes
      if (change.goalMoved) {
        const a = this.#world.agent();
        this.#startLeg([a.x, a.y], this.#walked());
      } else {
        this.#leg.shortest = undefined; // the obstacles changed: the same leg, another shortest path
      }
    } else if (change.kind === 'restart') {
      this.#replaceWorld(next);
      this.#timeOffset = 0;
      this.#startLeg([...next.agent.position], 0);
    } else {
      const a = this.#world.agent();
      const time = this.time;
      const here = cloneScene(next);
      here.agent = { position: [a.x, a.y], heading_deg: a.headingDeg };
      this.#replaceWorld(here);
      this.#timeOffset = time;
    }
    this.#doc = cloneScene(next);
  }

  #replaceWorld(doc: SceneDoc): void {
    const world = this.#build(doc); // throws before anything changes
    this.#world.dispose();
    this.#world = world;
  }

  dispose(): void {
    this.#world.dispose();
  }
}
