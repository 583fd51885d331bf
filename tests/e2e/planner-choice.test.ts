/**
 * The planner panel's choice (the paper's system as described or Stride's walk, each helper,
 * the chooser) on the built page: it changes the walk, travels in the share link as the scene's
 * `planner` field and comes back from it; a malformed choice in a link gives the banner; the
 * controller panel shows the pick, the interval played and why they differ.
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { launch, openPage, waitForApp } from './browser';
import { decodeScene, encodeScene, sceneValueOfHash, withSceneFragment } from '../../web/share/link-codec';
import { DEFAULT_SCENE, type SceneDoc } from '../../web/share/scene-doc';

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

/**
 * Agent 0's walk from the start, `steps` fixed steps of the core with the page's clock paused:
 * `[x, y, heading_deg]` every 60 steps (a second), read through `globalThis.stride`.
 */
const walk = (page: Page, steps = 600): Promise<number[][]> =>
  page.evaluate((n) => {
    type App = {
      clock: { paused: boolean };
      session: { reset(): void; step(dt: number): void; agent(): { x: number; y: number; headingDeg: number } };
    };
    const app = (globalThis as unknown as { stride: App }).stride;
    app.clock.paused = true;
    app.session.reset();
    const out: number[][] = [];
    for (let k = 1; k <= n; k++) {
      app.session.step(1 / 60);
      if (k % 60 === 0) {
        const a = app.session.agent();
        out.push([a.x, a.y, a.headingDeg]);
      }
    }
    return out;
  }, steps);

interface PanelState {
  system: string;
  chooser: string;
  field: boolean;
  lookahead: boolean;
  progress: boolean;
}
const panel = (page: Page): Promise<PanelState> =>
  page.evaluate(() => {
    const v = (id: string) => (document.getElementById(id) as HTMLSelectElement).value;
    const c = (id: string) => (document.getElementById(id) as HTMLInputElement).checked;
    return { system: v('planner-system'), chooser: v('planner-chooser'), field: c('planner-field'), lookahead: c('planner-lookahead'), progress: c('planner-progress') };
  });

const farthest = (a: number[][], b: number[][]): number => Math.max(...a.map((p, k) => Math.hypot(p[0]! - b[k]![0]!, p[1]! - b[k]![1]!)));

describe('the planner choice', () => {
  it("walks the paper's system as described differently from Stride's walk, and a link restores it", async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    expect(await panel(page)).toEqual({ system: 'stride', chooser: 'policy', field: true, lookahead: true, progress: true });
    const stride = await walk(page);
    // The same walk again: the comparison below is of two planners, not of two runs.
    expect(await walk(page)).toEqual(stride);

    await page.selectOption('#planner-system', 'paper');
    expect(await panel(page)).toEqual({ system: 'paper', chooser: 'policy', field: false, lookahead: false, progress: false });
    const paper = await walk(page);
    expect(farthest(stride, paper)).toBeGreaterThan(0.2);
    console.log(`Stride's walk at 10 s: (${stride[9]!.slice(0, 2).map((v) => v.toFixed(2)).join(', ')}); the paper's: (${paper[9]!.slice(0, 2).map((v) => v.toFixed(2)).join(', ')}); at most ${farthest(stride, paper).toFixed(2)} m apart`);
    await expect.poll(async () => (await sceneInAddressBar(page))?.planner, { timeout: 10_000 }).toEqual({ system: 'paper' });

    // A helper and the chooser, switched on the same scene, go into the link too.
    await page.locator('#planner-lookahead').check();
    await page.selectOption('#planner-chooser', 'greedy');
    await expect
      .poll(async () => (await sceneInAddressBar(page))?.planner, { timeout: 10_000 })
      .toEqual({ system: 'paper', lookahead: true, chooser: 'greedy' });
    const helped = await walk(page);
    expect(farthest(helped, stride)).toBeGreaterThan(0);
    await page.evaluate(() => (globalThis as unknown as { stride: { address: { flush(): Promise<string> } } }).stride.address.flush());
    const link = page.url();

    // A new page from that link: the same panel and the same walk.
    const { page: again, errors: againErrors } = await openPage(browser, link);
    await waitForApp(again);
    expect(await panel(again)).toEqual({ system: 'paper', chooser: 'greedy', field: false, lookahead: true, progress: false });
    expect(await walk(again)).toEqual(helped);
    // Back to Stride's walk: the field leaves the link (absent is Stride's walk).
    await again.selectOption('#planner-system', 'stride');
    await again.selectOption('#planner-chooser', 'policy');
    await expect.poll(async () => (await sceneInAddressBar(again))?.planner, { timeout: 10_000 }).toBeUndefined();
    expect(await walk(again)).toEqual(stride);
    expect(await again.getByTestId('error-banner').isHidden()).toBe(true);
    expect(errors).toEqual([]);
    expect(againErrors).toEqual([]);
    await page.close();
    await again.close();
  });

  it('says what is wrong with a malformed planner field in a link, and shows the default scene', async () => {
    const bad = { ...DEFAULT_SCENE, goal: [10, -2], planner: { chooser: 'best' } } as unknown as SceneDoc;
    const { page } = await openPage(browser, withSceneFragment(inject('pageUrl'), await encodeScene(bad)));
    await waitForApp(page);
    const banner = page.getByTestId('error-banner');
    await expect.poll(async () => banner.textContent(), { timeout: 10_000 }).toContain('scene.planner.chooser: "best" must be one of policy, greedy, random');
    expect(await banner.isVisible()).toBe(true);
    const doc = await page.evaluate(() => (globalThis as unknown as { stride: { doc: SceneDoc } }).stride.doc);
    expect(doc.goal).toEqual(DEFAULT_SCENE.goal);
    expect(await panel(page)).toEqual({ system: 'stride', chooser: 'policy', field: true, lookahead: true, progress: true });
    await page.close();
  });

  it('shows the pick, the interval played and the reason when an override replaces the pick', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await page.locator('details:has(#controller-panel) > summary').click();
    await page.selectOption('#preset', 'cluttered');
    await page.evaluate(() => (globalThis as unknown as { stride: { clock: { setTimeScale(s: number): void } } }).stride.clock.setTimeScale(4));
    const log = page.locator('#controller-panel table.decisions');
    // Rows come as the decisions do, the played-as-picked ones with no reason.
    await expect.poll(async () => log.locator('tr[data-reason="policy"]').count(), { timeout: 60_000 }).toBeGreaterThan(0);
    const overridden = log.locator('tr[data-reason]:not([data-reason="policy"])').first();
    await overridden.waitFor({ timeout: 120_000 });
    // Held still: the log is redrawn at every decision.
    await page.evaluate(() => ((globalThis as unknown as { stride: { clock: { paused: boolean } } }).stride.clock.paused = true));
    const [, pick, played, reason] = await overridden.locator('td').allTextContents();
    expect(['safety', 'progress', 'arrival', 'dead_end']).toContain(reason);
    expect(pick).toMatch(/^#\d+$/);
    expect(played).toMatch(/^#\d+$/);
    expect(played).not.toBe(pick);
    expect(await page.locator('#controller-panel p').first().textContent()).toMatch(/^playing #\d+ /);
    expect(await page.locator('#controller-panel tr.chosen').count()).toBe(1);
    expect(errors).toEqual([]);
    await page.close();
  });
});
