/**
 * The motion database of the core (`RawMotionDb`, typed by the generated bindings): intervals,
 * their K neighbours with the equation (2) costs and (3) weights, and poses sampled by the core
 * for the character.
 */
import { RawMotionDb } from '../wasm-pkg/stride_wasm.js';

/** 7 numbers per interval in `RawMotionDb.intervals()`: clip, start s, end s, speed m/s, turn rate deg/s, heading change deg, contact. */
export const INTERVAL_STRIDE = 7;
export const CONTACT_PHASES = ['left stance', 'right stance', 'double support', 'flight'] as const;

export interface IntervalInfo {
  id: number;
  clip: string;
  start: number;
  end: number;
  speed: number;
  turnRate: number;
  headingChange: number;
  contact: string;
}

export interface Neighbour {
  id: number;
  cost: number;
  weight: number;
}

/** A pose as the core samples it; `rotations` views the core's copy (4 numbers a joint). */
export interface Pose {
  rotations: Float32Array;
  root: [number, number, number];
  headingDeltaDeg: number;
}

export class MotionDb {
  readonly jointNames: string[];
  readonly clipNames: string[];
  readonly k: number;
  #raw: RawMotionDb | undefined;

  private constructor(raw: RawMotionDb) {
    this.#raw = raw;
    this.jointNames = raw.jointNames();
    this.clipNames = raw.clipNames();
    this.k = raw.k();
  }

  /** Builds a database from a character's clips in the core (throws the core's Error). */
  static build(bytes: Uint8Array, fileName: string, k = 0, samples = 0): MotionDb {
    return new MotionDb(RawMotionDb.build(bytes, fileName, undefined, k, samples));
  }

  /** A database document together with the file its clips come from. */
  static fromJson(json: string, sourceBytes: Uint8Array): MotionDb {
    return new MotionDb(RawMotionDb.fromJson(json, sourceBytes));
  }

  #live(): RawMotionDb {
    if (!this.#raw) throw new Error('MotionDb used after dispose()');
    return this.#raw;
  }

  get intervalCount(): number {
    return this.#live().intervalCount();
  }

  toJson(): string {
    return this.#live().toJson();
  }

  intervals(): IntervalInfo[] {
    const flat = this.#live().intervals();
    const out: IntervalInfo[] = [];
    for (let i = 0; i + INTERVAL_STRIDE <= flat.length; i += INTERVAL_STRIDE) {
      out.push({
        id: i / INTERVAL_STRIDE,
        clip: this.clipNames[flat[i]!] ?? `clip ${flat[i]}`,
        start: flat[i + 1]!,
        end: flat[i + 2]!,
        speed: flat[i + 3]!,
        turnRate: flat[i + 4]!,
        headingChange: flat[i + 5]!,
        contact: CONTACT_PHASES[flat[i + 6]!] ?? 'unknown',
      });
    }
    return out;
  }

  /** The K neighbours of `interval`, nearest first. */
  neighbours(interval: number): Neighbour[] {
    const raw = this.#live();
    const ids = raw.neighborIds();
    const costs = raw.neighborCosts();
    const weights = raw.neighborWeights();
    const out: Neighbour[] = [];
    for (let j = interval * this.k; j < (interval + 1) * this.k && j < ids.length; j++) {
      out.push({ id: ids[j]!, cost: costs[j]!, weight: weights[j]! });
    }
    return out;
  }

  /** `samplePose`: `4 * joints` rotation components (x, y, z, w), then root x, y, z and heading change (deg). */
  pose(interval: number, t: number): Pose {
    const flat = this.#live().samplePose(interval, t);
    const n = this.jointNames.length * 4;
    return {
      rotations: flat.subarray(0, n),
      root: [flat[n] ?? 0, flat[n + 1] ?? 0, flat[n + 2] ?? 0],
      headingDeltaDeg: flat[n + 3] ?? 0,
    };
  }

  dispose(): void {
    this.#raw?.free();
    this.#raw = undefined;
  }
}
