/**
 * Obstacles with the pointer on the built page, now that boxes and cylinders are instances of one
 * mesh per shape: a click selects the document's obstacle (drawn in the selection colour), a drag
 * moves that one only and keeps the grab point under the pointer, rotation and deletion act on it.
 */
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { launch, openPage, waitForApp } from './browser';
import { decodeScene, encodeScene, sceneValueOfHash } from '../../web/share/link-codec';
import type { ObstacleDoc, SceneDoc } from '../../web/share/scene-doc';

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

type Xy = [number, number];
interface StageView {
  stride: {
    screenOf(what: string, index?: number): Xy;
    stage: { selected: number | undefined; obstacleColor(i: number): number | undefined; obstacleBounds(i: number): { min: { x: number; z: number }; max: { x: number; z: number } } | undefined };
  };
}

const SELECTED = 0xf2b36b;
const OBSTACLE = 0xc98b4f;

/** Cylinders and boxes interleaved, so a shape's instance number differs from the document index. */
const OBSTACLES: ObstacleDoc[] = [
  { shape: 'cylinder', center: [2, 4], radius: 0.5 },
  { shape: 'box', center: [5, -3], size: [1.2, 1.2], rotation_deg: 0 },
  { shape: 'cylinder', center: [-3, 3], radius: 0.6 },
  { shape: 'box', center: [6, 3], size: [2, 1.2], rotation_deg: 20 },
];

const sceneInAddressBar = async (page: Page): Promise<SceneDoc | undefined> => {
  const value = sceneValueOfHash(new URL(page.url()).hash);
  return value === undefined ? undefined : decodeScene(value);
};
const screenOfObstacle = (page: Page, index: number): Promise<Xy> =>
  page.evaluate((i) => (globalThis as unknown as StageView).stride.screenOf('obstacle', i), index);
const colors = (page: Page): Promise<(number | undefined)[]> =>
  page.evaluate((n) => Array.from({ length: n }, (_, i) => (globalThis as unknown as StageView).stride.stage.obstacleColor(i)), OBSTACLES.length);

async function openScene(): Promise<{ page: Page; errors: string[] }> {
  const doc: SceneDoc = { version: 1, agent: { position: [-8, -6], heading_deg: 0 }, goal: [-8, 6], obstacles: OBSTACLES };
  const opened = await openPage(browser, `${inject('pageUrl')}#scene=${await encodeScene(doc)}`, { width: 1300, height: 800 });
  await waitForApp(opened.page);
  await opened.page.keyboard.press(' '); // paused: nothing walks in front of the obstacles
  return opened;
}

it('selects an instanced obstacle with a click and colours only that one', async () => {
  const { page, errors } = await openScene();
  const [x, y] = await screenOfObstacle(page, 3);
  await page.mouse.click(x, y);
  await expect.poll(async () => page.locator('#selection-text').textContent()).toMatch(/box #3/);
  expect(await colors(page)).toEqual([OBSTACLE, OBSTACLE, OBSTACLE, SELECTED]);
  const [cx, cy] = await screenOfObstacle(page, 2);
  await page.mouse.click(cx, cy);
  await expect.poll(async () => page.locator('#selection-text').textContent()).toMatch(/cylinder #2/);
  expect(await colors(page)).toEqual([OBSTACLE, OBSTACLE, SELECTED, OBSTACLE]);
  expect(errors).toEqual([]);
  await page.close();
});

it('drags an instanced box with the mouse: only it moves, in the link and on screen', async () => {
  const { page, errors } = await openScene();
  const [x, y] = await screenOfObstacle(page, 1);
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) await page.mouse.move(x - 12 * k, y - 6 * k);
  await page.mouse.up();
  const moved = async (): Promise<ObstacleDoc[]> => (await sceneInAddressBar(page))?.obstacles ?? [];
  await expect.poll(async () => {
    const o = (await moved())[1];
    return o?.shape === 'box' ? Math.hypot(o.center[0] - 5, o.center[1] + 3) : 0;
  }, { timeout: 10_000 }).toBeGreaterThan(1);
  const after = await moved();
  expect([after[0], after[2], after[3]]).toEqual([OBSTACLES[0], OBSTACLES[2], OBSTACLES[3]]);
  // Screen left and up is ground -x and +y from this camera.
  const box = after[1] as Extract<ObstacleDoc, { shape: 'box' }>;
  expect(box.center[0]).toBeLessThan(5);
  expect(box.center[1]).toBeGreaterThan(-3);
  // The grab point stayed under the pointer: the top's middle is near where the pointer let go
  // (the press was on it). Not exactly: the drag keeps the offset on the ground plane, and the top
  // is 1.2 m above it, seen in perspective from elsewhere; snapping the centre to the pointer
  // would be off by the whole height's parallax.
  const [nx, ny] = await screenOfObstacle(page, 1);
  expect(Math.hypot(nx - (x - 120), ny - (y - 60))).toBeLessThan(20);
  // The drawn instance is where the document says.
  const bounds = await page.evaluate(() => (globalThis as unknown as StageView).stride.stage.obstacleBounds(1)!);
  expect((bounds.min.x + bounds.max.x) / 2).toBeCloseTo(box.center[0], 2);
  expect(-(bounds.min.z + bounds.max.z) / 2).toBeCloseTo(box.center[1], 2);
  expect(await page.evaluate(() => (globalThis as unknown as StageView).stride.stage.selected)).toBe(1);
  expect(errors).toEqual([]);
  await page.close();
});

it('rotates and deletes the instanced box the pointer selected', async () => {
  const { page, errors } = await openScene();
  const [x, y] = await screenOfObstacle(page, 3);
  await page.mouse.click(x, y);
  await expect.poll(async () => page.locator('#selection-text').textContent()).toMatch(/box #3/);
  await page.keyboard.press('q');
  await expect.poll(async () => (await sceneInAddressBar(page))?.obstacles?.[3], { timeout: 10_000 }).toMatchObject({ rotation_deg: 35 });
  const widthNow = await page.evaluate(() => {
    const b = (globalThis as unknown as StageView).stride.stage.obstacleBounds(3)!;
    return b.max.x - b.min.x;
  });
  const rad = (35 * Math.PI) / 180;
  expect(widthNow).toBeCloseTo(2 * Math.cos(rad) + 1.2 * Math.sin(rad), 3);
  await page.keyboard.press('Delete');
  await expect.poll(async () => (await sceneInAddressBar(page))?.obstacles, { timeout: 10_000 }).toEqual(OBSTACLES.slice(0, 3));
  expect(await colors(page)).toEqual([OBSTACLE, OBSTACLE, OBSTACLE, undefined]);
  expect(errors).toEqual([]);
  await page.close();
});
