/**
 * The simulation of the page: the current scene document and the core's simulation made from
 * it — the full one (`Simulation`: the character walking with the fuzzy planner and the learned
 * policy) once a character is ready, else a point agent walking straight to the goal (`World`)
 * while it loads. Edits arrive as new documents; the core decides what each changed
 * (`setScene`) and this keeps the page's own bookkeeping (the clock, agent 0's leg) in step.
 */
import { World, type AgentState, type SceneChange } from '../bridge/core';
import { checkPlannerEngine, defaultPlannerEngine, Simulation, type PureRlPlanner, type SimOutcome, type WalkingCharacter } from '../bridge/simulation';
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

export class SimSession {
  #doc: SceneDoc;
  #world: World | Simulation;
  readonly character: WalkingCharacter | undefined;
  /** The pure-RL baseline chooses the intervals instead of planner and policy, when set. */
  readonly pureRl: PureRlPlanner | undefined;
  #leg: Leg;
  /** When agent 0's walk ended (reached, collision, stuck), s; undefined while it walks. */
  #endedAt: number | undefined;

  /** The fuzzy planner's FLL engine (undefined: the shipped one); kept by restarts. */
  #engine: string | undefined;

  /** Throws the core's Error (naming the field, or the engine's line) if the scene or engine is invalid. */
  constructor(doc: SceneDoc, character?: WalkingCharacter, pureRl?: PureRlPlanner, engineFll?: string) {
    this.character = character;
    this.pureRl = character ? pureRl : undefined;
    this.#engine = engineFll;
    this.#world = this.#build(doc);
    this.#doc = cloneScene(doc);
    this.#leg = { from: [...doc.agent.position], walkedBefore: 0 };
  }

  #build(doc: SceneDoc): World | Simulation {
    const json = JSON.stringify(doc);
    return this.character ? new Simulation(json, this.character, this.pureRl, this.#engine) : new World(json);
  }

  /** The fuzzy planner's FLL engine in force (undefined: the shipped one). */
  get engine(): string | undefined {
    return this.#engine;
  }

  /**
   * Makes `fll` the fuzzy planner's engine (undefined: the shipped one) from the next decision
   * on, without restarting the walk. Throws the core's Error (the line of a fault, or the
   * variables it lacks) and the engine in force stays.
   */
  setEngine(fll: string | undefined): void {
    const sim = this.simulation;
    if (fll === undefined) {
      if (sim) sim.setEngine(defaultPlannerEngine());
    } else if (sim) sim.setEngine(fll);
    else checkPlannerEngine(fll); // the point agent has no planner: the engine waits for the character
    this.#engine = fll;
  }

  /** `fuzzy+RL`, `pure-RL` or `point agent` (before a character is ready). */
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

  /**
   * When agent 0's walk (this leg) ended, s; undefined while it walks. The core's own time of
   * the step that ended it (the same at every speed and frame rate); the point agent's is the
   * time its step was noticed.
   */
  get endedAt(): number | undefined {
    const sim = this.simulation;
    if (!sim) return this.#endedAt;
    const t = sim.endedAt(0);
    return Number.isFinite(t) ? t : undefined;
  }

  #walked(): number {
    const r = this.simulation?.report(0) as { path_length_m?: number } | null | undefined;
    return r?.path_length_m ?? 0;
  }

  /** The full simulation, when a character walks (not the point agent alone). */
  get simulation(): Simulation | undefined {
    return this.#world instanceof Simulation ? this.#world : undefined;
  }

  get doc(): SceneDoc {
    return this.#doc;
  }

  get time(): number {
    return this.#world.time;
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
    this.#startLeg([...this.#doc.agent.position], 0);
  }

  /**
   * Takes an edited scene; the core says what it changed and applies it: moved goals are
   * walked to from where the agents are, new obstacles are walked among from where they are, a
   * moved start (or another crowd) starts the walk again at time 0. Returns the change. Throws
   * the core's Error if the edited scene is invalid (the previous one stays).
   */
  applyScene(next: SceneDoc): SceneChange {
    const here = this.#world.agent();
    const walked = this.#walked();
    const change = this.#world.setScene(JSON.stringify(next)); // throws before anything changes
    const goalMoved = this.#doc.goal[0] !== next.goal[0] || this.#doc.goal[1] !== next.goal[1];
    if (change === 'restart') {
      this.#startLeg([...next.agent.position], 0);
    } else if (goalMoved) {
      this.#startLeg([here.x, here.y], walked);
    } else if (change === 'obstacles') {
      this.#leg.shortest = undefined; // the same leg, another shortest path
    }
    this.#doc = cloneScene(next);
    return change;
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
