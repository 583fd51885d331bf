/**
 * The fuzzy engine as WebAssembly in Chromium, measured (not a timed test): `npm run
 * bench:fuzzy-wasm` sets VITE_STRIDE_FUZZY_BENCH=1, runs `stride fuzzy bench` natively on the same
 * engine and inputs, then this file, and both print nanoseconds per evaluation. Skipped in the
 * ordinary test run and where the reference data (`../shared`) is absent.
 */
import { expect, it } from 'vitest';
import { RawEngine } from '../../web/wasm-pkg/stride_wasm.js';
import { loadCore } from '../../web/bridge/core';

/** `../shared/fuzzy-reference/nav_bench.fll`, put in by vite.config.ts for the benchmark run. */
declare const __STRIDE_NAV_BENCH_FLL__: string;

const ENABLED = import.meta.env.VITE_STRIDE_FUZZY_BENCH === '1';
const ROWS = 10_000;

/** The inputs `stride fuzzy inputs ENGINE --count N` writes: 10% past each input's range. */
function inputs(ranges: [number, number][], rows: number): Float64Array {
  const steps = [Math.SQRT2, Math.sqrt(3)];
  const out = new Float64Array(rows * ranges.length);
  for (let k = 0; k < rows; k++) {
    ranges.forEach(([min, max], i) => {
      const u = ((k + 0.5) * (steps[i % steps.length] ?? Math.SQRT2)) % 1;
      out[k * ranges.length + i] = min - 0.1 * (max - min) + 1.2 * (max - min) * u;
    });
  }
  return out;
}

it('measures the WebAssembly fuzzy engine on nav_bench.fll', async (ctx) => {
  if (!ENABLED) {
    console.log('skipped: a measurement, run with `npm run bench:fuzzy-wasm`');
    ctx.skip();
    return;
  }
  const fll = __STRIDE_NAV_BENCH_FLL__;
  if (fll === '') {
    console.log('skipping: ../shared (reference data) is absent');
    ctx.skip();
    return;
  }
  await loadCore();
  // `bench` is only in the module `scripts/build-wasm.sh --bench` builds (not the page's).
  const engine = new RawEngine(fll) as RawEngine & { bench?: (inputs: Float64Array, runs: number) => number };
  const bench = engine.bench?.bind(engine);
  if (!bench) throw new Error('no RawEngine.bench: build the module with `scripts/build-wasm.sh --bench`');
  const ranges: [number, number][] = [];
  for (let i = 0; i < engine.inputCount(); i++) {
    const [min = 0, max = 1] = Array.from(engine.inputRange(i));
    ranges.push([min, max]);
  }
  const rows = inputs(ranges, ROWS);
  const medians: number[] = [];
  for (let round = 0; round < 5; round++) medians.push(bench(rows, 20));
  medians.sort((a, b) => a - b);
  console.log(`wasm in Chromium: ${medians[2]!.toFixed(0)} ns per evaluation (median of 5 rounds x 20 runs x ${ROWS} rows)`);
  expect(medians[2]).toBeGreaterThan(0);
  engine.free();
});
