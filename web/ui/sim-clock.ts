/**
 * The one clock of the page (three.js examples style): each frame turns the real time elapsed
 * into one simulation delta, with pause, single step and a time scale of 0.25x to 4x.
 */

/** The speeds offered, slowest first. */
export const TIME_SCALES = [0.25, 0.5, 1, 2, 4] as const;
/** The step taken by "single step", s (one frame at 60 Hz). */
export const SINGLE_STEP_S = 1 / 60;
/** Real time longer than this between frames (a background tab) counts as this, s. */
export const MAX_FRAME_S = 0.1;

export class SimClock {
  paused = false;
  #scaleIndex = TIME_SCALES.indexOf(1);
  #pendingSteps = 0;

  get timeScale(): number {
    return TIME_SCALES[this.#scaleIndex] ?? 1;
  }

  /** The simulation seconds to advance for `realSeconds` of wall time. */
  advance(realSeconds: number): number {
    if (this.paused) {
      if (this.#pendingSteps === 0) return 0;
      this.#pendingSteps--;
      return SINGLE_STEP_S;
    }
    const real = Number.isFinite(realSeconds) ? Math.min(Math.max(realSeconds, 0), MAX_FRAME_S) : 0;
    return real * this.timeScale;
  }

  togglePause(): void {
    this.paused = !this.paused;
    this.#pendingSteps = 0;
  }

  /** Pauses, and advances exactly one step on the next frame. */
  stepOnce(): void {
    this.paused = true;
    this.#pendingSteps++;
  }

  faster(): void {
    this.#scaleIndex = Math.min(this.#scaleIndex + 1, TIME_SCALES.length - 1);
  }

  slower(): void {
    this.#scaleIndex = Math.max(this.#scaleIndex - 1, 0);
  }

  setTimeScale(scale: number): void {
    const i = TIME_SCALES.indexOf(scale as (typeof TIME_SCALES)[number]);
    if (i >= 0) this.#scaleIndex = i;
  }
}
