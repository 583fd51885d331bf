import { describe, expect, it } from 'vitest';
import { MAX_FRAME_S, SINGLE_STEP_S, SimClock, TIME_SCALES } from '../../web/ui/sim-clock';

describe('SimClock', () => {
  it('scales real time and clamps long frames', () => {
    const c = new SimClock();
    expect(c.advance(0.016)).toBeCloseTo(0.016, 12);
    c.faster();
    expect(c.timeScale).toBe(2);
    expect(c.advance(0.016)).toBeCloseTo(0.032, 12);
    expect(c.advance(5)).toBeCloseTo(MAX_FRAME_S * 2, 12);
    expect(c.advance(NaN)).toBe(0);
    expect(c.advance(-1)).toBe(0);
  });

  it('stays within 0.25x to 4x', () => {
    const c = new SimClock();
    for (let i = 0; i < 10; i++) c.faster();
    expect(c.timeScale).toBe(4);
    for (let i = 0; i < 10; i++) c.slower();
    expect(c.timeScale).toBe(0.25);
    expect(TIME_SCALES[0]).toBe(0.25);
    c.setTimeScale(3); // not offered: ignored
    expect(c.timeScale).toBe(0.25);
  });

  it('pauses, and single-steps exactly one step per press', () => {
    const c = new SimClock();
    c.togglePause();
    expect(c.advance(0.016)).toBe(0);
    c.stepOnce();
    c.stepOnce();
    expect(c.advance(0.016)).toBe(SINGLE_STEP_S);
    expect(c.advance(0.016)).toBe(SINGLE_STEP_S);
    expect(c.advance(0.016)).toBe(0);
    c.togglePause();
    expect(c.paused).toBe(false);
    expect(c.advance(0.01)).toBeCloseTo(0.01, 12);
  });

  it('a step while playing pauses first', () => {
    const c = new SimClock();
    c.stepOnce();
    expect(c.paused).toBe(true);
    expect(c.advance(0.05)).toBe(SINGLE_STEP_S);
    expect(c.advance(0.05)).toBe(0);
  });
});
