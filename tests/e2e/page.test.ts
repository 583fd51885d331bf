import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { PNG } from 'pngjs';
import { launch, openPage, waitForApp } from './browser';
import { decodeScene, encodeScene, sceneValueOfHash } from '../../web/share/link-codec';
import type { SceneDoc } from '../../web/share/scene-doc';

let browser: Browser;

beforeAll(async () => {
  browser = await launch();
});

afterAll(async () => {
  await browser?.close();
});

type Xy = [number, number];
const screenOf = (page: Page, what: 'goal' | 'start' | 'agent'): Promise<Xy> =>
  page.evaluate((w) => (globalThis as unknown as { stride: { screenOf(w: string): Xy } }).stride.screenOf(w), what);
const sceneInAddressBar = async (page: Page): Promise<SceneDoc | undefined> => {
  const value = sceneValueOfHash(new URL(page.url()).hash);
  return value === undefined ? undefined : decodeScene(value);
};

/**
 * Whether a screenshot shows a drawn scene: a blank canvas is one colour; ground, grid,
 * obstacles, goal and agent give several, and no single colour covers nearly everything.
 */
function looksDrawn(png: Buffer): { colours: number; dominant: number } {
  const shot = PNG.sync.read(png);
  const counts = new Map<number, number>();
  let samples = 0;
  for (let i = 0; i < shot.data.length; i += 4 * 7) {
    const rgb = (shot.data[i]! << 16) | (shot.data[i + 1]! << 8) | shot.data[i + 2]!;
    counts.set(rgb, (counts.get(rgb) ?? 0) + 1);
    samples++;
  }
  return { colours: counts.size, dominant: Math.max(...counts.values()) / samples };
}

describe('the built page', () => {
  it('loads the core, walks the character to the goal and draws a non-blank canvas', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    const status = page.getByTestId('status');
    // Only the full simulation (the skinned character with planner and policy) reports the
    // distance walked and the transitions made: the point agent walking while it loads leaves them empty.
    const walked = page.locator('[data-metric="distance_m"]');
    await expect.poll(async () => walked.textContent(), { timeout: 40_000 }).toMatch(/^\d+\.\d+ m$/);
    await expect.poll(async () => status.textContent(), { timeout: 40_000 }).toMatch(/reached the goal in \d/);
    expect(await page.locator('[data-metric="transitions"]').textContent()).toMatch(/^[1-9]\d*$/);
    expect(await page.getByTestId('error-banner').isHidden()).toBe(true);
    const drawn = looksDrawn(await page.locator('#viewport canvas').screenshot());
    expect(drawn.colours).toBeGreaterThan(8);
    expect(drawn.dominant).toBeLessThan(0.97);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('drags the goal with the mouse: the scene, the walk and the link change', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await expect.poll(async () => (await sceneInAddressBar(page))?.goal, { timeout: 10_000 }).toEqual([12, 3]);
    const [gx, gy] = await screenOf(page, 'goal');
    await page.mouse.move(gx, gy);
    await page.mouse.down();
    for (let k = 1; k <= 10; k++) await page.mouse.move(gx - 10 * k, gy + 12 * k);
    await page.mouse.up();
    // The link follows the edit (debounced), and decodes to the moved goal: towards the camera
    // (screen down) is ground -y.
    const goalY = async () => (await sceneInAddressBar(page))?.goal?.[1] ?? NaN;
    await expect.poll(goalY, { timeout: 10_000 }).toBeLessThan(2);
    // Once settled, the link carries exactly the page's scene.
    const pageScene = () => page.evaluate(() => (globalThis as unknown as { stride: { doc: SceneDoc } }).stride.doc);
    await expect.poll(async () => (await sceneInAddressBar(page))?.goal, { timeout: 5_000 }).toEqual((await pageScene()).goal);
    const moved = (await sceneInAddressBar(page))!;
    const [gxNew, gyNew] = await screenOf(page, 'goal');
    expect(Math.hypot(gxNew - gx, gyNew - gy)).toBeGreaterThan(60);
    // The walk turns to the new goal: the agent gets closer to it (the character does not
    // reach every goal: see docs/benchmarks.md for its success rates).
    type Session = { stride: { session: { agent(): { x: number; y: number } } } };
    const agentNow = () => page.evaluate(() => (globalThis as unknown as Session).stride.session.agent());
    const distance = async () => {
      const a = await agentNow();
      return Math.hypot(a.x - moved.goal[0], a.y - moved.goal[1]);
    };
    const before = await distance();
    await expect.poll(distance, { timeout: 30_000 }).toBeLessThan(Math.max(0.5, before - 1.5));
    expect(errors).toEqual([]);
    await page.close();
  });

  it('drags the start with a finger (touch events through the pointer events)', async () => {
    const page = await browser.newPage({ viewport: { width: 390, height: 800 }, hasTouch: true, isMobile: true });
    await page.goto(inject('pageUrl'));
    await waitForApp(page);
    const [sx, sy] = await screenOf(page, 'start');
    const cdp = await page.context().newCDPSession(page);
    const touch = (type: 'touchStart' | 'touchMove' | 'touchEnd', x: number, y: number) =>
      cdp.send('Input.dispatchTouchEvent', { type, touchPoints: type === 'touchEnd' ? [] : [{ x, y }] });
    await touch('touchStart', sx, sy);
    for (let k = 1; k <= 8; k++) await touch('touchMove', sx + 5 * k, sy + 5 * k);
    await touch('touchEnd', sx + 40, sy + 40);
    await expect.poll(async () => (await sceneInAddressBar(page))?.agent.position[1] ?? 0, { timeout: 10_000 }).toBeLessThan(-0.3);
    await page.close();
  });

  it('shows the core engine as membership plots that follow the inputs', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    const plots = page.getByTestId('membership-plots');
    await expect.poll(async () => plots.locator('svg').count(), { timeout: 10_000 }).toBeGreaterThanOrEqual(4);
    const goalTurn = plots.locator('figure[data-variable="goal_turn"] text.value');
    // The sliders try other inputs while the walk is paused.
    await page.keyboard.press(' ');
    await expect.poll(async () => page.locator('#engine-inputs input').first().isDisabled()).toBe(false);
    const before = await goalTurn.textContent();
    // Goal far to the left: the goal-seeking layer turns left (positive).
    await page.locator('#engine-inputs input').first().fill('120');
    await expect.poll(async () => Number((await goalTurn.textContent())?.replace('= ', '')), { timeout: 5_000 }).toBeGreaterThan(20);
    expect(await goalTurn.textContent()).not.toBe(before);
    expect(await page.locator('#fired-rules li').count()).toBeGreaterThan(0);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('adds, resizes, rotates and deletes an obstacle, and the link follows', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    const obstacles = async () => (await sceneInAddressBar(page))?.obstacles ?? [];
    await expect.poll(async () => (await obstacles()).length, { timeout: 10_000 }).toBe(2);
    await page.locator('#add-shape').selectOption('box');
    await page.locator('#add-size').selectOption('large');
    await page.locator('#add').click();
    await expect.poll(async () => (await obstacles()).length, { timeout: 10_000 }).toBe(3);
    expect((await obstacles())[2]).toMatchObject({ shape: 'box', size: [2, 1.2], rotation_deg: 0 });
    expect(await page.locator('#selection-text').textContent()).toMatch(/large box #2/);
    await page.keyboard.press('q');
    await page.locator('#resize').selectOption('small');
    await expect.poll(async () => (await obstacles())[2], { timeout: 10_000 }).toMatchObject({ size: [0.6, 0.6], rotation_deg: 15 });
    await page.locator('#reshape').click();
    await expect.poll(async () => (await obstacles())[2], { timeout: 10_000 }).toMatchObject({ shape: 'cylinder', radius: 0.3 });
    await page.keyboard.press('Delete');
    await expect.poll(async () => (await obstacles()).length, { timeout: 10_000 }).toBe(2);
    expect(await page.getByTestId('error-banner').isHidden()).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('loads the paper environments from public/scenes', async (ctx) => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    const option = page.locator('#preset option[value="sparse"]');
    await expect.poll(async () => (await option.textContent()) ?? '', { timeout: 10_000 }).toMatch(/sparse/);
    if (await option.isDisabled()) {
      console.log('skipped: public/scenes/sparse.json is absent');
      ctx.skip();
      return;
    }
    await page.locator('#preset').selectOption('sparse');
    await expect.poll(async () => (await sceneInAddressBar(page))?.obstacles?.length, { timeout: 10_000 }).toBe(8);
    expect(await page.getByTestId('status').textContent()).toMatch(/running|reached/);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('loads a crowd scenario preset with all its agents walking', async (ctx) => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    const option = page.locator('#preset option[value="circle-24"]');
    await expect.poll(async () => (await option.textContent()) ?? '', { timeout: 10_000 }).toMatch(/circle swap, 24/);
    if (await option.isDisabled()) {
      console.log('skipped: public/scenes/circle-24.json is absent');
      ctx.skip();
      return;
    }
    await page.locator('#preset').selectOption('circle-24');
    await expect.poll(async () => (await sceneInAddressBar(page))?.agents?.length, { timeout: 10_000 }).toBe(23);
    await expect.poll(async () => page.locator('#crowd-status').textContent(), { timeout: 10_000 }).toMatch(/^crowd of 23: /);
    expect(await page.getByTestId('error-banner').isHidden()).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('opens a shared link and reaches its goal', async () => {
    const scene: SceneDoc = {
      version: 1,
      agent: { position: [0, 0], heading_deg: 90 },
      goal: [-3, 4],
      obstacles: [{ shape: 'box', center: [-6, 0], size: [1, 1], rotation_deg: 10 }],
    };
    const { page, errors } = await openPage(browser, `${inject('pageUrl')}#scene=${await encodeScene(scene)}`);
    await expect.poll(async () => page.getByTestId('status').textContent(), { timeout: 40_000 }).toMatch(/reached the goal in \d/);
    expect(await page.getByTestId('error-banner').isHidden()).toBe(true);
    expect((await sceneInAddressBar(page))?.goal).toEqual([-3, 4]);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('refuses a bad link with the banner and falls back to the default scene', async () => {
    for (const [fragment, message] of [
      ['scene=not*base64', /not base64url/],
      ['scene=AAAA', /truncated or not DEFLATE/],
    ] as const) {
      const { page, errors } = await openPage(browser, `${inject('pageUrl')}#${fragment}`);
      const banner = page.getByTestId('error-banner');
      await expect.poll(async () => banner.isVisible(), { timeout: 30_000 }).toBe(true);
      expect(await banner.textContent()).toMatch(message);
      expect(await banner.textContent()).toMatch(/default scene/);
      await expect.poll(async () => page.getByTestId('status').textContent(), { timeout: 10_000 }).toMatch(/running|reached/);
      expect(errors).toEqual([]);
      await page.close();
    }
  });

  it('refuses a link whose scene the core rejects, naming the field', async () => {
    const bad = { version: 1, agent: { position: [0, 0] }, goal: [1, 1], obstacles: [{ shape: 'cylinder', center: [2, 2], radius: -1 }] };
    const { page } = await openPage(browser, `${inject('pageUrl')}#scene=${await encodeScene(bad as SceneDoc)}`);
    const banner = page.getByTestId('error-banner');
    await expect.poll(async () => banner.isVisible(), { timeout: 30_000 }).toBe(true);
    expect(await banner.textContent()).toMatch(/obstacles\[0\]\.radius/);
    await page.close();
  });

  it('refuses a broken policy file with the banner', async () => {
    const { page } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await page.getByTestId('policy-file').setInputFiles({
      name: 'broken-policy.json',
      mimeType: 'application/json',
      buffer: Buffer.from('{"format": "stride-policy", "version": 1, "tables": [{"interval": 0, "q": [0.1, 0.'),
    });
    const banner = page.getByTestId('error-banner');
    await expect.poll(async () => banner.isVisible(), { timeout: 10_000 }).toBe(true);
    expect(await banner.textContent()).toMatch(/broken-policy\.json is not JSON \(it looks truncated\)/);
    await page.close();
  });

  it('pauses, single-steps and changes speed from the keyboard, and shows the help', async () => {
    const { page } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    const status = page.getByTestId('status');
    await page.keyboard.press(' ');
    await expect.poll(async () => status.textContent()).toMatch(/^paused at/);
    const time = () => page.evaluate(() => (globalThis as unknown as { stride: { session: { time: number } } }).stride.session.time);
    const before = await time();
    await page.keyboard.press('.');
    await expect.poll(time).toBeCloseTo(before + 1 / 60, 9);
    await page.keyboard.press(' ');
    await page.keyboard.press('+');
    await expect.poll(async () => status.textContent()).toMatch(/at 2×/);
    // Follow: the orbit target travels with the character.
    await page.keyboard.press('f');
    expect(await page.locator('#follow').getAttribute('aria-pressed')).toBe('true');
    const gap = () =>
      page.evaluate(() => {
        const app = (globalThis as unknown as { stride: { rig: { controls: { target: { x: number; z: number } } }; stage: { agentRoot: { position: { x: number; z: number } } } } }).stride;
        const t = app.rig.controls.target;
        const a = app.stage.agentRoot.position;
        return Math.hypot(t.x - a.x, t.z - a.z);
      });
    await expect.poll(gap, { timeout: 10_000 }).toBeLessThan(0.2);
    await page.keyboard.press('h');
    expect(await page.locator('#help').isVisible()).toBe(true);
    expect(await page.locator('#help').textContent()).toMatch(/single step/);
    await page.close();
  });

  it('fits a phone-width screen without sideways scrolling', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'), { width: 390, height: 800 });
    await waitForApp(page);
    const widths = await page.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth]);
    expect(widths[0]).toBeLessThanOrEqual(widths[1]!);
    const canvas = await page.locator('#viewport canvas').boundingBox();
    expect(canvas!.width).toBeGreaterThan(300);
    expect(canvas!.height).toBeGreaterThan(200);
    // The canvas fills its part of the screen (no empty band under it).
    const viewport = await page.locator('#viewport').boundingBox();
    expect(Math.abs(canvas!.height - viewport!.height)).toBeLessThan(2);
    expect(errors).toEqual([]);
    await page.close();
  });
});
