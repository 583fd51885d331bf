/**
 * The cost of the page's frames: the JavaScript of each frame split into core steps, figures
 * and the render call (the frame-cost benchmark reads the last frame's), smoothed for the
 * `#fps` readout, which also shows the frame rate once a second.
 */
import { byId } from './dom';

/** One frame's JavaScript, ms, and the 60 Hz steps it advanced. */
export interface FrameSplit {
  stepMs: number;
  figuresMs: number;
  renderMs: number;
  steps: number;
}

export class FrameMeter {
  /** Milliseconds of JavaScript per frame (core step + figure update + render call), smoothed. */
  jsFrameMs = 0;
  /** The same for the last frame alone, unsmoothed (the frame-cost benchmark takes medians). */
  lastJsFrameMs = 0;
  readonly lastFrameSplit: FrameSplit = { stepMs: 0, figuresMs: 0, renderMs: 0, steps: 0 };
  #frames = 0;
  #since = performance.now();

  /**
   * Takes one frame's times (`performance.now()` before the step, after it, after the figures,
   * after the render call) and the simulated seconds `dt` it advanced.
   */
  record(t0: number, t1: number, t2: number, t3: number, dt: number): void {
    this.lastJsFrameMs = t3 - t0;
    Object.assign(this.lastFrameSplit, { stepMs: t1 - t0, figuresMs: t2 - t1, renderMs: t3 - t2, steps: Math.round(dt * 60) });
    this.jsFrameMs += 0.1 * (this.lastJsFrameMs - this.jsFrameMs);
  }

  /** Counts the frame shown at `now`; once a second, writes the rate and cost into `#fps`. */
  tick(now: number, qualityName: string): void {
    this.#frames++;
    if (now - this.#since < 1000) return;
    const fps = (this.#frames * 1000) / (now - this.#since);
    this.#frames = 0;
    this.#since = now;
    const el = byId('fps');
    el.textContent = `${fps.toFixed(0)} fps · js ${this.jsFrameMs.toFixed(2)} ms · ${qualityName}`;
    el.dataset.fps = fps.toFixed(1);
    el.dataset.jsMs = this.jsFrameMs.toFixed(3);
  }
}
