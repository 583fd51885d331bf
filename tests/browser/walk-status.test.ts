/**
 * The status line and the metrics tell the core's own time: one walk reads the same at 1x and at
 * 4x (the page's clock hands the core 4 frames' worth of time per frame at 4x, so the frame that
 * notices the end lands up to 4 fixed steps later than the step that ended the walk).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../web/bridge/core';
import { WalkingCharacter } from '../../web/bridge/simulation';
import { SimSession } from '../../web/sim/session';
import { DEFAULT_SCENE } from '../../web/share/scene-doc';
import { metricsOf, walkStatus } from '../../web/ui/walk-readouts';
import { publicFile } from './public-file';

let walking: WalkingCharacter | undefined;

beforeAll(async () => {
  await loadCore();
  const [glb, db, policy] = await Promise.all(['models/character.glb', 'motion/default-db.json', 'policies/default-policy.json'].map((p) => publicFile(p)));
  if (!glb || !db || !policy) return;
  walking = new WalkingCharacter(await db.text(), new Uint8Array(await glb.arrayBuffer()), await policy.text());
}, 60_000);

/** Walks the default scene with frames of `frameS` of wall time at `scale`, until it ends. */
function walkAt(scale: number, frameS: number): { status: string; time: number | undefined; coreEnd: number } {
  const session = new SimSession(DEFAULT_SCENE, walking);
  const clock = { paused: false, timeScale: scale };
  for (let frame = 0; frame < 60 * 120 && session.outcome === 'running'; frame++) session.step(frameS * scale);
  const result = { status: walkStatus(session, undefined, clock), time: metricsOf(session).time_s, coreEnd: session.simulation!.endedAt(0) };
  session.dispose();
  return result;
}

describe('walk status', () => {
  it('says the same end time at 1x and 4x, at 60 and 37 frames a second: the core s', (ctx) => {
    if (!walking) return ctx.skip();
    const normal = walkAt(1, 1 / 60);
    expect(normal.status).toMatch(/^(reached the goal in|collision at|stuck at) \d+\.\d s/);
    expect(Number.isFinite(normal.coreEnd)).toBe(true);
    expect(normal.status).toContain(`${normal.coreEnd.toFixed(1)} s`);
    for (const [scale, frame] of [
      [4, 1 / 60],
      [4, 1 / 37],
      [0.25, 1 / 60],
      [2, 1 / 23],
    ] as const) {
      const other = walkAt(scale, frame);
      expect(other.status, `${scale}x at ${(1 / frame).toFixed(0)} fps`).toBe(normal.status);
      expect(other.time, 'the metrics panel time').toBe(normal.coreEnd);
      expect(other.coreEnd).toBe(normal.coreEnd);
    }
  }, 120_000);
});
