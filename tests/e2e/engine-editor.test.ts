/**
 * The FLL editor in the page: an edited term changes the walk from the next decision (the same
 * scene, the same simulated time, other positions) and re-plots the membership plots; a broken
 * engine names its line in the banner and the editor while the walk goes on with the engine in
 * force; a share link carries an edited engine (only an edited one) and reproduces the walk on
 * another page load; a link with a malformed engine opens with the banner and the shipped engine.
 */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { launch, openPage, waitForApp } from './browser';
import { decodeScene, encodeScene, sceneValueOfHash, withSceneFragment } from '../../web/share/link-codec';
import { DEFAULT_SCENE } from '../../web/share/scene-doc';

const SHIPPED = readFileSync(new URL('../../public/engines/layered_nav.fll', import.meta.url), 'utf8');
/** The speed layer's `walk` term moved down to a stroll (0.5 m/s instead of 1.3 m/s). */
const EDITED = SHIPPED.replace('term: walk   Triangle  0.900 1.300 1.700', 'term: walk   Triangle  0.300 0.500 0.700');
const BROKEN_TERM = 'term: zero      Triangle  -10.000 0.000 10.000';
const BROKEN = EDITED.replace(BROKEN_TERM, 'term: zero      Triangle  -10.000 zero 10.000');
const BROKEN_LINE = 1 + EDITED.split('\n').findIndex((l) => l.includes(BROKEN_TERM));

let browser: Browser;

beforeAll(async () => {
  browser = await launch();
});

afterAll(async () => {
  await browser?.close();
});

interface Hooks {
  strideEngineEditor: { text: string };
  stride: {
    clock: { paused: boolean };
    session: { reset(): void; step(dt: number): void; time: number; simulation?: { agentStates(): Float64Array } };
    address: { flush(): Promise<string> };
  };
}

/** Waits for the editor's chunk, then pauses the page's clock (its frames then step nothing). */
async function ready(page: Page): Promise<void> {
  await waitForApp(page);
  await page.waitForFunction(() => 'strideEngineEditor' in globalThis, undefined, { timeout: 20_000 });
  await page.evaluate(() => {
    (globalThis as unknown as Hooks).stride.clock.paused = true;
  });
}

const pause = (page: Page): Promise<void> =>
  page.evaluate(() => {
    (globalThis as unknown as Hooks).stride.clock.paused = true;
  });

/** The text in the editor. */
const editorText = (page: Page): Promise<string> => page.evaluate(() => (globalThis as unknown as Hooks).strideEngineEditor.text);

/**
 * The walk of the page's scene from its start: every agent's `[x, y, heading]` after 12 s of
 * simulated time in the same steps, with the engine in force.
 */
const walk = (page: Page): Promise<number[]> =>
  page.evaluate(() => {
    const { session } = (globalThis as unknown as Hooks).stride;
    session.reset();
    for (let k = 0; k < 24; k++) session.step(0.5);
    return Array.from(session.simulation!.agentStates());
  });

/** The speed plot's drawing (its term curves change with the engine). */
const speedPlot = (page: Page): Promise<string> => page.locator('[data-variable="speed"] svg').innerHTML();

/** Types `fll` into the editor (replacing its text) and presses apply. */
async function applyText(page: Page, fll: string): Promise<void> {
  await page.locator('[data-testid="engine-editor"] .cm-content').fill(fll);
  expect(await editorText(page)).toBe(fll);
  await page.locator('#engine-apply').click();
}

describe('the engine editor', () => {
  let editedWalk: number[];
  let shipped: number[];
  let link: string;

  it('an edited term changes the walk from the next decision and re-plots the plots', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await ready(page);
    expect(await editorText(page)).toBe(SHIPPED);
    await expect.poll(() => page.locator('[data-variable="speed"]').count(), { timeout: 10_000 }).toBe(1);
    const plotBefore = await speedPlot(page);
    shipped = await walk(page);
    expect(await walk(page), 'the same engine, the same walk').toEqual(shipped);

    // Applied in the middle of a walk: not restarted.
    const timeBefore = await page.evaluate(() => (globalThis as unknown as Hooks).stride.session.time);
    await applyText(page, EDITED);
    expect(await page.evaluate(() => (globalThis as unknown as Hooks).stride.session.time)).toBe(timeBefore);
    expect(await page.getByTestId('engine-note').textContent()).toMatch(/edited engine layered_nav in force/);
    expect(await speedPlot(page), 'the plots show the edited term').not.toBe(plotBefore);
    editedWalk = await walk(page);
    expect(EDITED).not.toBe(SHIPPED);
    expect(editedWalk.length).toBe(shipped.length);
    const moved = Math.hypot(editedWalk[0]! - shipped[0]!, editedWalk[1]! - shipped[1]!);
    console.log(`after 12 s: shipped engine at (${shipped[0]!.toFixed(2)}, ${shipped[1]!.toFixed(2)}), edited at (${editedWalk[0]!.toFixed(2)}, ${editedWalk[1]!.toFixed(2)}): ${moved.toFixed(2)} m apart`);
    expect(moved).toBeGreaterThan(0.05);

    // The link carries the edited engine.
    link = await page.evaluate(() => (globalThis as unknown as Hooks).stride.address.flush());
    const carried = await decodeScene(sceneValueOfHash(new URL(link).hash)!);
    expect(carried.planner?.engine_fll).toBe(EDITED);
    expect(await page.getByTestId('error-banner').isHidden()).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a broken engine names its line in the banner and the editor, and the walk goes on with the engine in force', async () => {
    const { page, errors } = await openPage(browser, link);
    await ready(page);
    expect(await editorText(page)).toBe(EDITED);
    await applyText(page, BROKEN);
    const banner = page.getByTestId('error-banner');
    expect(await banner.isHidden()).toBe(false);
    const message = (await banner.textContent()) ?? '';
    expect(message).toContain(`line ${BROKEN_LINE}:`);
    expect(message).toMatch(/The engine in force stays/);
    expect(await page.getByTestId('engine-editor').getAttribute('data-fault-line')).toBe(String(BROKEN_LINE));
    expect(await page.locator('[data-testid="engine-editor"] .cm-gutterElement.cm-fault-gutter').textContent()).toBe(String(BROKEN_LINE));
    expect(await page.locator('[data-testid="engine-editor"] .cm-line.cm-fault-line').textContent()).toContain('-10.000 zero 10.000');
    // The walk goes on (the clock running again moves it) with the edited engine still in force.
    await page.evaluate(() => {
      (globalThis as unknown as Hooks).stride.clock.paused = false;
    });
    const t0 = await page.evaluate(() => (globalThis as unknown as Hooks).stride.session.time);
    await expect.poll(() => page.evaluate(() => (globalThis as unknown as Hooks).stride.session.time), { timeout: 10_000 }).toBeGreaterThan(t0 + 0.2);
    await pause(page);
    expect(await walk(page)).toEqual(editedWalk);
    // A missing variable is named.
    await applyText(page, EDITED.replaceAll('obstacle_bearing', 'obstacle_side'));
    expect(await banner.textContent()).toMatch(/no input variable `obstacle_bearing`/);
    expect(await walk(page)).toEqual(editedWalk);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a share link with an edited engine reproduces the walk on another page load', async () => {
    const { page, errors } = await openPage(browser, link);
    await ready(page);
    expect(await walk(page)).toEqual(editedWalk);
    expect(await page.getByTestId('error-banner').isHidden()).toBe(true);
    // A new scene document (as a preset or a crowd gives) restarts the walk with the engine kept.
    await page.evaluate(() => {
      const app = (globalThis as unknown as { stride: { doc: unknown; setScene(d: unknown, o: unknown): boolean } }).stride;
      app.setScene(JSON.parse(JSON.stringify(app.doc)), { restart: true });
    });
    expect(await walk(page)).toEqual(editedWalk);
    // Saved to an .fll file: the engine in force.
    const [saved] = await Promise.all([page.waitForEvent('download'), page.locator('#engine-save').click()]);
    expect(saved.suggestedFilename()).toBe('layered_nav.fll');
    expect(readFileSync((await saved.path())!, 'utf8')).toBe(EDITED);
    // Back to the shipped engine: the link carries none.
    await page.locator('#engine-default').click();
    expect(await walk(page)).toEqual(shipped);
    // Loaded from an .fll file: in force at once.
    await page.getByTestId('engine-file').setInputFiles({ name: 'slow.fll', mimeType: 'text/plain', buffer: Buffer.from(EDITED) });
    await expect.poll(() => editorText(page)).toBe(EDITED);
    await expect.poll(() => page.getByTestId('engine-note').textContent()).toMatch(/edited engine layered_nav in force/);
    expect(await walk(page)).toEqual(editedWalk);
    // An engine too large for a link (a long comment of noise does not compress) is in force,
    // but the link holds the scene only, and the page says so.
    let x = 0x9e3779b9;
    const noise = Array.from({ length: 120_000 }, () => {
      x ^= x << 13;
      x ^= x >>> 17;
      x ^= x << 5;
      return String.fromCharCode(65 + ((x >>> 0) % 26));
    }).join('');
    await page.evaluate((fll) => {
      const editor = (globalThis as unknown as { strideEngineEditor: { view: { dispatch(t: unknown): void; state: { doc: { length: number } } }; apply(): boolean } })
        .strideEngineEditor;
      editor.view.dispatch({ changes: { from: 0, to: editor.view.state.doc.length, insert: fll } });
      if (!editor.apply()) throw new Error('the large engine was refused');
    }, `${EDITED}# ${noise}\n`);
    const large = await page.evaluate(() => (globalThis as unknown as Hooks).stride.address.flush());
    expect(new URL(large).hash.length).toBeLessThan(64 * 1024);
    expect((await decodeScene(sceneValueOfHash(new URL(large).hash)!)).planner).toBeUndefined();
    await expect.poll(() => page.locator('#share-note').textContent()).toMatch(/the edited engine is too large to share/);
    await page.locator('#engine-default').click();
    const plain = await page.evaluate(() => (globalThis as unknown as Hooks).stride.address.flush());
    expect((await decodeScene(sceneValueOfHash(new URL(plain).hash)!)).planner).toBeUndefined();
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a link with a malformed engine opens with the banner and the shipped engine', async () => {
    const bad = 'Engine: bad\nInputVariable: goal_angle\n  range: left right\n';
    const value = await encodeScene({ ...DEFAULT_SCENE, planner: { engine_fll: bad } });
    const { page, errors } = await openPage(browser, withSceneFragment(inject('pageUrl'), value));
    await ready(page);
    const banner = page.getByTestId('error-banner');
    expect(await banner.isHidden()).toBe(false);
    expect(await banner.textContent()).toMatch(/the shared engine is not valid: planner engine: line 3: .*Walking with the shipped engine instead/);
    expect(await editorText(page)).toBe(SHIPPED);
    expect(await walk(page)).toEqual(shipped);
    // A link with an edited engine pasted into the open page puts the engine in force.
    await page.evaluate((hash) => {
      location.hash = hash;
    }, new URL(link).hash);
    await expect.poll(() => editorText(page), { timeout: 10_000 }).toBe(EDITED);
    await pause(page);
    expect(await walk(page)).toEqual(editedWalk);
    expect(errors).toEqual([]);
    await page.close();
  });
});
