/** Launches Debian's Chromium through playwright-core for the end-to-end tests. */
import { chromium, type Browser, type Page } from 'playwright-core';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../../vite.config';

export async function launch(): Promise<Browser> {
  return chromium.launch({ executablePath: CHROMIUM_PATH, args: CHROMIUM_ARGS, headless: true });
}

/**
 * Assets other parts of the project provide (character, presets, policy); the page asks for them
 * and says so when they are absent, which Chromium also logs as a console error.
 */
const OPTIONAL_ASSET_404 = /Failed to load resource: the server responded with a status of 404/;

/** Opens the page and collects uncaught errors and console errors, so a test can assert none. */
export async function openPage(
  browser: Browser,
  url: string,
  viewport = { width: 960, height: 600 },
): Promise<{ page: Page; errors: string[] }> {
  const page = await browser.newPage({ viewport });
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error' && !OPTIONAL_ASSET_404.test(m.text())) errors.push(m.text());
  });
  await page.goto(url);
  return { page, errors };
}

/** Waits until the page's app exists (the core is loaded). */
export async function waitForApp(page: Page): Promise<void> {
  await page.waitForFunction(() => 'stride' in globalThis, undefined, { timeout: 30_000 });
  // The default character is loaded after the page starts and then restarts the walk with the
  // full simulation; tests act once that has happened, so that the restart cannot land between
  // two of their steps.
  await page.waitForFunction(
    () => (globalThis as unknown as { stride: { session: { simulation?: unknown } } }).stride.session.simulation !== undefined,
    undefined,
    { timeout: 30_000 },
  );
}
