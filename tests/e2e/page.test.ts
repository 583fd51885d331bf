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
    const counts = new Map<number, number>();
    let samples = 0;
    for (let i = 0; i < shot.data.length; i += 4 * 7) {
      const rgb = (shot.data[i]! << 16) | (shot.data[i + 1]! << 8) | shot.data[i + 2]!;
      counts.set(rgb, (counts.get(rgb) ?? 0) + 1);
      samples++;
    }
    // A blank canvas is one colour; ground, grid, obstacles, goal and agent give several, and no
    // single colour covers nearly everything.
    const dominant = Math.max(...counts.values()) / samples;
    expect(counts.size).toBeGreaterThan(8);
    expect(dominant).toBeLessThan(0.97);
    expect(errors).toEqual([]);
  });
});
