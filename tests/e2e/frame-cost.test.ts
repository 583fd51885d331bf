/**
 * Frame cost of the built page, measured (not a timed test): `npm run bench:frame` sets
 * STRIDE_FRAME_BENCH=1 and prints, per scene, canvas size and quality level, the median
 * JavaScript time of a frame (core step + pose upload + render call, as the page measures it,
 * each frame on its own) and the frame rate, on the cluttered preset (28 obstacles) with one
 * character and with 50 agents (the preset plus a seeded crowd of 49: 9 skinned characters,
 * 41 instanced figures at levels 0-1, fewer skinned at 2-3). Skipped in the ordinary test run. STRIDE_FRAME_BENCH_QUICK=1 measures
 * only 1280x720 at the page's starting level.
 */
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import type { Browser } from 'playwright-core';
import { launch, openPage, waitForApp } from './browser';

const ENABLED = process.env.STRIDE_FRAME_BENCH === '1';
const QUICK = process.env.STRIDE_FRAME_BENCH_QUICK === '1';
let browser: Browser;
beforeAll(async () => {
  if (ENABLED) browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

const median = (xs: number[]): number => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)] ?? NaN;

it('measures the frame cost', async (ctx) => {
  if (!ENABLED) {
    console.log('skipped: a measurement, run with `npm run bench:frame`');
    ctx.skip();
    return;
  }
  const rows: string[] = [];
  const viewports = QUICK ? [{ width: 1280, height: 720 }] : [{ width: 1280, height: 720 }, { width: 640, height: 360 }];
  const levels = QUICK ? [2] : [0, 1, 2, 3];
  for (const agents of [1, 50]) {
    for (const viewport of viewports) {
      for (const level of levels) {
        const { page } = await openPage(browser, inject('pageUrl'), { width: viewport.width + 340, height: viewport.height });
        await waitForApp(page);
        const cluttered = page.locator('#preset option[value="cluttered"]');
        await expect.poll(async () => (await cluttered.textContent()) ?? '').toMatch(/cluttered/);
        if (!(await cluttered.isDisabled())) await page.locator('#preset').selectOption('cluttered');
        await expect.poll(async () => page.evaluate(() => (globalThis as unknown as { stride: { doc: { obstacles?: unknown[] } } }).stride.doc.obstacles?.length)).toBe(28);
        if (agents > 1) {
          await page.locator('#crowd-count').fill(String(agents - 1));
          await page.locator('#crowd-add').click();
          await expect
            .poll(async () => page.evaluate(() => (globalThis as unknown as { stride: { session: { simulation?: { agentCount: number } } } }).stride.session.simulation?.agentCount))
            .toBe(agents);
        }
        // Hold the level fixed (the governor would move it) and sample the page's own figures.
        const stats = await page.evaluate(async (lv) => {
          type App = { quality: { level: number; observe(s: number): boolean; current: unknown }; applyQuality(): void; lastJsFrameMs: number; lastFrameSplit: { stepMs: number; figuresMs: number; renderMs: number; steps: number } };
          const app = (globalThis as unknown as { stride: App }).stride;
          app.quality.observe = () => false;
          app.quality.level = lv;
          app.applyQuality();
          await new Promise((r) => setTimeout(r, 1500));
          const js: number[] = [];
          const frames: number[] = [];
          const split: { stepMs: number; figuresMs: number; renderMs: number; steps: number }[] = [];
          let last = performance.now();
          const end = last + 5000;
          await new Promise<void>((done) => {
            const tick = (now: number): void => {
              frames.push(now - last);
              last = now;
              js.push(app.lastJsFrameMs);
              split.push({ ...app.lastFrameSplit });
              if (now < end) requestAnimationFrame(tick);
              else done();
            };
            requestAnimationFrame(tick);
          });
          return { js, frames, split };
        }, level);
        const fps = 1000 / median(stats.frames);
        const part = (k: 'stepMs' | 'figuresMs' | 'renderMs'): string => median(stats.split.map((s) => s[k])).toFixed(2);
        const steps = median(stats.split.map((s) => s.steps));
        const row =
          `${agents === 1 ? '1 character' : `${agents} agents`}, ${viewport.width}x${viewport.height} level ${level}: ` +
          `js ${median(stats.js).toFixed(2)} ms (core ${part('stepMs')} for ${steps} steps, figures and panels ${part('figuresMs')}, ` +
          `render call ${part('renderMs')}; median of ${stats.js.length} frames), ${fps.toFixed(1)} fps`;
        console.log(row);
        rows.push(row);
        expect(stats.frames.length).toBeGreaterThan(3);
        await page.close();
      }
    }
  }
  console.log(rows.join('\n'));
}, 900_000);
