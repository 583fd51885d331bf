/**
 * The full simulation binding (agents walking with the fuzzy planner and the animation
 * controller): `Simulation` over `RawSimulation`, `WalkingCharacter` over `RawCharacter`, typed
 * by the generated bindings (`rust-core/wasm/src/simulation.rs`, `pure_rl.rs`). While a
 * character loads, the page walks `World`'s point agent straight to the goal. All numbers are
 * the core's: metres, seconds, degrees, ground plane `[x, y]`.
 */
import {
  RawCharacter,
  RawPureRlPlanner,
  RawSimulation,
  checkPlannerEngine as rawCheckPlannerEngine,
  defaultPlannerEngine as rawDefaultPlannerEngine,
  generateScene as rawGenerateScene,
  trainPureRl as rawTrainPureRl,
} from '../wasm-pkg/stride_wasm.js';
import { packFiles, type SourceFileBytes } from './motion-db';
import { sceneChangeOf, type AgentState, type SceneChange } from './core';
import { PoseBuffer } from './pose-buffer';

/** How a walk stands (`RawSimulation.outcome`). */
export type SimOutcome = 'running' | 'reached' | 'collision' | 'stuck' | 'timeout';

/** A seeded random layout of the paper's environments (`sparse`, `semi-cluttered`, `cluttered`), as scene JSON. */
export function generateScene(density: string, seed: bigint): string {
  return rawGenerateScene(density, seed);
}

/**
 * Trains the pure-RL baseline planner for `density` on the database `dbJson` (what `stride
 * train-pure-rl` makes from the same inputs) and returns its JSON; for the page's Web Worker.
 */
export function trainPureRl(dbJson: string, density: string, episodes: number, seed: bigint): string {
  return rawTrainPureRl(dbJson, density, episodes, seed);
}

/** One interval of a walking character's database, as the controller panel names it. */
export interface IntervalSummary {
  clip: string;
  speed: number;
  turnRate: number;
}

/** Why the interval played is not the chooser's pick (`policy`: it is), `Decision::reason` in the core. */
export type DecisionReason = 'policy' | 'safety' | 'progress' | 'arrival' | 'dead_end';

/**
 * The animation controller's last decision (`RawSimulation.decision`): the how-manyth it is, the
 * interval that ended, the chooser's own pick, the interval played and why they differ.
 */
export interface ControllerDecision {
  count: number;
  from: number;
  pick: number;
  played: number;
  reason: DecisionReason;
}

/** The controller's last choice among the ended interval's neighbours (`RawSimulation.controllerState`). */
export interface ControllerState {
  playing: number;
  /** The interval played at the last decision (undefined before the first). */
  chosen: number | undefined;
  neighbours: { id: number; weight: number; q: number | undefined }[];
}

/**
 * Checks an FLL engine as the fuzzy planner takes it: throws the core's Error for a broken one
 * (its message names the line: `planner engine: line 12: …`) or one lacking the variables the
 * planner reads (the message names them).
 */
export function checkPlannerEngine(fll: string): void {
  rawCheckPlannerEngine(fll);
}

/** The shipped engine the core walks with when given none (`public/engines/layered_nav.fll`). */
export function defaultPlannerEngine(): string {
  return rawDefaultPlannerEngine();
}

/** An agent's planner decision as the core used it (`RawSimulation.plannerDecision`). */
export interface PlannerDecision {
  /** Simulation time of the engine evaluation, s (NaN: the planner has not decided). */
  decidedAt: number;
  /** The layers' outputs as the planner read them (NaN for an engine with a single turn). */
  goalTurnDeg: number;
  avoidTurnDeg: number;
  mask: number;
  layerSpeedMps: number;
  /** The command after masking, the wall-following escape and the speed limits. */
  turnDeg: number;
  speedMps: number;
  wallFollowing: boolean;
  /** Clearance to the avoided obstacle before the planner's distance scaling, m. */
  clearanceM: number;
}

/** A character the core can walk: its motion database (clips attached) and its policy. */
export class WalkingCharacter {
  #raw: RawCharacter | undefined;

  /** Throws the core's Error (naming what is wrong) for a bad database, source or policy. */
  constructor(dbJson: string, source: Uint8Array | readonly SourceFileBytes[], policyJson: string) {
    if (source instanceof Uint8Array) {
      this.#raw = new RawCharacter(dbJson, source, policyJson);
    } else {
      const { names, bytes, lengths } = packFiles(source);
      this.#raw = RawCharacter.fromSet(dbJson, names, bytes, lengths, policyJson);
    }
  }

  get raw(): RawCharacter {
    if (!this.#raw) throw new Error('WalkingCharacter used after dispose()');
    return this.#raw;
  }

  get jointNames(): string[] {
    return this.raw.jointNames();
  }

  /** Interval `id` of its database: its clip's name, speed (m/s) and turn rate (deg/s); undefined past the end. */
  interval(id: number): IntervalSummary | undefined {
    const v = this.raw.intervalInfo(id);
    if (v.length < 5) return undefined;
    return { clip: this.raw.clipName(v[0]!) ?? `clip ${v[0]}`, speed: v[3]!, turnRate: v[4]! };
  }

  /** Its motion database as a `stride-motion-db` document (to train a pure-RL planner for it). */
  databaseJson(): string {
    return this.raw.databaseJson();
  }

  dispose(): void {
    this.#raw?.free();
    this.#raw = undefined;
  }
}

/** The pure-RL baseline planner of one density, checked against the character it drives. */
export class PureRlPlanner {
  #raw: RawPureRlPlanner | undefined;

  /** Throws the core's Error for a malformed planner or one trained on another database. */
  constructor(json: string, character: WalkingCharacter) {
    this.#raw = new RawPureRlPlanner(json, character.raw);
  }

  get raw(): RawPureRlPlanner {
    if (!this.#raw) throw new Error('PureRlPlanner used after dispose()');
    return this.#raw;
  }

  /** The environment it was trained in. */
  get density(): string {
    return this.raw.density();
  }

  get stateParameters(): number {
    return this.raw.stateParameters();
  }

  get tableEntries(): number {
    return this.raw.tableEntries();
  }

  dispose(): void {
    this.#raw?.free();
    this.#raw = undefined;
  }
}

/** The full simulation: agents walking with the fuzzy planner and the learned interval policy. */
export class Simulation {
  #raw: RawSimulation | undefined;
  /** The joints whose translations end each pose (`RawSimulation.translatedJoints`). */
  readonly translatedJoints: Uint32Array;

  /**
   * Throws the core's Error naming the field for a bad scene (or the line for a bad engine).
   * `engineFll` is the fuzzy planner's FLL engine (undefined: the shipped one). With `pureRl`
   * the baseline chooses the intervals instead of the fuzzy planner and the policy.
   */
  constructor(sceneJson: string, character: WalkingCharacter, pureRl?: PureRlPlanner, engineFll?: string) {
    this.#raw = new RawSimulation(sceneJson, character.raw, engineFll);
    this.translatedJoints = this.#raw.translatedJoints();
    if (pureRl) {
      try {
        this.#raw.usePureRl(pureRl.raw);
      } catch (e) {
        this.dispose();
        throw e;
      }
    }
  }

  get agentCount(): number {
    return this.#live().agentCount();
  }

  /** `[x, y, heading_deg]` of every agent, agent 0 first. */
  agentStates(): Float64Array {
    return this.#live().agentStates();
  }

  /**
   * The poses of agents `0..count` (at most every agent), read into `into`: one copy from the
   * core for all of them.
   */
  poses(count: number, into = new PoseBuffer()): PoseBuffer {
    const raw = this.#live();
    const n = Math.max(0, Math.min(count, raw.agentCount()));
    return into.assign(raw.poses(n), n, this.translatedJoints);
  }

  /** Shortest collision-free path for the agents' disk among the obstacles, m (NaN: none). */
  shortestPathLength(from: readonly [number, number], to: readonly [number, number]): number {
    return this.#live().shortestPathLength(from[0], from[1], to[0], to[1]);
  }

  /** `[desired_turn_deg, desired_speed_mps]` of the planner's last command to agent `i`. */
  command(i = 0): Float64Array {
    return this.#live().command(i);
  }

  /** Agent `i`'s planner engine inputs as last fed, in FLL order. */
  plannerInputs(i = 0): Float64Array {
    return this.#live().plannerInputs(i);
  }

  /** Agent `i`'s planner engine outputs as its last evaluation left them, in FLL order. */
  plannerOutputs(i = 0): Float64Array {
    return this.#live().plannerOutputs(i);
  }

  /** Agent `i`'s last planner decision (undefined: no such agent). */
  plannerDecision(i = 0): PlannerDecision | undefined {
    const d = this.#live().plannerDecision(i);
    if (d.length < 9) return undefined;
    return {
      decidedAt: d[0]!,
      goalTurnDeg: d[1]!,
      avoidTurnDeg: d[2]!,
      mask: d[3]!,
      layerSpeedMps: d[4]!,
      turnDeg: d[5]!,
      speedMps: d[6]!,
      wallFollowing: d[7] === 1,
      clearanceM: d[8]!,
    };
  }

  /** The simulation time of agent `i`'s last planner decision, s (NaN: it has not decided). */
  plannerDecidedAt(i = 0): number {
    return this.#live().plannerDecidedAt(i);
  }

  /** When agent `i`'s walk ended, simulation s (NaN while it walks). */
  endedAt(i = 0): number {
    return this.#live().endedAt(i);
  }

  /** Nearest surface point of each obstacle agent `i` perceived, `[x, y]` pairs. */
  perceivedPoints(i = 0): Float64Array {
    return this.#live().perceivedPoints(i);
  }

  /** Agent `i`'s last decision: the chooser's pick, the interval played and why they differ. */
  decision(i = 0): ControllerDecision | undefined {
    return (JSON.parse(this.#live().decision(i)) as ControllerDecision | null) ?? undefined;
  }

  /** Agent `i`'s playing interval and the neighbours of the last decision with their weights and Q-values. */
  controllerState(i = 0): ControllerState | undefined {
    const v = this.#live().controllerState(i);
    if (v.length < 3) return undefined;
    const k = v[2]!;
    const neighbours = Array.from({ length: k }, (_, j) => {
      const q = v[3 + 2 * k + j]!;
      return { id: v[3 + j]!, weight: v[3 + k + j]!, q: Number.isNaN(q) ? undefined : q };
    });
    return { playing: v[0]!, chosen: Number.isNaN(v[1]!) ? undefined : v[1]!, neighbours };
  }

  /** `[index, min x, min y, max x, max y]` of the obstacle agent `i` avoids, or empty. */
  perceivedObstacle(i = 0): Float64Array {
    return this.#live().perceivedObstacle(i);
  }

  #live(): RawSimulation {
    if (!this.#raw) throw new Error('Simulation used after dispose()');
    return this.#raw;
  }

  step(dt: number): void {
    this.#live().step(dt);
  }

  get time(): number {
    return this.#live().time();
  }

  agent(i = 0): AgentState {
    const s = this.#live().agentStates();
    return { x: s[3 * i] ?? 0, y: s[3 * i + 1] ?? 0, headingDeg: s[3 * i + 2] ?? 0 };
  }

  outcome(i = 0): SimOutcome {
    return this.#live().outcome(i) as SimOutcome;
  }

  setGoal(x: number, y: number): void {
    this.#live().setGoal(0, x, y);
  }

  /**
   * Takes an edited scene; the core decides what it changed, applies it and says which
   * (`World::apply_scene`). Throws the core's Error, changing nothing, for an invalid scene.
   */
  setScene(sceneJson: string): SceneChange {
    return sceneChangeOf(this.#live().setScene(sceneJson));
  }

  /**
   * Gives every agent the FLL engine `fll` from its next decision on, without restarting the
   * walk; restarts keep it. Throws the core's Error (the line of a fault, or the missing
   * variables) and the engine in force stays.
   */
  setEngine(fll: string): void {
    this.#live().setEngine(fll);
  }

  /** Agent `i`'s pose, read into `into` (as its only pose, index 0). */
  pose(i = 0, into = new PoseBuffer()): PoseBuffer {
    return into.assign(this.#live().pose(i), 1, this.translatedJoints);
  }

  /** What the planner and the animation controller last did, and the walk's measurements. */
  report(i = 0): Record<string, unknown> | null {
    return JSON.parse(this.#live().metrics(i)) as Record<string, unknown> | null;
  }

  /** `[x, y]` agent `i`'s planner aimed at, from its `report()` (empty when it has none). */
  plannerAim(i = 0): number[] {
    const planner = this.report(i)?.['planner'] as { aim?: unknown } | undefined;
    const aim = planner?.aim;
    return Array.isArray(aim) && aim.length === 2 && aim.every((v) => typeof v === 'number') ? (aim as number[]) : [];
  }

  dispose(): void {
    this.#raw?.free();
    this.#raw = undefined;
  }
}
