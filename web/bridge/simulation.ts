/**
 * What the page expects of the full simulation binding (agents walking with the fuzzy planner and
 * the animation controller), which lands last. The page uses `RawWorld` (the thin-slice point
 * agent) until a build has this; `simulationAvailable()` tells which.
 *
 * Proposed shape, all numbers from the core (metres, seconds, degrees, ground plane [x, y]):
 */
import { rawExport } from './optional';

export type SimOutcome = 'running' | 'reached' | 'collision' | 'stuck' | 'timeout';

export interface RawSimulationApi {
  free(): void;
  /** Advances by `dt` seconds (the core subdivides into its fixed step). */
  step(dt: number): void;
  time(): number;
  agentCount(): number;
  /** `[x, y, heading_deg]` per agent. */
  agentStates(): Float64Array;
  outcome(agent: number): SimOutcome;
  setGoal(agent: number, x: number, y: number): void;
  /** Replaces obstacles (and goals) of a running simulation, keeping the agents where they are. */
  setScene(sceneJson: string): void;
  /** Joint names of the character the poses are for, in pose order. */
  jointNames(): string[];
  /** The pose of one agent: `4 * joints` local rotations (x, y, z, w), root position x, y, z. */
  pose(agent: number): Float32Array;
  /** The planner's engine inputs as last fed (FLL order), for the membership plots. */
  plannerInputs(agent: number): Float64Array;
  /** `[desired_turn_deg, desired_speed_mps]` */
  command(agent: number): Float64Array;
  /** Nearest surface point of each perceived obstacle, `[x, y]` pairs. */
  perceivedPoints(agent: number): Float64Array;
  /** `[playing, chosen, k, neighbour ids..., weights..., q values...]` */
  controllerState(agent: number): Float64Array;
  /** `{time_s, distance_m, path_length_ratio, transitions, foot_skate_mm_per_frame}` as JSON. */
  metrics(agent: number): string;
}

export function simulationAvailable(): boolean {
  return rawExport('RawSimulation') !== undefined;
}
