/**
 * Frame cost of the built page, measured (not a timed test): `npm run bench:frame` sets
 * STRIDE_FRAME_BENCH=1 and prints, per canvas size and quality level, the median JavaScript time
 * of a frame (core step + figure update + render call, as the page measures it) and the frame
 * rate, with the cluttered preset (28 obstacles). Skipped in the ordinary test run.
 */
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import type { Browser } from 'playwright-core';
import { launch, openPage, waitForApp } from './browser';

const ENABLED = process.env.STRIDE_FRAME_BENCH === '1';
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
  for (const viewport of [{ width: 1280, height: 720 }, { width: 640, height: 360 }]) {
    for (const level of [0, 1, 2, 3]) {
      const { page } = await openPage(browser, inject('pageUrl'), { width: viewport.width + 340, height: viewport.height });
      await waitForApp(page);
      const cluttered = page.locator('#preset option[value="cluttered"]');
      await expect.poll(async () => (await cluttered.textContent()) ?? '').toMatch(/cluttered/);
      if (!(await cluttered.isDisabled())) await page.locator('#preset').selectOption('cluttered');
      // Hold the level fixed (the governor would move it) and sample the page's own figures.
      const stats = await page.evaluate(async (lv) => {
        type App = { quality: { level: number; observe(s: number): boolean; current: unknown }; stage: { applyQuality(q: unknown): void }; jsFrameMs: number };
        const app = (globalThis as unknown as { stride: App }).stride;
        app.quality.observe = () => false;
        app.quality.level = lv;
        app.stage.applyQuality(app.quality.current);
        await new Promise((r) => setTimeout(r, 1500));
        const js: number[] = [];
        const frames: number[] = [];
        let last = performance.now();
        const end = last + 5000;
        await new Promise<void>((done) => {
          const tick = (now: number): void => {
            frames.push(now - last);
            last = now;
            js.push(app.jsFrameMs);
            if (now < end) requestAnimationFrame(tick);
            else done();
          };
          requestAnimationFrame(tick);
        });
        return { js, frames };
      }, level);
      const fps = 1000 / median(stats.frames);
      rows.push(`${viewport.width}x${viewport.height} level ${level}: js ${median(stats.js).toFixed(2)} ms, ${fps.toFixed(1)} fps`);
      expect(stats.frames.length).toBeGreaterThan(3);
      await page.close();
    }
  }
  console.log(rows.join('\n'));
}, 300_000);
