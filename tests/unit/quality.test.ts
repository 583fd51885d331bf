import { describe, expect, it } from 'vitest';
import { QUALITY_LEVELS, QualityGovernor } from '../../web/scene/quality';

function feed(g: QualityGovernor, seconds: number, frames: number): number {
  let changes = 0;
  for (let i = 0; i < frames; i++) if (g.observe(seconds)) changes++;
  return changes;
}

describe('QualityGovernor', () => {
  it('steps down when frames are slow, one level per settle period', () => {
    const g = new QualityGovernor(30, 0, 20, 1.5);
    expect(feed(g, 1 / 10, 14)).toBe(0); // 1.4 s: still settling
    expect(feed(g, 1 / 10, 200)).toBe(QUALITY_LEVELS.length - 1);
    expect(g.current.name).toBe('lowest');
    expect(g.current.shadows).toBe(false);
  });

  it('steps up only when far under budget, and holds in between', () => {
    const g = new QualityGovernor(30, 3, 20, 0.5);
    expect(feed(g, 1 / 40, 500)).toBe(0);
    expect(feed(g, 1 / 120, 200)).toBeGreaterThan(0);
    expect(g.level).toBe(0);
  });

  it('judges slow frames after the settle time, not after a frame count only', () => {
    const g = new QualityGovernor(30, 0, 20, 1.5);
    expect(feed(g, 0.5, 25)).toBeGreaterThan(0); // 2 fps: down within about 12 s, not 45 frames per level
  });

  it('ignores tab switches and nonsense', () => {
    const g = new QualityGovernor(30, 1, 1, 0);
    for (const s of [0, -1, NaN, 5]) expect(g.observe(s)).toBe(false);
    expect(g.level).toBe(1);
  });
});
