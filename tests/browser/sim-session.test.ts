/** The page's simulation session over the real core: which edits keep the walk going. */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../web/bridge/core';
import { SimSession } from '../../web/sim/session';
import { DEFAULT_SCENE } from '../../web/share/scene-doc';
import { addObstacle, makeObstacle, moveHandle } from '../../web/scene-doc/scene-edits';
import { withCrowd } from '../../web/scene-doc/crowd-layout';
import { defaultPlannerEngine } from '../../web/bridge/simulation';

beforeAll(async () => {
  await loadCore();
});

function walked(session: SimSession, seconds: number): void {
  for (let i = 0; i < seconds * 60; i++) session.step(1 / 60);
}

describe('SimSession', () => {
  it('takes an engine the planner can read and refuses a broken one with its line, keeping the one in force', () => {
    const s = new SimSession(DEFAULT_SCENE);
    expect(s.engine).toBeUndefined();
    const edited = defaultPlannerEngine().replace('term: walk   Triangle  0.900 1.300 1.700', 'term: walk   Triangle  0.300 0.500 0.700');
    s.setEngine(edited);
    expect(s.engine).toBe(edited);
    expect(() => s.setEngine('Engine: x\nInputVariable: goal_angle\n  range: 0 z\n')).toThrow(/planner engine: line 3: /);
    expect(() => s.setEngine(edited.replaceAll('goal_angle', 'heading'))).toThrow(/no input variable `goal_angle`/);
    expect(s.engine).toBe(edited);
    s.reset();
    expect(s.engine, 'a restart keeps the engine').toBe(edited);
    s.setEngine(undefined);
    expect(s.engine).toBeUndefined();
    s.dispose();
  });

  it('gives a moved goal to the running world', () => {
    const s = new SimSession(DEFAULT_SCENE);
    walked(s, 2);
    const before = s.agent();
    s.applyScene(moveHandle(s.doc, { kind: 'goal' }, [0, 10]));
    expect(s.agent()).toEqual(before);
    expect(s.time).toBeCloseTo(2, 6);
    walked(s, 15);
    expect(s.outcome).toBe('reached');
    const a = s.agent();
    expect(Math.hypot(a.x, a.y - 10)).toBeLessThan(0.5);
    s.dispose();
  });

  it('keeps the agent where it is and the clock when obstacles change', () => {
    const s = new SimSession(DEFAULT_SCENE);
    walked(s, 2);
    const before = s.agent();
    s.applyScene(addObstacle(s.doc, makeObstacle('box', 'small', [-5, -5])));
    const after = s.agent();
    expect(after.x).toBeCloseTo(before.x, 9);
    expect(after.y).toBeCloseTo(before.y, 9);
    expect(after.headingDeg).toBeCloseTo(before.headingDeg, 9);
    expect(s.time).toBeCloseTo(2, 6);
    expect(s.doc.obstacles).toHaveLength(3);
    s.dispose();
  });

  it('restarts the walk from a moved start, and from the start on reset', () => {
    const s = new SimSession(DEFAULT_SCENE);
    walked(s, 2);
    s.applyScene(moveHandle(s.doc, { kind: 'start' }, [1, -1]));
    expect(s.agent()).toMatchObject({ x: 1, y: -1 });
    expect(s.time).toBe(0);
    walked(s, 1);
    s.reset();
    expect(s.agent()).toMatchObject({ x: 1, y: -1 });
    s.dispose();
  });

  it('refuses an invalid edit with the core message and keeps the previous scene', () => {
    const s = new SimSession(DEFAULT_SCENE);
    const bad = addObstacle(s.doc, { shape: 'cylinder', center: [1, 1], radius: -2 });
    expect(() => s.applyScene(bad)).toThrow(/obstacles\[2\]\.radius/);
    expect(s.doc.obstacles).toHaveLength(2);
    walked(s, 0.5);
    expect(s.time).toBeGreaterThan(0);
    s.dispose();
  });

  it('says what each edit changed, as the core decided it', () => {
    const s = new SimSession(DEFAULT_SCENE);
    walked(s, 1);
    const obstacle = addObstacle(s.doc, makeObstacle('box', 'small', [-5, -5]));
    expect(s.applyScene(s.doc)).toBe('unchanged');
    expect(s.applyScene(moveHandle(s.doc, { kind: 'goal' }, [0, 10]))).toBe('goals');
    expect(s.applyScene(addObstacle(s.doc, makeObstacle('box', 'small', [-5, -5])))).toBe('obstacles');
    expect(s.time).toBeCloseTo(1, 6);
    expect(s.applyScene(withCrowd(s.doc, 3, 1))).toBe('restart');
    expect(s.time).toBe(0);
    expect(obstacle.obstacles).toHaveLength(3);
    s.dispose();
  });
});
