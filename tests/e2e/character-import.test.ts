/**
 * Importing characters in the built page (issue #15): a real GLB, a set of two GLBs of one rig,
 * a BVH set drawn as a bone figure each end with that character walking in the scene, with the
 * core's summary of every clip in the panel; a set whose skeletons differ is refused with the
 * banner naming the joint, and the previous character keeps walking. Skipped with a message when
 * ../shared (the real characters) is absent.
 */
import { existsSync, readFileSync, statSync } from 'node:fs';
import { basename } from 'node:path';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { launch, openPage, waitForApp } from './browser';

const MOTION = '../shared/motion-data';
const KAYKIT = `${MOTION}/kaykit-character-animations-cc0`;
const CMU = `${MOTION}/cmu-mocap-131-start-walk-stop`;
const HAVE_SHARED = existsSync(`${KAYKIT}/Rig_Medium_MovementAdvanced.glb`) && existsSync(`${CMU}/131_01.bvh`);

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

type Stride = {
  stride: {
    session: { agent(): { x: number; y: number }; simulation?: unknown };
    characterState: { figure?: { skinnedMeshes: unknown[]; root: { uuid: string } } };
  };
};

async function importFiles(page: Page, paths: string[]): Promise<void> {
  await page.locator('#character-file').setInputFiles(
    paths.map((p) => ({ name: basename(p), mimeType: p.endsWith('.bvh') ? 'text/plain' : 'model/gltf-binary', buffer: readFileSync(p) })),
  );
}

/** Waits for the import to reach walking; returns its seconds from the files. */
async function waitWalking(page: Page): Promise<number> {
  const note = page.getByTestId('character-note');
  await expect.poll(async () => note.getAttribute('data-stage'), { timeout: 120_000 }).toBe('walking');
  return Number(await note.getAttribute('data-ready-seconds'));
}

/** Whether agent 0 moves over half a second of the page's clock. */
async function agentMoves(page: Page): Promise<boolean> {
  const at = () => page.evaluate(() => (globalThis as unknown as Stride).stride.session.agent());
  const a = await at();
  await page.waitForTimeout(600);
  const b = await at();
  return Math.hypot(b.x - a.x, b.y - a.y) > 0.05;
}

/** A GLB with a node and no skin (nor mesh, nor clips). */
function unskinnedGlb(): Buffer {
  let json = JSON.stringify({ asset: { version: '2.0' }, nodes: [{ name: 'Hips' }], scenes: [{ nodes: [0] }], scene: 0 });
  while (json.length % 4 !== 0) json += ' ';
  const header = Buffer.alloc(20);
  header.write('glTF', 0, 'ascii');
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(20 + json.length, 8);
  header.writeUInt32LE(json.length, 12);
  header.write('JSON', 16, 'ascii');
  return Buffer.concat([header, Buffer.from(json, 'ascii')]);
}

const figureId = (page: Page) => page.evaluate(() => (globalThis as unknown as Stride).stride.characterState.figure?.root.uuid);

describe('importing characters', () => {
  it('a real GLB walks once ready, with the summary of its clips (left out with the reason, synthesized turns)', async (ctx) => {
    if (!HAVE_SHARED) {
      console.log(`skipped: ${MOTION} is absent`);
      ctx.skip();
      return;
    }
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    const file = `${KAYKIT}/Rig_Medium_MovementAdvanced.glb`;
    const before = await figureId(page);
    await importFiles(page, [file]);
    const seconds = await waitWalking(page);
    console.log(`${basename(file)} (${statSync(file).size} bytes): walking ${seconds.toFixed(2)} s after the files were given`);
    expect(await figureId(page)).not.toBe(before);
    await page.getByTestId('character-summary').screenshot({ path: 'test-results/character-summary.png' });
    expect(await agentMoves(page)).toBe(true);
    const summary = page.getByTestId('character-summary');
    const left = summary.locator('tbody[data-used="false"]');
    expect(await left.count()).toBeGreaterThan(0);
    expect(await left.first().textContent()).toMatch(/left out: \S+/);
    const synthesized = summary.locator('tbody[data-synthesized]');
    expect(await synthesized.count()).toBeGreaterThan(0);
    expect(await synthesized.first().textContent()).toMatch(/synthesized from \S+ at [+-]\d+ deg\/s/);
    expect(await summary.locator('tbody[data-used="true"]').first().textContent()).toMatch(/locomotion, forward/);
    // The policy panel checks and trains against the walking character's database and policy.
    expect(await page.locator('#policy-note').textContent()).toMatch(/motion database: Rig_Medium_MovementAdvanced\.glb \(40 intervals, K = \d+\); active policy: trained for Rig_Medium_MovementAdvanced\.glb/);
    expect(errors).toEqual([]);
    await page.close();
  }, 180_000);

  it('a set of two GLBs of one rig and a BVH set (a bone figure) walk; a mismatched set is refused and the previous keeps walking', async (ctx) => {
    if (!HAVE_SHARED) {
      console.log(`skipped: ${MOTION} is absent`);
      ctx.skip();
      return;
    }
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await importFiles(page, [`${KAYKIT}/Rig_Medium_MovementBasic.glb`, `${KAYKIT}/Rig_Medium_MovementAdvanced.glb`]);
    await waitWalking(page);
    expect(await agentMoves(page)).toBe(true);
    const summary = page.getByTestId('character-summary');
    const text = (await summary.textContent()) ?? '';
    expect(text).toMatch(/Walking_A/);
    expect(text).toMatch(/Running_Strafe_Left/);

    const note = page.getByTestId('character-note');
    await importFiles(page, [`${CMU}/131_01.bvh`, `${CMU}/131_02.bvh`]);
    await expect.poll(async () => note.getAttribute('data-stage'), { timeout: 10_000 }).not.toBe('walking');
    await waitWalking(page);
    expect(await note.textContent()).toMatch(/a bone figure of 31 joints/);
    await page.screenshot({ path: 'test-results/bvh-bone-figure.png' });
    const figure = () =>
      page.evaluate(() => {
        const f = (globalThis as unknown as Stride).stride.characterState.figure;
        return f ? { skinned: f.skinnedMeshes.length, id: f.root.uuid } : undefined;
      });
    const bones = await figure();
    expect(bones?.skinned).toBe(0);
    expect(await agentMoves(page)).toBe(true);

    // A KayKit GLB with a CMU BVH: the core names the first joint that differs.
    await importFiles(page, [`${KAYKIT}/Rig_Medium_MovementBasic.glb`, `${CMU}/131_01.bvh`]);
    const banner = page.getByTestId('error-banner');
    await expect.poll(async () => banner.isVisible(), { timeout: 30_000 }).toBe(true);
    const message = (await banner.textContent()) ?? '';
    console.log(`mismatched set: ${message}`);
    expect(message).toMatch(/Rig_Medium_MovementBasic\.glb \+ 131_01\.bvh could not be used: 131_01\.bvh: its skeleton differs from Rig_Medium_MovementBasic\.glb's: Rig_Medium_MovementBasic\.glb's joint 0 '\w+' is not in it/);
    expect(message).toMatch(/The previous character keeps walking/);
    expect((await figure())?.id).toBe(bones?.id);
    expect(await agentMoves(page)).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  }, 300_000);

  it('files dropped on the page are imported the same way', async (ctx) => {
    if (!HAVE_SHARED) {
      console.log(`skipped: ${MOTION} is absent`);
      ctx.skip();
      return;
    }
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    const files = [`${KAYKIT}/Knight.glb`, `${KAYKIT}/Rig_Medium_MovementBasic.glb`].map((p) => ({ name: basename(p), base64: readFileSync(p).toString('base64') }));
    await page.evaluate((given) => {
      const transfer = new DataTransfer();
      for (const f of given) {
        const bytes = Uint8Array.from(atob(f.base64), (c) => c.charCodeAt(0));
        transfer.items.add(new File([bytes], f.name, { type: 'model/gltf-binary' }));
      }
      window.dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, cancelable: true }));
    }, files);
    await waitWalking(page);
    // The Knight's mesh walks with the pack's clips.
    expect(await page.getByTestId('character-note').textContent()).toMatch(/Knight\.glb \+ Rig_Medium_MovementBasic\.glb: \d+ joints, 55 intervals/);
    expect(await agentMoves(page)).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  }, 120_000);

  it('a GLB with no skin and a file with no walk-like clip are refused with the core\'s message', async (ctx) => {
    if (!HAVE_SHARED) {
      console.log(`skipped: ${MOTION} is absent`);
      ctx.skip();
      return;
    }
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    const banner = page.getByTestId('error-banner');
    await page.locator('#character-file').setInputFiles({ name: 'unskinned.glb', mimeType: 'model/gltf-binary', buffer: unskinnedGlb() });
    await expect.poll(async () => banner.textContent(), { timeout: 30_000 }).toMatch(/unskinned\.glb could not be used: .*no skin/);
    // Knight.glb is a skinned character with no clips: nothing walks.
    await importFiles(page, [`${KAYKIT}/Knight.glb`]);
    await expect.poll(async () => banner.textContent(), { timeout: 30_000 }).toMatch(/Knight\.glb could not be used: .*no locomotion found/);
    expect(await agentMoves(page)).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  }, 120_000);

  it('times every shared character from the files to walking (logged; the issue\'s target is under 3 s)', async (ctx) => {
    if (!HAVE_SHARED) {
      console.log(`skipped: ${MOTION} is absent`);
      ctx.skip();
      return;
    }
    const { page } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    const sets = [
      [`${KAYKIT}/Rig_Medium_General.glb`],
      [`${KAYKIT}/Rig_Medium_MovementAdvanced.glb`],
      [`${KAYKIT}/Rig_Medium_MovementBasic.glb`],
      [`${KAYKIT}/Rig_Medium_MovementBasic.glb`, `${KAYKIT}/Rig_Medium_MovementAdvanced.glb`],
      [`${KAYKIT}/Knight.glb`, `${KAYKIT}/Rig_Medium_MovementBasic.glb`],
      [`${MOTION}/threejs-robotexpressive/RobotExpressive.glb`],
      [`${MOTION}/quaternius-cyberpunk-cc0/Character.glb`],
      [`${MOTION}/khronos-cesiumman/CesiumMan.glb`],
      [`${CMU}/131_01.bvh`, `${CMU}/131_02.bvh`],
    ].filter((set) => set.every((p) => existsSync(p)));
    const note = page.getByTestId('character-note');
    const banner = page.getByTestId('error-banner');
    let advanced = NaN;
    for (const set of sets) {
      await page.evaluate(() => document.querySelector('[data-testid="character-note"]')?.removeAttribute('data-stage'));
      await page.evaluate(() => document.querySelector('[data-testid="error-banner"]')?.setAttribute('hidden', ''));
      await importFiles(page, set);
      await expect
        .poll(async () => ((await note.getAttribute('data-stage')) === 'walking' ? 'walking' : (await banner.isVisible()) ? 'refused' : 'busy'), { timeout: 120_000 })
        .not.toBe('busy');
      const bytes = set.reduce((n, p) => n + statSync(p).size, 0);
      const name = set.map((p) => basename(p)).join(' + ');
      if ((await note.getAttribute('data-stage')) === 'walking') {
        const seconds = Number(await note.getAttribute('data-ready-seconds'));
        const caption = await page.getByTestId('character-summary').locator('caption').textContent();
        console.log(`timing: ${name}, ${bytes} bytes: ${caption}; walking after ${seconds.toFixed(2)} s`);
        if (name === 'Rig_Medium_MovementAdvanced.glb') advanced = seconds;
      } else {
        console.log(`timing: ${name}, ${bytes} bytes: refused: ${(await banner.textContent())?.trim()}`);
      }
    }
    expect(advanced).toBeLessThan(10);
    await page.close();
  }, 600_000);
});
