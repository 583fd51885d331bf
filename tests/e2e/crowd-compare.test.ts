/**
 * The built page's crowds, compare mode, path-length ratio and overlays, driven as a user
 * would: the panel's controls, then what the page shows (and the app's own counts, read from
 * `globalThis.stride`, to say how many figures are drawn).
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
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

const sceneInAddressBar = async (page: Page): Promise<SceneDoc | undefined> => {
  const value = sceneValueOfHash(new URL(page.url()).hash);
  return value === undefined ? undefined : decodeScene(value);
};

interface Shown {
  agents: number;
  crowd: number;
  skinned: number;
  instanced: number;
  /** Skinned agents the current quality level allows. */
  allowed: number;
  states: number[];
}
const shown = (page: Page): Promise<Shown> =>
  page.evaluate(() => {
    type App = {
      session: { simulation?: { agentCount: number; agentStates(): Float64Array } };
      crowd: { count: number; skinnedCount: number; instancedCount: number };
      quality: { current: { skinnedAgents: number } };
    };
    const app = (globalThis as unknown as { stride: App }).stride;
    const sim = app.session.simulation;
    return {
      agents: sim?.agentCount ?? 0,
      crowd: app.crowd.count,
      skinned: app.crowd.skinnedCount,
      instanced: app.crowd.instancedCount,
      allowed: app.quality.current.skinnedAgents,
      states: sim ? Array.from(sim.agentStates()) : [],
    };
  });

const metric = (page: Page, key: string, column = 0) => page.locator(`[data-metric="${key}"][data-column="${column}"]`);

describe('crowds, compare mode, metrics and overlays', () => {
  it('adds a seeded crowd: every agent walks, a few skinned and the rest instanced, and the link carries it', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await page.locator('#crowd-count').fill('20');
    await page.locator('#crowd-seed').fill('3');
    await page.locator('#crowd-add').click();
    await expect.poll(async () => (await shown(page)).agents, { timeout: 10_000 }).toBe(21);
    const first = await shown(page);
    expect(first.crowd).toBe(20);
    expect(first.skinned).toBeGreaterThanOrEqual(2);
    expect(first.skinned).toBe(Math.min(first.allowed, 20));
    expect(first.instanced).toBe(20 - first.skinned);
    expect(await page.locator('#crowd-note').textContent()).toMatch(/20 more agents/);
    await expect.poll(async () => page.locator('#crowd-status').textContent(), { timeout: 5_000 }).toMatch(/^crowd of 20: \d+ walking/);
    // They walk: every agent moves within two simulated seconds (however slow the frames).
    const simTime = () => page.evaluate(() => (globalThis as unknown as { stride: { session: { time: number } } }).stride.session.time);
    const t0 = await simTime();
    await expect.poll(simTime, { timeout: 60_000 }).toBeGreaterThan(t0 + 2);
    const later = await shown(page);
    for (let i = 1; i < 21; i++) {
      const moved = Math.hypot(later.states[3 * i]! - first.states[3 * i]!, later.states[3 * i + 1]! - first.states[3 * i + 1]!);
      expect(moved, `agent ${i}`).toBeGreaterThan(0.3);
    }
    await expect.poll(async () => (await sceneInAddressBar(page))?.agents?.length, { timeout: 10_000 }).toBe(20);
    // The link opens the same crowd in a new tab.
    const url = page.url();
    const { page: again } = await openPage(browser, url);
    await waitForApp(again);
    await expect.poll(async () => (await shown(again)).crowd, { timeout: 10_000 }).toBe(20);
    expect((await sceneInAddressBar(again))?.agents).toEqual((await sceneInAddressBar(page))?.agents);
    expect(errors).toEqual([]);
    await again.close();
    await page.close();
  });

  it('drags agent 0 goal and another agent goal in a crowd: the crowd keeps walking', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await page.locator('#crowd-count').fill('5');
    await page.locator('#crowd-add').click();
    await expect.poll(async () => (await shown(page)).crowd, { timeout: 10_000 }).toBe(5);
    const before = await shown(page);
    const [gx, gy] = await page.evaluate(() => (globalThis as unknown as { stride: { screenOf(w: string): [number, number] } }).stride.screenOf('goal'));
    await page.mouse.move(gx, gy);
    await page.mouse.down();
    for (let k = 1; k <= 8; k++) await page.mouse.move(gx - 8 * k, gy + 10 * k);
    await page.mouse.up();
    await expect.poll(async () => (await sceneInAddressBar(page))?.goal?.[1] ?? NaN, { timeout: 10_000 }).toBeLessThan(2.5);
    const after = await shown(page);
    expect(after.crowd).toBe(5);
    // Not restarted: the crowd is farther along than at its start.
    const progressed = [1, 2, 3, 4, 5].some((i) => Math.hypot(after.states[3 * i]! - before.states[3 * i]!, after.states[3 * i + 1]! - before.states[3 * i + 1]!) > 0.3);
    expect(progressed).toBe(true);
    // Another agent's goal marker drags too: agents[2] gets a new goal, the others keep theirs.
    const goalsBefore = (await sceneInAddressBar(page))!.agents!.map((a) => a.goal);
    const [mx, my] = await page.evaluate(() => (globalThis as unknown as { stride: { screenOf(w: string, i: number): [number, number] } }).stride.screenOf('agent-goal', 2));
    expect(Number.isFinite(mx)).toBe(true);
    await page.mouse.move(mx, my);
    await page.mouse.down();
    for (let k = 1; k <= 8; k++) await page.mouse.move(mx + 8 * k, my + 6 * k);
    await page.mouse.up();
    await expect.poll(async () => (await sceneInAddressBar(page))?.agents?.[2]?.goal, { timeout: 10_000 }).not.toEqual(goalsBefore[2]);
    const goalsAfter = (await sceneInAddressBar(page))!.agents!.map((a) => a.goal);
    expect(goalsAfter.filter((g, i) => i !== 2)).toEqual(goalsBefore.filter((g, i) => i !== 2));
    expect((await shown(page)).crowd).toBe(5);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('shows a path-length ratio of at least 1 when the goal is reached', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await expect.poll(async () => page.getByTestId('status').textContent(), { timeout: 40_000 }).toMatch(/reached the goal in \d/);
    const ratio = metric(page, 'path_length_ratio');
    await expect.poll(async () => ratio.textContent(), { timeout: 5_000 }).toMatch(/^\d+\.\d{3}$/);
    const value = Number(await ratio.textContent());
    expect(value).toBeGreaterThanOrEqual(1);
    expect(value).toBeLessThan(3);
    // The status time stops at the goal.
    const status = await page.getByTestId('status').textContent();
    await page.waitForTimeout(700);
    expect(await page.getByTestId('status').textContent()).toBe(status);
    expect(await metric(page, 'outcome').textContent()).toBe('reached');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('compare mode walks fuzzy+RL and pure-RL on the same scene and shows both metrics', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await page.locator('#planner-mode').selectOption('compare');
    await expect.poll(async () => page.locator('#metrics .column-name').allTextContents(), { timeout: 20_000 }).toEqual(['fuzzy+RL', 'pure-RL']);
    expect(await page.locator('#planner-note').textContent()).toMatch(/pure-RL trained on sparse layouts/);
    // The shipped planner (public/planners/, made by scripts/build-planners.sh), not one the page trained.
    expect(await page.locator('#planner-note').textContent()).not.toMatch(/trained in the page/);
    for (const column of [0, 1]) {
      await expect.poll(async () => metric(page, 'distance_m', column).textContent(), { timeout: 20_000 }).toMatch(/^[1-9]\d*\.\d+ m$/);
      await expect.poll(async () => metric(page, 'transitions', column).textContent(), { timeout: 20_000 }).toMatch(/^[1-9]\d*$/);
    }
    expect(await page.getByTestId('status').textContent()).toMatch(/fuzzy\+RL .* · pure-RL /);
    // Two different walks: the ghost is not on top of the character all the time.
    const apart = () =>
      page.evaluate(() => {
        type App = { stage: { agentRoot: { position: { x: number; z: number } } }; ghostRoot: { visible: boolean; position: { x: number; z: number } } };
        const app = (globalThis as unknown as { stride: App }).stride;
        return app.ghostRoot.visible ? Math.hypot(app.ghostRoot.position.x - app.stage.agentRoot.position.x, app.ghostRoot.position.z - app.stage.agentRoot.position.z) : -1;
      });
    await expect.poll(apart, { timeout: 20_000 }).toBeGreaterThan(0.05);
    // A cluttered preset: "auto" takes the planner trained on cluttered layouts.
    await page.locator('#preset').selectOption('cluttered');
    await expect.poll(async () => page.locator('#planner-note').textContent(), { timeout: 20_000 }).toMatch(/pure-RL trained on cluttered layouts/);
    expect(await page.locator('#planner-note').textContent()).not.toMatch(/trained in the page/);
    expect(await page.locator('#metrics .column-name').allTextContents()).toEqual(['fuzzy+RL', 'pure-RL']);
    // Back to one planner: one column.
    await page.locator('#planner-mode').selectOption('pure-rl');
    await expect.poll(async () => page.locator('#metrics .column-name').allTextContents(), { timeout: 10_000 }).toEqual(['pure-RL']);
    expect(await page.getByTestId('error-banner').isHidden()).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('trains the pure-RL baseline in the page when no shipped planner fits', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    // As if the shipped planner were missing (or made for another database).
    await page.route('**/planners/pure-rl-sparse.json', (r) => r.fulfill({ status: 404, body: 'not here' }));
    await waitForApp(page);
    await page.locator('#planner-mode').selectOption('pure-rl');
    await expect.poll(async () => page.locator('#planner-note').textContent(), { timeout: 60_000 }).toMatch(/trained in the page in \d/);
    expect(await page.locator('#metrics .column-name').allTextContents()).toEqual(['pure-RL']);
    await expect.poll(async () => metric(page, 'transitions').textContent(), { timeout: 20_000 }).toMatch(/^[1-9]\d*$/);
    expect(await page.getByTestId('error-banner').isHidden()).toBe(true);
    // The 404 of the routed file is the only console error.
    expect(errors.filter((e) => !/404/.test(e))).toEqual([]);
    await page.close();
  });

  it('overlay toggles draw the perception rays, the avoided obstacle box and the command arrow', async () => {
    // An obstacle right ahead, so there is something to perceive and avoid.
    const scene: SceneDoc = {
      version: 1,
      agent: { position: [0, 0], heading_deg: 0 },
      goal: [12, 0],
      obstacles: [{ shape: 'box', center: [4, 0.3], size: [1, 1.5], rotation_deg: 0 }, { shape: 'cylinder', center: [3, -3], radius: 0.6 }],
    };
    const { page, errors } = await openPage(browser, `${inject('pageUrl')}#scene=${await encodeScene(scene)}`);
    await waitForApp(page);
    const drawn = () => page.evaluate(() => (globalThis as unknown as { stride: { overlays: { drawn: unknown } } }).stride.overlays.drawn) as Promise<{ rays: number; boxEdges: number; arrow: boolean; aim: boolean }>;
    expect(await drawn()).toEqual({ rays: 0, boxEdges: 0, arrow: false, aim: false });
    // The first decisions (an interval lasts well under a second of simulated time).
    const simTime = () => page.evaluate(() => (globalThis as unknown as { stride: { session: { time: number } } }).stride.session.time);
    await expect.poll(simTime, { timeout: 60_000 }).toBeGreaterThan(1.5);
    await page.keyboard.press(' '); // pause, so the two screenshots differ only by the overlays
    await page.waitForTimeout(200);
    const canvas = page.locator('#viewport canvas');
    const off = await canvas.screenshot();
    for (const id of ['overlay-perception', 'overlay-avoided', 'overlay-command', 'overlay-aim']) await page.locator(`#${id}`).check();
    await expect.poll(async () => (await drawn()).rays, { timeout: 5_000 }).toBeGreaterThanOrEqual(1);
    const on = await drawn();
    expect(on.boxEdges).toBe(12);
    expect(on.arrow).toBe(true);
    expect(on.aim).toBe(true);
    await page.waitForTimeout(200);
    const withOverlays = await canvas.screenshot();
    expect(withOverlays.equals(off)).toBe(false);
    for (const id of ['overlay-perception', 'overlay-avoided', 'overlay-command', 'overlay-aim']) await page.locator(`#${id}`).uncheck();
    expect(await drawn()).toEqual({ rays: 0, boxEdges: 0, arrow: false, aim: false });
    expect(errors).toEqual([]);
    await page.close();
  });
});
