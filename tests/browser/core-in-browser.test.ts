/** The real WebAssembly core, loaded in headless Chromium through the typed bridge. */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore, version, World } from '../../web/bridge/core';
import { DEFAULT_SCENE } from '../../web/share/scene-doc';

beforeAll(async () => {
  await loadCore();
});

describe('the WebAssembly core', () => {
  it('reports its version', () => {
    expect(version()).toMatch(/^\d+\.\d+\.\d+/);
  });

  it('moves the agent towards the goal', () => {
    const world = new World(JSON.stringify(DEFAULT_SCENE));
    const start = world.agent();
    const [gx, gy] = DEFAULT_SCENE.goal;
    const before = Math.hypot(gx - start.x, gy - start.y);
    for (let i = 0; i < 60; i++) world.step(1 / 60);
    const a = world.agent();
    expect(Math.hypot(gx - a.x, gy - a.y)).toBeLessThan(before - 1);
    world.dispose();
  });

  it('refuses a bad scene with a message naming the field', () => {
    const bad = { ...DEFAULT_SCENE, obstacles: [{ shape: 'cylinder', center: [1, 1], radius: -1 }] };
    expect(() => new World(JSON.stringify(bad))).toThrow(/obstacles\[0\]\.radius/);
  });
});
