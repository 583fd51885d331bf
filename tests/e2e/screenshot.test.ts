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
