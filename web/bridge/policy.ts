/**
 * The animation controller's policy and trainer (`RawPolicy`, `RawTrainer` in
 * `rust-core/wasm/src/policy.rs`), typed. Both take the motion database as its JSON document.
 */
import { rawExport, unavailable } from './optional';

export interface RawPolicyApi {
  free(): void;
  /** The interval to play after `interval`; -1 when there is none. */
  chooseNext(interval: number, speedErrorMps: number, headingErrorDeg: number): number;
  /** The policy and the three baselines on held-out command sequences (JSON). */
  evaluate(sequences: number): string;
  intervals(): number;
}
type RawPolicyCtor = new (dbJson: string, policyJson: string) => RawPolicyApi;

export interface RawTrainerApi {
  free(): void;
  /** Runs up to `n` more episodes; returns the fraction done in [0, 1]. */
  trainEpisodes(n: number): number;
  isDone(): boolean;
  episodesDone(): number;
  episodesTotal(): number;
  /** The learning-curve points so far, flattened, `RawTrainer.curveColumns()` values each. */
  curve(): Float64Array;
  curveCsv(): string;
  policyJson(): string;
}
export type RawTrainerCtor = (new (dbJson: string, seed: bigint, episodes: number, algorithm: string) => RawTrainerApi) & {
  curveColumns(): number;
};

/** Checks a policy against the database with the core; throws the core's Error. */
export function corePolicy(dbJson: string, policyJson: string): RawPolicyApi {
  const Ctor = rawExport<RawPolicyCtor>('RawPolicy');
  if (!Ctor) throw new Error(unavailable('RawPolicy'));
  return new Ctor(dbJson, policyJson);
}

export function coreTrainer(): RawTrainerCtor {
  const Ctor = rawExport<RawTrainerCtor>('RawTrainer');
  if (!Ctor) throw new Error(unavailable('RawTrainer'));
  return Ctor;
}

/** One learning-curve point, as the trainer reports it. */
export interface CurvePoint {
  episode: number;
  meanReward: number;
  headingErrorDeg: number;
  speedErrorMps: number;
  transitionCost: number;
  epsilon: number;
  sampledStates: number;
}

/** Unpacks the trainer's flat curve (episode, reward, heading error, speed error, cost, epsilon, states). */
export function curvePoints(flat: ArrayLike<number>, columns: number): CurvePoint[] {
  const points: CurvePoint[] = [];
  if (columns < 7) return points;
  for (let k = 0; k + columns <= flat.length; k += columns) {
    points.push({
      episode: flat[k]!,
      meanReward: flat[k + 1]!,
      headingErrorDeg: flat[k + 2]!,
      speedErrorMps: flat[k + 3]!,
      transitionCost: flat[k + 4]!,
      epsilon: flat[k + 5]!,
      sampledStates: flat[k + 6]!,
    });
  }
  return points;
}
