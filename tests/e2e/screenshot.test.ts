/**
 * A picture of the page for the README. Run as `npm run screenshot` (which sets
 * STRIDE_SCREENSHOT=docs/screenshot.png); in the ordinary test run it only checks the picture
 * would not be blank.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname } from 'node:path';
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import type { Browser } from 'playwright-core';
import { PNG } from 'pngjs';
import { launch, openPage, waitForApp } from './browser';

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

it('makes a non-blank screenshot of the page mid-walk', async () => {
  const { page } = await openPage(browser, inject('pageUrl'), { width: 1280, height: 720 });
  await waitForApp(page);
  // Mid-walk, with the trail drawn, then paused so the picture is the same each time.
  await expect.poll(async () => page.getByTestId('status').textContent(), { timeout: 30_000 }).toMatch(/running: [4-9]\.|reached/);
  await page.keyboard.press(' ');
  await page.waitForTimeout(300);
  const png = await page.screenshot();
  const shot = PNG.sync.read(png);
  const colours = new Set<number>();
  for (let i = 0; i < shot.data.length; i += 4 * 89) colours.add((shot.data[i]! << 16) | (shot.data[i + 1]! << 8) | shot.data[i + 2]!);
  expect(colours.size).toBeGreaterThan(30);
  const out = process.env.STRIDE_SCREENSHOT;
  if (out) {
    mkdirSync(dirname(out), { recursive: true });
    writeFileSync(out, png);
    console.log(`wrote ${out} (${shot.width}x${shot.height})`);
  }
  await page.close();
});

/**
 * A second picture beside the first (`screenshot-crowd.png` in the same folder): a crowd of 12 in
 * the semi-cluttered preset, compare mode (the orange ghost is the pure-RL baseline) with the
 * perception, avoided-box and command overlays on. Only made by `npm run screenshot`.
 */
it('makes a picture of a crowd in compare mode with the overlays', async (ctx) => {
  const out = process.env.STRIDE_SCREENSHOT;
  if (!out) {
    console.log('skipped: a picture for the README, made by `npm run screenshot`');
    ctx.skip();
    return;
  }
  const { page } = await openPage(browser, inject('pageUrl'), { width: 1280, height: 720 });
  await waitForApp(page);
  await page.locator('#preset').selectOption('semi-cluttered');
  await expect.poll(async () => page.evaluate(() => (globalThis as unknown as { stride: { doc: { obstacles?: unknown[] } } }).stride.doc.obstacles?.length)).toBe(16);
  await page.locator('#crowd-count').fill('12');
  await page.locator('#crowd-add').click();
  await page.locator('#planner-mode').selectOption('compare');
  await expect.poll(async () => page.locator('#metrics .column-name').count(), { timeout: 20_000 }).toBe(2);
  for (const id of ['overlay-perception', 'overlay-avoided', 'overlay-command']) await page.locator(`#${id}`).check();
  await page.waitForTimeout(5000);
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  await page.keyboard.press(' ');
  await page.waitForTimeout(300);
  const file = `${dirname(out)}/screenshot-crowd.png`;
  writeFileSync(file, await page.screenshot());
  console.log(`wrote ${file}`);
  await page.close();
});
