import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser } from 'playwright-core';
import { PNG } from 'pngjs';
import { launch, openPage } from './browser';

let browser: Browser;

beforeAll(async () => {
  browser = await launch();
});

afterAll(async () => {
  await browser?.close();
});

describe('the built page', () => {
  it('loads the core, walks the agent to the goal and draws a non-blank canvas', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    const status = page.getByTestId('status');
    await expect.poll(async () => status.textContent(), { timeout: 30_000 }).toMatch(/reached the goal in \d/);
    expect(await page.getByTestId('error-banner').isHidden()).toBe(true);

    const shot = PNG.sync.read(await page.locator('#viewport canvas').screenshot());
    const colours = new Set<number>();
    for (let i = 0; i < shot.data.length; i += 4 * 97) {
      colours.add((shot.data[i]! << 16) | (shot.data[i + 1]! << 8) | shot.data[i + 2]!);
    }
    // A blank canvas has one colour; the ground, grid, obstacles, goal and agent give many.
    expect(colours.size).toBeGreaterThan(20);
    expect(errors).toEqual([]);
  });
});
