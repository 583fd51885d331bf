/**
 * The animation controller's policy and trainer (`RawPolicy`, `RawTrainer` in
 * `rust-core/wasm/src/policy.rs`, typed by the generated bindings). Both take the motion
 * database as its JSON document.
 */
import { RawPolicy, RawTrainer } from '../wasm-pkg/stride_wasm.js';

export type { RawPolicy, RawTrainer };

/** Checks a policy against the database with the core; throws the core's Error. */
export function corePolicy(dbJson: string, policyJson: string): RawPolicy {
  return new RawPolicy(dbJson, policyJson);
}

/**
 * A trainer of the database `dbJson` (`episodes` 0: the core's default; `algorithm` `q` or
 * `sarsa`); throws the core's Error.
 */
export function coreTrainer(dbJson: string, seed: bigint, episodes: number, algorithm: string): RawTrainer {
  return new RawTrainer(dbJson, seed, episodes, algorithm);
}

/** Numbers per point of `RawTrainer.curve()` (see `curvePoints`). */
export function curveColumns(): number {
  return RawTrainer.curveColumns();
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
