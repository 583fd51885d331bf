/**
 * Policies in the built page: the default one, a mismatched one refused while the previous stays,
 * and training in a Web Worker. Skipped with a message until the default motion database and
 * policy are in public/ (made by the motion and policy commands).
 */
import { existsSync, readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser } from 'playwright-core';
import { launch, openPage, waitForApp } from './browser';

const HAVE_DB = existsSync('public/motion/default-db.json');
const HAVE_POLICY = existsSync('public/policies/default-policy.json');

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

describe('policies in the page', () => {
  it('loads the default policy, refuses a mismatched one and keeps the default', async (ctx) => {
    if (!HAVE_DB || !HAVE_POLICY) {
      console.log('skipped: public/motion/default-db.json or public/policies/default-policy.json is absent');
      ctx.skip();
      return;
    }
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await page.locator('summary', { hasText: 'Policy and training' }).click();
    const note = page.locator('#policy-note');
    await expect.poll(async () => note.textContent(), { timeout: 20_000 }).toMatch(/active policy: .*default-policy\.json/);
    // The core's evaluation against the three baselines.
    await page.locator('#evaluate').click();
    await expect.poll(async () => page.locator('#evaluation tr').count(), { timeout: 30_000 }).toBe(5);
    const table = (await page.locator('#evaluation').textContent()) ?? '';
    for (const name of ['policy', 'random', 'greedy_similarity', 'greedy_task']) expect(table).toContain(name);
    // A well-formed policy with a fingerprint of no database we have.
    const policy = JSON.parse(await (await fetch(new URL('policies/default-policy.json', inject('pageUrl')))).text()) as Record<string, unknown>;
    const mismatched = JSON.stringify({ ...policy, db_fingerprint: 'not-this-database', database: { fingerprint: 'not-this-database' } });
    await page.getByTestId('policy-file').setInputFiles({ name: 'other.json', mimeType: 'application/json', buffer: Buffer.from(mismatched) });
    const banner = page.getByTestId('error-banner');
    await expect.poll(async () => banner.isVisible(), { timeout: 10_000 }).toBe(true);
    expect(await banner.textContent()).toMatch(/other\.json was refused by the core: .*The previous policy .* stays active/);
    expect(await note.textContent()).toMatch(/default-policy\.json/);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('imports a character: the core builds its motion database, which training then uses', async (ctx) => {
    if (!existsSync('public/models/character.glb')) {
      console.log('skipped: public/models/character.glb is absent');
      ctx.skip();
      return;
    }
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await page.locator('summary', { hasText: 'Policy and training' }).click();
    await page.locator('#character-file').setInputFiles({
      name: 'my-character.glb',
      mimeType: 'model/gltf-binary',
      buffer: readFileSync('public/models/character.glb'),
    });
    await expect.poll(async () => page.locator('#policy-note').textContent(), { timeout: 60_000 }).toMatch(/motion database: my-character\.glb \(\d+ intervals, K = \d+\)/);
    await page.locator('#train-episodes').fill('1000');
    await page.locator('#train').click();
    await expect.poll(async () => page.locator('#policy-note').textContent(), { timeout: 60_000 }).toMatch(/active policy: trained in the page/);
    // A broken GLB is refused with the banner.
    await page.locator('#character-file').setInputFiles({ name: 'broken.glb', mimeType: 'model/gltf-binary', buffer: Buffer.from('glTF but not really') });
    await expect.poll(async () => page.getByTestId('error-banner').textContent(), { timeout: 10_000 }).toMatch(/broken\.glb/);
    expect(errors).toEqual([]);
    await page.close();
  }, 150_000);

  it('trains a policy in a Web Worker with progress and a learning curve, without freezing the page', async (ctx) => {
    if (!HAVE_DB) {
      console.log('skipped: public/motion/default-db.json is absent');
      ctx.skip();
      return;
    }
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await page.locator('summary', { hasText: 'Policy and training' }).click();
    await page.locator('#train-episodes').fill('3000');
    await page.locator('#train').click();
    // The page keeps animating while the worker trains: simulated time advances.
    const time = () => page.evaluate(() => (globalThis as unknown as { stride: { session: { time: number } } }).stride.session.time);
    const t0 = await time();
    await expect.poll(async () => page.locator('#train-progress').evaluate((p) => (p as HTMLProgressElement).value), { timeout: 120_000 }).toBe(1);
    expect(await time()).toBeGreaterThan(t0);
    expect(await page.locator('#learning-curve polyline').getAttribute('points')).toMatch(/\d+(\.\d+)?,\d+/);
    expect(await page.locator('#train-download').isDisabled()).toBe(false);
    expect(await page.locator('#policy-note').textContent()).toMatch(/active policy: trained in the page/);
    expect(errors).toEqual([]);
    await page.close();
  }, 150_000);
  it('trains with SARSA (the paper\'s eq. 5) unless Q-learning is chosen', async (ctx) => {
    if (!HAVE_DB) {
      console.log('skipped: public/motion/default-db.json is absent');
      ctx.skip();
      return;
    }
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await page.locator('summary', { hasText: 'Policy and training' }).click();
    expect(await page.locator('#train-algorithm').inputValue()).toBe('sarsa');
    const trainedWith = async (): Promise<unknown> => {
      await page.locator('#train-episodes').fill('500');
      await page.locator('#train').click();
      await expect.poll(async () => page.locator('#train-download').isDisabled(), { timeout: 120_000 }).toBe(false);
      const [file] = await Promise.all([page.waitForEvent('download'), page.locator('#train-download').click()]);
      const text = readFileSync(await file.path());
      return (JSON.parse(text.toString('utf8')) as { hyperparameters?: { algorithm?: unknown } }).hyperparameters?.algorithm;
    };
    expect(await trainedWith()).toBe('sarsa');
    await page.selectOption('#train-algorithm', 'q');
    await expect.poll(async () => page.locator('#train').isDisabled(), { timeout: 10_000 }).toBe(false);
    expect(await trainedWith()).toBe('q');
    expect(errors).toEqual([]);
    await page.close();
  }, 300_000);
});
