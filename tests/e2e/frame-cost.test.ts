/**
 * Frame cost of the built page, measured (not a timed test): `npm run bench:frame` sets
 * STRIDE_FRAME_BENCH=1 and prints, per scene, canvas size and quality level, the median
 * JavaScript time of a frame (core step + pose upload + render call, as the page measures it,
 * each frame on its own), the draw calls of a frame and the frame rate, on the cluttered preset
 * (28 obstacles) with one character and with 50 agents (the preset plus a seeded crowd of 49: 9
 * skinned characters, 41 instanced figures at levels 0-1, fewer skinned at 2-3). Skipped in the
 * ordinary test run.
 *
 * Choices, all optional:
 * - STRIDE_FRAME_BENCH_QUICK=1: only 1280x720 at the page's starting level (2);
 * - STRIDE_FRAME_BENCH_LEVELS=0,1, STRIDE_FRAME_BENCH_AGENTS=1,50, STRIDE_FRAME_BENCH_VIEWPORTS=1280x720;
 * - STRIDE_FRAME_BENCH_PAGES=a/,b/: builds of the page under the served `dist/` (copies of `dist/`
 *   from two versions), measured in alternation, so an A/B comparison sees the same load;
 * - STRIDE_FRAME_BENCH_ROUNDS=3: each setting that many times (alternating pages), with the
 *   median of the rounds' medians at the end;
 * - STRIDE_FRAME_BENCH_TRACE=1: also a Chrome trace of the sampling window, for the main thread's
 *   animation-frame callback of the page: wall time (`dur`) against thread CPU time (`tdur`), which
 *   tells work from waiting or being preempted, and the GPU process's CPU time per frame.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import type { Browser, CDPSession, Page } from 'playwright-core';
import { launch, openPage, waitForApp } from './browser';

const ENABLED = process.env.STRIDE_FRAME_BENCH === '1';
const QUICK = process.env.STRIDE_FRAME_BENCH_QUICK === '1';
const TRACE = process.env.STRIDE_FRAME_BENCH_TRACE === '1';

function listOf(name: string, fallback: string[]): string[] {
  const value = process.env[name];
  return value ? value.split(',').map((s) => s.trim()) : fallback;
}

function viewportOf(text: string): { width: number; height: number } {
  const [width, height] = text.split('x').map(Number);
  if (!(width! > 0 && height! > 0)) throw new Error(`STRIDE_FRAME_BENCH_VIEWPORTS: "${text}" is not WIDTHxHEIGHT`);
  return { width: width!, height: height! };
}

const LEVELS = listOf('STRIDE_FRAME_BENCH_LEVELS', QUICK ? ['2'] : ['0', '1', '2', '3']).map(Number);
const AGENTS = listOf('STRIDE_FRAME_BENCH_AGENTS', ['1', '50']).map(Number);
const VIEWPORTS = listOf('STRIDE_FRAME_BENCH_VIEWPORTS', QUICK ? ['1280x720'] : ['1280x720', '640x360']).map(viewportOf);
const PAGES = listOf('STRIDE_FRAME_BENCH_PAGES', ['']);
const ROUNDS = Math.max(1, Number(process.env.STRIDE_FRAME_BENCH_ROUNDS ?? 1));

let browser: Browser;
beforeAll(async () => {
  if (ENABLED) browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

const median = (xs: number[]): number => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)] ?? NaN;
const load = (): string => loadavg().map((l) => l.toFixed(2)).join(' ');

interface Split {
  stepMs: number;
  figuresMs: number;
  renderMs: number;
  steps: number;
}

interface Sample {
  js: number;
  /** The slowest frame's JavaScript, ms. */
  maxJs: number;
  step: number;
  figures: number;
  render: number;
  steps: number;
  calls: number;
  fps: number;
  frames: number;
  trace?: TraceFigures;
}

/**
 * STRIDE_FRAME_BENCH_PRESET=name opens that preset of public/scenes/ (a crowd scenario, such as
 * `crossing-200`: the page's own presets have room for at most about 70 agents) with the agents
 * it holds, instead of the cluttered preset and a seeded crowd.
 */
const PRESET = process.env.STRIDE_FRAME_BENCH_PRESET;

/** Opens the page on the preset `PRESET` (its own agents, whatever `agents` says). */
async function openPreset(page: Page, preset: string): Promise<Page> {
  await expect.poll(async () => page.locator(`#preset option[value="${preset}"]`).count()).toBe(1);
  await page.locator('#preset').selectOption(preset);
  await expect
    .poll(async () => page.evaluate(() => (globalThis as unknown as { stride: { session: { simulation?: { agentCount: number } } } }).stride.session.simulation?.agentCount ?? 0))
    .toBeGreaterThan(1);
  return page;
}

/** Opens the page on the cluttered preset with `agents` agents in all. */
async function openScene(url: string, agents: number, viewport: { width: number; height: number }): Promise<Page> {
  const { page } = await openPage(browser, url, { width: viewport.width + 340, height: viewport.height });
  await waitForApp(page);
  if (PRESET) return openPreset(page, PRESET);
  const cluttered = page.locator('#preset option[value="cluttered"]');
  await expect.poll(async () => (await cluttered.textContent()) ?? '').toMatch(/cluttered/);
  if (!(await cluttered.isDisabled())) await page.locator('#preset').selectOption('cluttered');
  await expect.poll(async () => page.evaluate(() => (globalThis as unknown as { stride: { doc: { obstacles?: unknown[] } } }).stride.doc.obstacles?.length)).toBe(28);
  if (agents > 1) {
    await page.locator('#crowd-count').fill(String(agents - 1));
    await page.locator('#crowd-add').click();
    await expect
      .poll(async () => page.evaluate(() => (globalThis as unknown as { stride: { session: { simulation?: { agentCount: number } } } }).stride.session.simulation?.agentCount))
      .toBe(agents);
  }
  return page;
}

/** Holds the level fixed (the governor would move it) and lets the change settle. */
async function holdLevel(page: Page, level: number): Promise<void> {
  await page.evaluate(async (lv) => {
    type App = { quality: { level: number; observe(s: number): boolean }; applyQuality(): void };
    const app = (globalThis as unknown as { stride: App }).stride;
    app.quality.observe = () => false;
    app.quality.level = lv;
    app.applyQuality();
    await new Promise((r) => setTimeout(r, 1500));
  }, level);
}

/** 5 s of the page's own per-frame figures, read each animation frame. */
async function sampleFrames(page: Page): Promise<{ js: number[]; frames: number[]; split: Split[]; calls: number[] }> {
  return page.evaluate(async () => {
    type App = { lastJsFrameMs: number; lastFrameSplit: Split; stage: { renderer: { info: { render: { calls: number } } } } };
    const app = (globalThis as unknown as { stride: App }).stride;
    const js: number[] = [];
    const frames: number[] = [];
    const split: Split[] = [];
    const calls: number[] = [];
    let last = performance.now();
    const end = last + 5000;
    await new Promise<void>((done) => {
      const tick = (now: number): void => {
        frames.push(now - last);
        last = now;
        js.push(app.lastJsFrameMs);
        split.push({ ...app.lastFrameSplit });
        calls.push(app.stage.renderer.info.render.calls);
        if (now < end) requestAnimationFrame(tick);
        else done();
      };
      requestAnimationFrame(tick);
    });
    return { js, frames, split, calls };
  });
}

/**
 * STRIDE_FRAME_BENCH_DRAG=k drags obstacle k with the mouse while the frames are sampled (back
 * and forth along x for most of the 5 s, a move every 50 ms, as a hand drags): the issue's
 * "a dragged obstacle among 200 agents costs no frame over 16 ms of JavaScript".
 */
const DRAG = process.env.STRIDE_FRAME_BENCH_DRAG;

async function dragObstacle(page: Page, index: number): Promise<void> {
  const centre = (): Promise<number[] | undefined> =>
    page.evaluate((i) => (globalThis as unknown as { stride: { doc: { obstacles?: { center: number[] }[] } } }).stride.doc.obstacles?.[i]?.center, index);
  const before = await centre();
  const [x, y] = await page.evaluate(
    (i) => (globalThis as unknown as { stride: { screenOf(what: string, index?: number): [number, number] } }).stride.screenOf('obstacle', i),
    index,
  );
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 80; k++) {
    await page.mouse.move(x + 40 * Math.sin(k / 8), y);
    await new Promise((r) => setTimeout(r, 50));
  }
  await page.mouse.up();
  // A drag that missed the obstacle would measure nothing.
  const after = await centre();
  console.log(`dragged obstacle ${index} from ${JSON.stringify(before)} to ${JSON.stringify(after)}`);
  expect(after).not.toEqual(before);
}

async function measure(url: string, agents: number, viewport: { width: number; height: number }, level: number): Promise<Sample> {
  const page = await openScene(url, agents, viewport);
  await holdLevel(page, level);
  const cdp = TRACE ? await page.context().newCDPSession(page) : undefined;
  const events = cdp ? await startTrace(cdp) : undefined;
  const [stats] = await Promise.all([sampleFrames(page), DRAG === undefined ? Promise.resolve() : dragObstacle(page, Number(DRAG))]);
  const trace = cdp && events ? figuresOf(await endTrace(cdp, events)) : undefined;
  expect(stats.frames.length).toBeGreaterThan(3);
  await page.close();
  const part = (k: keyof Split): number => median(stats.split.map((s) => s[k]));
  return {
    js: median(stats.js),
    maxJs: Math.max(...stats.js),
    step: part('stepMs'),
    figures: part('figuresMs'),
    render: part('renderMs'),
    steps: part('steps'),
    calls: median(stats.calls),
    fps: 1000 / median(stats.frames),
    frames: stats.js.length,
    trace,
  };
}

function describeSample(s: Sample): string {
  const trace = s.trace
    ? `; trace: page's frame callback wall ${s.trace.wallMs.toFixed(2)} ms, cpu ${s.trace.cpuMs.toFixed(2)} ms ` +
      `(${s.trace.callbacks} callbacks), GPU process cpu ${s.trace.gpuCpuMsPerFrame.toFixed(2)} ms per frame`
    : '';
  return (
    `js ${s.js.toFixed(2)} ms (max ${s.maxJs.toFixed(2)}; core ${s.step.toFixed(2)} for ${s.steps} steps, figures and panels ${s.figures.toFixed(2)}, ` +
    `render call ${s.render.toFixed(2)}; median of ${s.frames} frames), ${s.calls} draw calls, ${s.fps.toFixed(1)} fps${trace}`
  );
}

// --- Chrome trace -------------------------------------------------------------------------------

interface TraceEvent {
  name: string;
  ph: string;
  pid: number;
  tid: number;
  ts: number;
  dur?: number;
  tdur?: number;
  args?: { name?: string; data?: { url?: string } };
}

interface TraceFigures {
  /** Median wall time of the page's own animation-frame callback (App.frame and its loop), ms. */
  wallMs: number;
  /** Median thread CPU time of the same callbacks, ms. */
  cpuMs: number;
  callbacks: number;
  /** CPU time of the GPU process's main thread (where SwiftShader's commands are issued) per frame, ms. */
  gpuCpuMsPerFrame: number;
}

/** STRIDE_FRAME_BENCH_TRACE_CATEGORIES adds categories (e.g. `gpu`) for a look at the raw trace. */
const TRACE_CATEGORIES = ['devtools.timeline', 'disabled-by-default-devtools.timeline', 'toplevel', '__metadata', ...listOf('STRIDE_FRAME_BENCH_TRACE_CATEGORIES', [])];
/** STRIDE_FRAME_BENCH_TRACE_DIR=dir writes each raw trace there (Chrome's JSON trace format). */
const TRACE_DIR = process.env.STRIDE_FRAME_BENCH_TRACE_DIR;
let traces = 0;

async function startTrace(cdp: CDPSession): Promise<TraceEvent[]> {
  const events: TraceEvent[] = [];
  cdp.on('Tracing.dataCollected', (e) => events.push(...(e.value as unknown as TraceEvent[])));
  await cdp.send('Tracing.start', { transferMode: 'ReportEvents', traceConfig: { includedCategories: TRACE_CATEGORIES } });
  return events;
}

async function endTrace(cdp: CDPSession, events: TraceEvent[]): Promise<TraceEvent[]> {
  const complete = new Promise<void>((done) => cdp.once('Tracing.tracingComplete', () => done()));
  await cdp.send('Tracing.end');
  await complete;
  if (TRACE_DIR) {
    mkdirSync(TRACE_DIR, { recursive: true });
    writeFileSync(join(TRACE_DIR, `frame-trace-${++traces}.json`), JSON.stringify({ traceEvents: events }));
  }
  return events;
}

function threadNamed(events: TraceEvent[], name: string): { pid: number; tid: number }[] {
  return events.filter((e) => e.ph === 'M' && e.name === 'thread_name' && e.args?.name === name).map((e) => ({ pid: e.pid, tid: e.tid }));
}

/**
 * The page's frame callback is the FireAnimationFrame whose FunctionCall runs the built page's
 * script (the benchmark's own sampling callback runs too, from an evaluated script).
 */
function figuresOf(events: TraceEvent[]): TraceFigures {
  const fires = events.filter((e) => e.name === 'FireAnimationFrame' && e.ph === 'X' && e.dur !== undefined);
  const calls = events.filter((e) => e.name === 'FunctionCall' && e.ph === 'X' && (e.args?.data?.url ?? '').includes('/assets/'));
  const ours = fires.filter((f) => calls.some((c) => c.pid === f.pid && c.tid === f.tid && c.ts >= f.ts && c.ts <= f.ts + f.dur!));
  const main = ours[0];
  const gpu = threadNamed(events, 'CrGpuMain');
  const tasks = events.filter(
    (e) => e.ph === 'X' && (e.name === 'ThreadControllerImpl::RunTask' || e.name === 'RunTask') && gpu.some((t) => t.pid === e.pid && t.tid === e.tid),
  );
  // RunTask and ThreadControllerImpl::RunTask nest; count only the outermost.
  const outer = tasks.filter((t) => !tasks.some((u) => u !== t && u.tid === t.tid && u.ts <= t.ts && u.ts + u.dur! >= t.ts + t.dur! && (u.ts < t.ts || u.dur! > t.dur!)));
  const gpuCpu = outer.reduce((sum, t) => sum + (t.tdur ?? 0), 0) / 1000;
  const frames = main ? fires.filter((f) => f.pid === main.pid && f.tid === main.tid && ours.includes(f)).length : 0;
  return {
    wallMs: median(ours.map((f) => f.dur! / 1000)),
    cpuMs: median(ours.map((f) => (f.tdur ?? NaN) / 1000)),
    callbacks: frames,
    gpuCpuMsPerFrame: frames > 0 ? gpuCpu / frames : NaN,
  };
}

// --- the measurement ----------------------------------------------------------------------------

it('measures the frame cost', async (ctx) => {
  if (!ENABLED) {
    console.log('skipped: a measurement, run with `npm run bench:frame`');
    ctx.skip();
    return;
  }
  const rows: string[] = [];
  for (const agents of AGENTS) {
    for (const viewport of VIEWPORTS) {
      for (const level of LEVELS) {
        const setting = `${PRESET ? `preset ${PRESET}` : agents === 1 ? "1 character" : `${agents} agents`}, ${viewport.width}x${viewport.height} level ${level}`;
        const byPage = new Map<string, Sample[]>(PAGES.map((p) => [p, []]));
        for (let round = 0; round < ROUNDS; round++) {
          for (const path of PAGES) {
            const sample = await measure(new URL(path, inject('pageUrl')).href, agents, viewport, level);
            byPage.get(path)!.push(sample);
            console.log(`${setting}${path ? ` page ${path}` : ''} round ${round + 1}: ${describeSample(sample)}; load ${load()}`);
          }
        }
        for (const [path, samples] of byPage) {
          const of = (k: 'js' | 'step' | 'figures' | 'render' | 'calls' | 'fps'): number => median(samples.map((s) => s[k]));
          const traced = samples.filter((s) => s.trace);
          const trace = traced.length
            ? `; trace wall ${median(traced.map((s) => s.trace!.wallMs)).toFixed(2)} cpu ${median(traced.map((s) => s.trace!.cpuMs)).toFixed(2)} ` +
              `gpu-process ${median(traced.map((s) => s.trace!.gpuCpuMsPerFrame)).toFixed(2)} ms`
            : '';
          rows.push(
            `${setting}${path ? ` page ${path}` : ''}: js ${of('js').toFixed(2)} ms (core ${of('step').toFixed(2)}, figures ${of('figures').toFixed(2)}, ` +
              `render call ${of('render').toFixed(2)}), ${of('calls')} draw calls, ${of('fps').toFixed(1)} fps${trace} ` +
              `[median of ${samples.length} rounds]`,
          );
        }
      }
    }
  }
  console.log(`${rows.join('\n')}\nload average at the end: ${load()}`);
}, 3_600_000);
