/**
 * The crowd benchmark as WebAssembly in Chromium, measured (not a timed test): `npm run
 * bench:sim-wasm` runs `stride bench sim` natively, then this file with the same scene
 * (VITE_STRIDE_SIM_BENCH="agents obstacles steps rounds seed warmup"), and compares. Each
 * measurement prints one `sim-bench-wasm {json}` line. Skipped in the ordinary test run.
 */
import { expect, it } from 'vitest';
import * as wasm from '../../web/wasm-pkg/stride_wasm.js';
import { RawCharacter } from '../../web/wasm-pkg/stride_wasm.js';
import { loadCore } from '../../web/bridge/core';
import { publicFile } from './public-file';

const SETTINGS = import.meta.env.VITE_STRIDE_SIM_BENCH as string | undefined;

/** `RawCrowdBench`, only in the module `scripts/build-wasm.sh --bench` builds (not the page's). */
interface CrowdBench {
  run(steps: number): string;
  stateHash(): string;
  free(): void;
}
type CrowdBenchClass = new (
  character: RawCharacter,
  agents: number,
  obstacles: number,
  seed: number,
  measureFeet: boolean,
) => CrowdBench;

function median(values: number[]): number {
  const v = [...values].sort((a, b) => a - b);
  const mid = Math.floor(v.length / 2);
  return v.length % 2 === 1 ? v[mid]! : 0.5 * (v[mid - 1]! + v[mid]!);
}

async function bytes(path: string): Promise<Uint8Array> {
  const response = await publicFile(path);
  if (!response) throw new Error(`public/${path} is not served`);
  return new Uint8Array(await response.arrayBuffer());
}

it('measures the crowd benchmark in WebAssembly', { timeout: 900_000 }, async (ctx) => {
  if (!SETTINGS) {
    console.log('skipped: a measurement, run with `npm run bench:sim-wasm`');
    ctx.skip();
    return;
  }
  const [agents = 1000, obstacles = 50, steps = 300, rounds = 3, seed = 1, warmup = 60] = SETTINGS.split(/\s+/).map(Number);
  const RawCrowdBench = (wasm as unknown as { RawCrowdBench?: CrowdBenchClass }).RawCrowdBench;
  if (!RawCrowdBench) throw new Error('no RawCrowdBench: build the module with `scripts/build-wasm.sh --bench`');
  await loadCore();
  const text = (b: Uint8Array) => new TextDecoder().decode(b);
  const character = new RawCharacter(
    text(await bytes('motion/default-db.json')),
    await bytes('models/character.glb'),
    text(await bytes('policies/default-policy.json')),
  );
  // Feet on and off side by side, round after round, as `stride bench sim --feet both` does.
  const benches = [true, false].map((feet) => new RawCrowdBench(character, agents, obstacles, seed, feet));
  for (const b of benches) b.run(warmup);
  const ns: number[][] = benches.map(() => []);
  for (let r = 0; r < rounds; r++) {
    benches.forEach((b, k) => {
      const report = JSON.parse(b.run(steps)) as { ns_per_agent_step: number };
      ns[k]!.push(report.ns_per_agent_step);
    });
  }
  benches.forEach((b, k) => {
    const line = {
      measure_feet: k === 0,
      agents,
      obstacles,
      steps,
      rounds,
      ns_per_agent_step: median(ns[k]!),
      ns_per_agent_step_rounds: ns[k],
      state_hash: b.stateHash(),
    };
    console.log(`sim-bench-wasm ${JSON.stringify(line)}`);
    expect(line.ns_per_agent_step).toBeGreaterThan(0);
    b.free();
  });
  character.free();
});
