/**
 * The core's pose layout, in one place. `RawSimulation.pose(i)` and `.poses(count)`
 * (`rust-core/wasm/src/simulation.rs`) give, per agent, `4 * joints + 3 + 3 * translated`
 * floats: each joint's local rotation as a quaternion `(x, y, z, w)`, in the character's joint
 * order (the hips first), then the hips position `(x, y, z)` in the character's root frame
 * (glTF's axes: x left, y up, z forward), then the local translation `(x, y, z)` (metres, the
 * file's scales folded in) of each of the simulation's translated joints
 * (`RawSimulation.translatedJoints()`: joints its clips move, and feet that are IK control bones,
 * which the foot lock puts at their legs' ankles; none for the default character). Several
 * agents' poses follow one another, agent 0 first.
 *
 * A `PoseBuffer` holds the core's copy (it does not copy it again) and reads it into quaternions
 * and positions given by the caller (three.js `Quaternion`, `Vector3`, or anything with the same
 * `set`), so posing a figure each frame allocates nothing here.
 */

/** Floats of one joint's rotation (a quaternion x, y, z, w). */
export const QUATERNION_FLOATS = 4;
/** Floats of the hips position (x, y, z), after the rotations. */
export const HIPS_FLOATS = 3;
/** Floats of one translated joint's local translation (x, y, z), after the hips. */
export const TRANSLATION_FLOATS = 3;

/** Floats of one agent's pose for a character of `joints` joints, `translated` of them translated. */
export function poseStride(joints: number, translated = 0): number {
  return QUATERNION_FLOATS * joints + HIPS_FLOATS + TRANSLATION_FLOATS * translated;
}

/** Where a joint's rotation goes (three's `Quaternion.set`). */
export interface QuaternionTarget {
  set(x: number, y: number, z: number, w: number): unknown;
}

/** Where the hips position or a joint's translation goes (three's `Vector3.set`). */
export interface PositionTarget {
  set(x: number, y: number, z: number): unknown;
}

const NONE: readonly number[] = [];

export class PoseBuffer {
  #floats: Float32Array = new Float32Array(0);
  #stride = 0;
  #count = 0;
  #translated: ArrayLike<number> = NONE;

  /**
   * Holds `floats`, the core's copy of the poses of `count` agents one after the other, whose
   * translated joints are `translated` (`RawSimulation.translatedJoints()`, kept, not copied). A
   * copy that is not `count` whole poses of at least one joint (the core gives none when an agent
   * has no pose) holds no pose at all.
   */
  assign(floats: Float32Array, count: number, translated: ArrayLike<number> = NONE): this {
    const stride = count > 0 ? floats.length / count : 0;
    const rotations = stride - HIPS_FLOATS - TRANSLATION_FLOATS * translated.length;
    const whole = Number.isInteger(stride) && rotations > 0 && rotations % QUATERNION_FLOATS === 0;
    this.#floats = floats;
    this.#stride = whole ? stride : 0;
    this.#count = whole ? count : 0;
    this.#translated = whole ? translated : NONE;
    return this;
  }

  /** How many agents' poses it holds. */
  get count(): number {
    return this.#count;
  }

  /** Joints per pose (0 when it holds none). */
  get jointCount(): number {
    const rotations = this.#stride - HIPS_FLOATS - TRANSLATION_FLOATS * this.#translated.length;
    return this.#stride > 0 ? rotations / QUATERNION_FLOATS : 0;
  }

  /** How many joints' translations each pose carries (0 when it holds none). */
  get translatedCount(): number {
    return this.#translated.length;
  }

  /** The joint whose translation is the `k`-th a pose carries. */
  translatedJoint(k: number): number {
    return this.#translated[k]!;
  }

  /** Floats per pose (`poseStride(jointCount, translatedCount)`; 0 when it holds none). */
  get stride(): number {
    return this.#stride;
  }

  /** Whether it holds the pose of `agent` (an index into the poses it was given). */
  has(agent: number): boolean {
    return agent >= 0 && agent < this.#count;
  }

  /** Sets `out` to the local rotation of `joint` in `agent`'s pose. */
  quaternion(agent: number, joint: number, out: QuaternionTarget): void {
    const f = this.#floats;
    const at = agent * this.#stride + QUATERNION_FLOATS * joint;
    out.set(f[at]!, f[at + 1]!, f[at + 2]!, f[at + 3]!);
  }

  /** Sets `out` to the hips position of `agent`'s pose (the character's root frame). */
  hips(agent: number, out: PositionTarget): void {
    const f = this.#floats;
    const at = (agent + 1) * this.#stride - HIPS_FLOATS - TRANSLATION_FLOATS * this.#translated.length;
    out.set(f[at]!, f[at + 1]!, f[at + 2]!);
  }

  /**
   * Sets `out` to the local translation of joint `translatedJoint(k)` in `agent`'s pose (relative
   * to its parent, in metres: the file's node scales are folded in, as the core reads them).
   */
  translation(agent: number, k: number, out: PositionTarget): void {
    const f = this.#floats;
    const at = (agent + 1) * this.#stride - TRANSLATION_FLOATS * (this.#translated.length - k);
    out.set(f[at]!, f[at + 1]!, f[at + 2]!);
  }
}
