/**
 * Holds the frame rate near a target on machines without a GPU (software WebGL) by stepping
 * through quality levels: pixel ratio, shadows, material and how many crowd agents are skinned. Pure logic: fed frame times, it says
 * which level to use; the stage applies it.
 */
export interface QualityLevel {
  name: string;
  pixelRatio: number;
  shadows: boolean;
  /** 'standard' is three's PBR material; 'lambert' is about twice as fast in SwiftShader. */
  material: 'standard' | 'lambert';
  /** Crowd agents drawn as skinned characters (the rest are instanced lower-detail figures). */
  skinnedAgents: number;
}

/** Best first. */
export const QUALITY_LEVELS: readonly QualityLevel[] = [
  { name: 'high', pixelRatio: 1.5, shadows: true, material: 'standard', skinnedAgents: 8 },
  { name: 'medium', pixelRatio: 1, shadows: true, material: 'lambert', skinnedAgents: 8 },
  { name: 'low', pixelRatio: 0.75, shadows: false, material: 'lambert', skinnedAgents: 4 },
  { name: 'lowest', pixelRatio: 0.5, shadows: false, material: 'lambert', skinnedAgents: 2 },
];

export class QualityGovernor {
  /** Index into QUALITY_LEVELS. */
  level: number;
  #smoothed: number;
  #framesSinceChange = 0;
  #secondsSinceChange = 0;

  constructor(
    readonly targetFps = 30,
    startLevel = 1,
    /** Frames to wait after a change before judging again (the change needs time to show)... */
    readonly settleFrames = 20,
    /** ...and seconds, so that at 2 fps it does not take half a minute per level. */
    readonly settleSeconds = 1.5,
  ) {
    this.level = startLevel;
    this.#smoothed = 1 / targetFps;
  }

  get current(): QualityLevel {
    return QUALITY_LEVELS[this.level]!;
  }

  get smoothedFrameSeconds(): number {
    return this.#smoothed;
  }

  /** Feeds one frame's wall time; returns true when the level changed. */
  observe(frameSeconds: number): boolean {
    if (!(frameSeconds > 0 && frameSeconds < 1)) return false; // tab switches, first frames
    this.#smoothed += 0.08 * (frameSeconds - this.#smoothed);
    this.#framesSinceChange++;
    this.#secondsSinceChange += frameSeconds;
    if (this.#framesSinceChange < this.settleFrames || this.#secondsSinceChange < this.settleSeconds) return false;
    const budget = 1 / this.targetFps;
    // Down when clearly over budget; up only when far under it, so it does not oscillate.
    if (this.#smoothed > budget * 1.15 && this.level < QUALITY_LEVELS.length - 1) return this.#change(+1);
    if (this.#smoothed < budget * 0.5 && this.level > 0) return this.#change(-1);
    return false;
  }

  #change(delta: number): boolean {
    this.level += delta;
    this.#framesSinceChange = 0;
    this.#secondsSinceChange = 0;
    this.#smoothed = 1 / this.targetFps;
    return true;
  }
}
