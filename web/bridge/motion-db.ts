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

/** What the core measured of a clip (`Classification` in `motion/classify.rs`). */
export interface ClipClassification {
  class: 'idle' | 'locomotion' | 'turn' | 'fall' | 'action';
  travel: string;
  directionDeg: number;
  speed: number;
  turnRate: number;
  why: string;
}

/** One clip of a build (`ClipOutcome` in `motion/build.rs`): used (intervals > 0) or left out with the reason. */
export interface ClipSummary {
  name: string;
  intervals: number;
  reason: string | undefined;
  classification: ClipClassification | undefined;
  /** Intervals of a kept clip left out because they travel another way than the clip. */
  offDirection: number;
  /**
   * A clip the build made (`motion/synthesize.rs`): its source clip, what was done (`kind`: a turn, a speed
   * variant, a start or stop from / to the idle `idle`, a turn on the spot), turn rate (deg/s), playback scale,
   * and the core's words for it (`what`).
   */
  synthesized:
    | { from: string; kind: SynthesizedKind; turnRateDeg: number; speedScale: number; idle: string | undefined; what: string }
    | undefined;
}

/** What the build did to make a clip (`SynthKind` in `motion/synthesize.rs`). */
export type SynthesizedKind = 'turn' | 'speed' | 'start' | 'stop' | 'turn_in_place';

/** The core's report of a build (`RawMotionDb.reportJson`). */
export interface BuildSummary {
  clips: ClipSummary[];
  notes: string[];
}

/** One file of a set: its name (the extension gives its kind) and bytes. */
export interface SourceFileBytes {
  name: string;
  bytes: Uint8Array;
}

/** A set of files as the binding takes them: names, the bytes end to end, and each file's length. */
export function packFiles(files: readonly SourceFileBytes[]): { names: string[]; bytes: Uint8Array; lengths: Uint32Array } {
  const total = files.reduce((n, f) => n + f.bytes.length, 0);
  const bytes = new Uint8Array(total);
  let at = 0;
  for (const f of files) {
    bytes.set(f.bytes, at);
    at += f.bytes.length;
  }
  return { names: files.map((f) => f.name), bytes, lengths: Uint32Array.from(files.map((f) => f.bytes.length)) };
}

type RawReport = {
  clips: {
    name: string;
    intervals: number;
    reason: string | null;
    off_direction: number;
    classification: { class: ClipClassification['class']; travel: string; direction_deg: number; speed: number; turn_rate: number; why: string } | null;
    synthesized: { from: string; kind: SynthesizedKind; turn_rate_deg: number; speed_scale: number; idle: string | null; what: string } | null;
  }[];
  notes: string[];
};

function readReport(json: string): BuildSummary {
  const r = JSON.parse(json) as RawReport;
  return {
    notes: r.notes,
    clips: r.clips.map((c) => ({
      name: c.name,
      intervals: c.intervals,
      reason: c.reason ?? undefined,
      offDirection: c.off_direction,
      classification: c.classification
        ? { class: c.classification.class, travel: c.classification.travel, directionDeg: c.classification.direction_deg, speed: c.classification.speed, turnRate: c.classification.turn_rate, why: c.classification.why }
        : undefined,
      synthesized: c.synthesized
        ? {
            from: c.synthesized.from,
            kind: c.synthesized.kind,
            turnRateDeg: c.synthesized.turn_rate_deg,
            speedScale: c.synthesized.speed_scale,
            idle: c.synthesized.idle ?? undefined,
            what: c.synthesized.what,
          }
        : undefined,
    })),
  };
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

  /**
   * Builds one database from a set of files of one skeleton in the core (a GLB/glTF, a GLB plus
   * clip files of its rig, or BVH files; throws the core's Error, which names the first joint
   * that differs in a mismatched set). Its `summary` is the build report.
   */
  static buildSet(files: readonly SourceFileBytes[], k = 0, samples = 0): MotionDb {
    const { names, bytes, lengths } = packFiles(files);
    return new MotionDb(RawMotionDb.buildSet(names, bytes, lengths, k, samples));
  }

  /** The build report (undefined for a database loaded from JSON). */
  summary(): BuildSummary | undefined {
    const json = this.#live().reportJson();
    return json === undefined ? undefined : readReport(json);
  }

  /** Parent index of every joint (-1 for the root). */
  jointParents(): Int32Array {
    return this.#live().jointParents();
  }

  /** Bind translation of every joint relative to its parent, 3 numbers a joint (metres). */
  jointOffsets(): Float32Array {
    return this.#live().jointOffsets();
  }

  /** Bind rotation of every joint, `[x, y, z, w]` a joint. */
  jointRestRotations(): Float32Array {
    return this.#live().jointRestRotations();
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
