/**
 * Importing characters in the built page (issue #15): a real GLB, a set of two GLBs of one rig,
 * a BVH set drawn as a bone figure each end with that character walking in the scene, with the
 * core's summary of every clip in the panel; a set whose skeletons differ is refused with the
 * banner naming the joint, and the previous character keeps walking. Skipped with a message when
 * ../shared (the real characters) is absent. The 3 MB GLB with 7 clips is made at test
 * time from a shared character (`glb-3mb.ts`) and timed from the files to walking, stage by stage.
 */
import { existsSync, mkdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { basename } from 'node:path';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { launch, openPage, waitForApp } from './browser';
import { CLIPS_3MB, makeGlb3Mb } from './glb-3mb';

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

  it('the issue\'s 3 MB GLB with 7 clips walks, with its stages shown and the summary of its 7 clips (timed: logged, the target is under 3 s)', async (ctx) => {
    const glb = HAVE_SHARED ? makeGlb3Mb() : undefined;
    if (!glb) {
      console.log(`skipped: ${MOTION} is absent (the 3 MB GLB is made from its Quaternius character)`);
      ctx.skip();
      return;
    }
    mkdirSync('test-results', { recursive: true });
    writeFileSync('test-results/character-3mb.glb', glb.bytes);
    console.log(
      `character-3mb.glb: ${glb.bytes.length} bytes: ${glb.clips.length} clips (${glb.clipBytes} bytes of keys), ` +
        `a skinned mesh of ${glb.vertices} vertices and ${glb.triangles} triangles (${glb.meshBytes} bytes; the source's ${glb.sourceVertices} and ${glb.sourceTriangles}), ` +
        `a 1024 x 1024 PNG texture of ${glb.textureBytes} bytes`,
    );
    expect(glb.clips).toHaveLength(7);
    const rounds = Number(process.env.STRIDE_GLB3MB_ROUNDS ?? 3);
    const times: number[] = [];
    for (let round = 1; round <= rounds; round++) {
      // A fresh page each round, as a user who opens the page and gives it the file.
      const { page, errors } = await openPage(browser, inject('pageUrl'));
      await waitForApp(page);
      // Every change of the note the user sees, with its stage, progress bar and time.
      await page.evaluate(() => {
        const note = document.querySelector('[data-testid="character-note"]') as HTMLElement;
        const progress = document.getElementById('character-progress') as HTMLProgressElement;
        const seen: { stage: string; text: string; progress: number; at: number }[] = [];
        (globalThis as unknown as { stagesSeen: typeof seen }).stagesSeen = seen;
        const record = () => {
          const last = seen[seen.length - 1];
          const text = note.textContent ?? '';
          if (note.dataset.stage && (last?.stage !== note.dataset.stage || last.text !== text)) {
            seen.push({ stage: note.dataset.stage, text, progress: progress.value, at: performance.now() });
          }
        };
        new MutationObserver(record).observe(note, { attributes: true, childList: true, characterData: true, subtree: true });
      });
      await page.locator('#character-file').setInputFiles({ name: 'character-3mb.glb', mimeType: 'model/gltf-binary', buffer: glb.bytes });
      const seconds = await waitWalking(page);
      times.push(seconds);
      const seen = await page.evaluate(() => (globalThis as unknown as { stagesSeen: { stage: string; text: string; progress: number; at: number }[] }).stagesSeen);
      const stages = seen.map((s) => s.stage).filter((s, i, all) => all[i - 1] !== s);
      const t0 = seen[0]?.at ?? 0;
      const entered = stages.map((stage) => `${stage} at ${((seen.find((s) => s.stage === stage)!.at - t0) / 1000).toFixed(2)} s`);
      const percents = seen.filter((s) => s.stage === 'training').map((s) => /(\d+)%/.exec(s.text)?.[1]);
      const note = page.getByTestId('character-note');
      const caption = await page.getByTestId('character-summary').locator('caption').textContent();
      console.log(
        `timing (round ${round}): character-3mb.glb, ${glb.bytes.length} bytes: ${caption}; walking after ${seconds.toFixed(2)} s; ` +
          `stages seen: ${entered.join(', ')} (training shown at ${percents.join(', ')}%); steps: ${await note.getAttribute('data-timings')}`,
      );
      expect(stages).toEqual(['importing', 'building', 'training', 'walking']);
      expect(percents.length).toBeGreaterThan(1);
      expect(Math.max(...seen.map((s) => s.progress))).toBe(1);

      // It walks, as the 3 MB file's skinned mesh.
      expect(await agentMoves(page)).toBe(true);
      const skinned = await page.evaluate(() => (globalThis as unknown as Stride).stride.characterState.figure?.skinnedMeshes.length);
      expect(skinned).toBeGreaterThan(0);
      expect(await note.textContent()).toMatch(/character-3mb\.glb: \d+ joints, \d+ intervals, K = \d+; walking/);

      // The summary: the 7 file clips, used or left out with the reason, their intervals, the synthesized ones.
      const summary = page.getByTestId('character-summary');
      expect(caption).toMatch(/^7 clips, [1-6] used, [1-9]\d* synthesized .*, [1-9]\d* intervals$/);
      const fileClips = summary.locator('tbody:not([data-synthesized])');
      expect(await fileClips.count()).toBe(7);
      const names = await fileClips.evaluateAll((bodies) => bodies.map((b) => (b as HTMLElement).dataset.clip));
      expect(names.map((n) => n?.replace(/^CharacterArmature\|/, '')).sort()).toEqual([...CLIPS_3MB].sort());
      const left = summary.locator('tbody[data-used="false"]:not([data-synthesized])');
      expect(await left.count()).toBeGreaterThan(0);
      for (const text of await left.allTextContents()) expect(text).toMatch(/left out: \S+/);
      expect(await summary.locator('tbody[data-used="true"]:not([data-synthesized])').first().textContent()).toMatch(/locomotion, forward/);
      const synthesized = summary.locator('tbody[data-synthesized]');
      expect(await synthesized.count()).toBeGreaterThan(0);
      expect(await synthesized.first().textContent()).toMatch(/synthesized from \S+/);
      if (round === 1) {
        const rows = await fileClips.evaluateAll((bodies) =>
          bodies.map((b) => `${(b as HTMLElement).dataset.clip}: ${b.querySelector('tr td:nth-child(2)')?.textContent}, ${b.querySelector('td.why')?.textContent}`),
        );
        console.log(`character-3mb.glb's clips: ${rows.join('; ')}`);
        const made = await synthesized.evaluateAll((bodies) => bodies.map((b) => (b as HTMLElement).dataset.clip));
        console.log(`character-3mb.glb's synthesized clips: ${made.join('; ')}`);
        await summary.screenshot({ path: 'test-results/character-3mb-summary.png' });
        await page.screenshot({ path: 'test-results/character-3mb.png' });
      }
      expect(errors).toEqual([]);
      await page.close();
    }
    const sorted = [...times].sort((a, b) => a - b);
    console.log(
      `timing: character-3mb.glb, ${rounds} rounds: median ${sorted[Math.floor(sorted.length / 2)]!.toFixed(2)} s, ` +
        `range ${sorted[0]!.toFixed(2)}-${sorted[sorted.length - 1]!.toFixed(2)} s (the issue's target: under 3 s)`,
    );
  }, 600_000);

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
        console.log(`timing: ${name}, ${bytes} bytes: ${caption}; walking after ${seconds.toFixed(2)} s; steps: ${await note.getAttribute('data-timings')}`);
        if (name === 'Rig_Medium_MovementAdvanced.glb') advanced = seconds;
      } else {
        console.log(`timing: ${name}, ${bytes} bytes: refused: ${(await banner.textContent())?.trim()}`);
      }
    }
    expect(advanced).toBeLessThan(10);
    await page.close();
  }, 600_000);
});
