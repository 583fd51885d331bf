import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { MAX_CROWD, seededRandom, withCrowd } from '../../web/scene-doc/crowd-layout';
import { DEFAULT_SCENE, type SceneDoc } from '../../web/share/scene-doc';
import { densityOf } from '../../web/ui/planner-panel';

const scene = (): SceneDoc => JSON.parse(JSON.stringify(DEFAULT_SCENE)) as SceneDoc;
const dist = (a: readonly number[], b: readonly number[]): number => Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!);

describe('crowd layout', () => {
  it('gives the scene n agents with seeded starts and goals, the same for the same seed', () => {
    const doc = scene();
    const a = withCrowd(doc, 12, 7);
    expect(a.agents).toHaveLength(12);
    expect(withCrowd(doc, 12, 7)).toEqual(a);
    expect(withCrowd(doc, 12, 8).agents).not.toEqual(a.agents);
    expect(doc.agents).toBeUndefined(); // the original is untouched
    expect(withCrowd(a, 0, 7).agents).toBeUndefined();
    expect(withCrowd(doc, 10_000, 1).agents!.length).toBeLessThanOrEqual(MAX_CROWD);
  });

  it('keeps starts and goals clear of the obstacles and of each other, each facing its goal', () => {
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 40 }), fc.integer({ min: 0, max: 2 ** 31 }), (n, seed) => {
        const doc = withCrowd(scene(), n, seed);
        const agents = doc.agents ?? [];
        const starts = [doc.agent.position, ...agents.map((a) => a.position)];
        const goals = [doc.goal, ...agents.map((a) => a.goal)];
        for (const pts of [starts, goals]) {
          for (let i = 0; i < pts.length; i++) {
            for (let j = i + 1; j < pts.length; j++) expect(dist(pts[i]!, pts[j]!)).toBeGreaterThan(1.7);
          }
        }
        for (const a of agents) {
          expect(dist(a.position, a.goal)).toBeGreaterThanOrEqual(6);
          for (const o of doc.obstacles ?? []) {
            if (o.shape === 'cylinder') {
              expect(dist(a.position, o.center)).toBeGreaterThan(o.radius + 0.8);
              expect(dist(a.goal, o.center)).toBeGreaterThan(o.radius + 0.8);
            }
          }
          const towards = (Math.atan2(a.goal[1] - a.position[1], a.goal[0] - a.position[0]) * 180) / Math.PI;
          expect(Math.abs(towards - a.heading_deg!)).toBeLessThanOrEqual(0.5);
        }
      }),
      { numRuns: 40 },
    );
  });

  it('seeded random numbers are in [0, 1) and repeat with the seed', () => {
    const r = seededRandom(3);
    const xs = Array.from({ length: 1000 }, () => r());
    expect(xs.every((x) => x >= 0 && x < 1)).toBe(true);
    const again = seededRandom(3);
    expect(Array.from({ length: 1000 }, () => again())).toEqual(xs);
    expect(new Set(xs).size).toBeGreaterThan(990);
  });

  it('picks the pure-RL planner by the scene density', () => {
    const doc = scene();
    expect(densityOf(doc)).toBe('sparse');
    const obstacles = (n: number): SceneDoc => ({ ...doc, obstacles: Array.from({ length: n }, () => ({ shape: 'cylinder' as const, center: [0, 0], radius: 1 })) });
    expect(densityOf(obstacles(8))).toBe('sparse');
    expect(densityOf(obstacles(16))).toBe('semi-cluttered');
    expect(densityOf(obstacles(28))).toBe('cluttered');
  });
});
