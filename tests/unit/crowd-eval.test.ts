/**
 * How crowds fare, measured (not a timed test): `npm run bench:crowd` sets STRIDE_CROWD_EVAL=1
 * and walks the page's own crowds, `withCrowd` of web/scene-doc/crowd-layout.ts on the three
 * presets, through `stride sim --json` (release build), then prints every agent's outcomes
 * counted per preset and crowd size: reached, collisions (and how many with another agent),
 * stuck. Settings: STRIDE_CROWD_SIZES (extra agents, default "5,15"), STRIDE_CROWD_SEEDS
 * (default 12), STRIDE_CROWD_BIN (default rust-core/target/release/stride). docs/walk.md,
 * section 8, quotes its figures. Skipped in the ordinary test run.
 */
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { it } from 'vitest';
import { withCrowd } from '../../web/scene-doc/crowd-layout';
import type { SceneDoc } from '../../web/share/scene-doc';

const ENABLED = process.env.STRIDE_CROWD_EVAL === '1';
const run = promisify(execFile);

interface Crowd {
  agents: number;
  reached: number;
  collision: number;
  agent_collisions: number;
  stuck: number;
  timeout: number;
}

it('walks the page\'s crowds and counts their outcomes', { timeout: 3_600_000 }, async (ctx) => {
  if (!ENABLED) {
    console.log('skipped: a measurement, run with `npm run bench:crowd`');
    ctx.skip();
    return;
  }
  const bin = process.env.STRIDE_CROWD_BIN ?? 'rust-core/target/release/stride';
  const sizes = (process.env.STRIDE_CROWD_SIZES ?? '5,15').split(',').map(Number);
  const seeds = Number(process.env.STRIDE_CROWD_SEEDS ?? 12);
  const dir = mkdtempSync(join(tmpdir(), 'stride-crowd-'));
  const jobs: { key: string; file: string }[] = [];
  for (const preset of ['sparse', 'semi-cluttered', 'cluttered']) {
    const doc = JSON.parse(readFileSync(`public/scenes/${preset}.json`, 'utf8')) as SceneDoc;
    for (const size of sizes) {
      for (let seed = 1; seed <= seeds; seed++) {
        const file = join(dir, `${preset}-${size}-${seed}.json`);
        writeFileSync(file, JSON.stringify(withCrowd(doc, size, seed)));
        jobs.push({ key: `${preset}, ${size} extra agents`, file });
      }
    }
  }
  const totals = new Map<string, Crowd>();
  const add = (key: string, c: Crowd): void => {
    const t = totals.get(key) ?? { agents: 0, reached: 0, collision: 0, agent_collisions: 0, stuck: 0, timeout: 0 };
    for (const k of Object.keys(t) as (keyof Crowd)[]) t[k] += c[k];
    totals.set(key, t);
  };
  // Two at a time: the machine has two cores.
  let next = 0;
  const worker = async (): Promise<void> => {
    while (next < jobs.length) {
      const job = jobs[next++]!;
      const { stdout } = await run(bin, ['sim', job.file, '--json'], { maxBuffer: 64 * 1024 * 1024 });
      const crowd = (JSON.parse(stdout) as { crowd: Crowd }).crowd;
      add(job.key, crowd);
      add('all', crowd);
    }
  };
  await Promise.all([worker(), worker()]);
  rmSync(dir, { recursive: true, force: true });
  for (const [key, t] of [...totals].sort(([a], [b]) => a.localeCompare(b))) {
    const pct = ((100 * t.reached) / t.agents).toFixed(1);
    console.log(
      `crowd-eval ${key}: ${t.agents} agents, reached ${pct}%, collisions ${t.collision} (${t.agent_collisions} with another agent), stuck ${t.stuck}, timeouts ${t.timeout}`,
    );
  }
});
