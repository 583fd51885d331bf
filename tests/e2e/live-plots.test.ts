/**
 * The fuzzy panel follows the planner as it decides: while the character walks, the values the
 * input plots mark (their `data-value`) change from one decision to the next without anyone
 * touching the sliders, and equal the inputs and outputs the core's planner reports for that
 * decision; clicking another agent of a crowd shows its planner; paused, a slider tries another
 * input and "Back to live" returns to the decision.
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { launch, openPage, waitForApp } from './browser';

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

interface Snapshot {
  /** What the panel says it shows. */
  mode: string;
  agent: number;
  decidedAt: number;
  caption: string;
  /** The plots' marked values, by variable name, in the engine's order: inputs then outputs. */
  plotted: [string, number][];
  inputCount: number;
  /** The core's, for the selected agent, read in the same turn of the page. */
  core: { decidedAt: number; inputs: number[]; outputs: number[] };
}

/** The panel and the core, read between two frames (so they cannot be a frame apart). */
const snapshot = (page: Page): Promise<Snapshot> =>
  page.evaluate(() => {
    type Sim = { plannerInputs(i: number): Float64Array; plannerOutputs(i: number): Float64Array; plannerDecidedAt(i: number): number };
    const app = (globalThis as unknown as { stride: { selectedAgent: number; session: { simulation?: Sim } } }).stride;
    const moment = document.getElementById('planner-moment')!;
    const figures = [...document.querySelectorAll<HTMLElement>('#membership-plots figure.plot')];
    const sim = app.session.simulation!;
    const agent = app.selectedAgent;
    return {
      mode: moment.dataset.mode ?? '',
      agent: Number(moment.dataset.agent),
      decidedAt: Number(moment.dataset.decidedAt),
      caption: moment.textContent ?? '',
      plotted: figures.map((f) => [f.dataset.variable ?? '', Number(f.dataset.value)] as [string, number]),
      inputCount: figures.filter((f) => f.querySelector('svg.plot-input')).length,
      core: { decidedAt: sim.plannerDecidedAt(agent), inputs: Array.from(sim.plannerInputs(agent)), outputs: Array.from(sim.plannerOutputs(agent)) },
    };
  });

/** The plots mark exactly what the core's planner reported for the decision shown. */
function expectCoreValues(s: Snapshot): void {
  expect(s.mode).toBe('live');
  expect(s.decidedAt).toBe(s.core.decidedAt);
  expect(s.inputCount).toBe(s.core.inputs.length);
  expect(s.plotted.slice(0, s.inputCount).map(([, v]) => v)).toEqual(s.core.inputs);
  expect(s.plotted.slice(s.inputCount).map(([, v]) => v)).toEqual(s.core.outputs);
  expect(s.caption).toBe(`agent ${s.agent} · decision at t = ${s.decidedAt.toFixed(2)} s`);
}

const liveDecision = async (page: Page, agent: number, after = -Infinity): Promise<Snapshot> => {
  let last: Snapshot | undefined;
  await expect
    .poll(
      async () => {
        last = await snapshot(page);
        return last.mode === 'live' && last.agent === agent && Number.isFinite(last.decidedAt) && last.decidedAt > after;
      },
      { timeout: 60_000, interval: 100 },
    )
    .toBe(true);
  return last!;
};

describe('live membership plots', () => {
  it("follow the character's planner decision by decision, with the core's values", async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    const first = await liveDecision(page, 0);
    expectCoreValues(first);
    // The inputs change between two decisions without anyone touching a slider.
    let later = first;
    for (let k = 0; k < 20; k++) {
      later = await liveDecision(page, 0, later.decidedAt);
      expectCoreValues(later);
      const moved = later.plotted.slice(0, later.inputCount).some(([, v], i) => v !== first.plotted[i]![1]);
      if (moved) break;
    }
    expect(later.decidedAt).toBeGreaterThan(first.decidedAt);
    expect(later.plotted.slice(0, later.inputCount)).not.toEqual(first.plotted.slice(0, first.inputCount));
    // The sliders are the decision's inputs and cannot be moved while the walk runs.
    const sliders = page.locator('#engine-inputs input[type="range"]');
    expect(await sliders.count()).toBe(later.inputCount);
    expect(await sliders.first().isDisabled()).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  }, 120_000);

  it('shows the agent clicked in a crowd, and paused tries other inputs until "Back to live"', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await page.locator('#crowd-count').fill('6');
    await page.locator('#crowd-seed').fill('2');
    await page.locator('#crowd-add').click();
    await expect
      .poll(async () => page.evaluate(() => (globalThis as unknown as { stride: { session: { simulation?: { agentCount: number } } } }).stride.session.simulation?.agentCount))
      .toBe(7);
    const own = await liveDecision(page, 0);
    // Pause so the agents stand still to be clicked, then click agent 3 where it is drawn.
    await page.keyboard.press('Space');
    await expect.poll(async () => page.evaluate(() => (globalThis as unknown as { stride: { clock: { paused: boolean } } }).stride.clock.paused)).toBe(true);
    // A crowd agent drawn in front of an obstacle or a marker is picked as that: try the next.
    const selected = (): Promise<number> => page.evaluate(() => (globalThis as unknown as { stride: { selectedAgent: number } }).stride.selectedAgent);
    let target = -1;
    for (const candidate of [3, 4, 5, 6, 2, 1]) {
      const [x, y] = await page.evaluate((i) => (globalThis as unknown as { stride: { screenOf(w: string, i: number): [number, number] } }).stride.screenOf('walker', i), candidate);
      if (!(Number.isFinite(x) && Number.isFinite(y))) continue;
      await page.mouse.click(x, y);
      if ((await selected()) === candidate) {
        target = candidate;
        break;
      }
    }
    expect(target, 'a crowd agent was picked by a click').toBeGreaterThan(0);
    const other = await liveDecision(page, target);
    expectCoreValues(other);
    const ownNow = await page.evaluate(() => Array.from((globalThis as unknown as { stride: { session: { simulation: { plannerInputs(i: number): Float64Array } } } }).stride.session.simulation.plannerInputs(0)));
    expect(other.plotted.slice(0, other.inputCount).map(([, v]) => v)).not.toEqual(ownNow);
    expect(own.agent).toBe(0);
    expect(await page.evaluate(() => (globalThis as unknown as { stride: { selection: { mesh: { visible: boolean } } } }).stride.selection.mesh.visible)).toBe(true);

    // Paused: a slider tries another goal angle; the plot marks it, "Back to live" the decision again.
    const slider = page.locator('#engine-inputs input[data-input="goal_angle"]');
    expect(await slider.isDisabled()).toBe(false);
    const tried = await slider.evaluate((el: HTMLInputElement) => {
      el.value = '120';
      el.dispatchEvent(new Event('input', { bubbles: true }));
      return Number(el.value); // on the slider's steps
    });
    expect(Math.abs(tried - 120)).toBeLessThan(2);
    await expect.poll(async () => (await snapshot(page)).mode).toBe('explore');
    const exploring = await snapshot(page);
    expect(exploring.plotted.find(([n]) => n === 'goal_angle')![1]).toBe(tried);
    expect(await page.locator('#back-to-live').isVisible()).toBe(true);
    await page.locator('#back-to-live').click();
    const back = await liveDecision(page, target);
    expectCoreValues(back);
    expect(back.decidedAt).toBe(other.decidedAt);
    expect(await page.locator('#back-to-live').isVisible()).toBe(false);
    expect(errors).toEqual([]);
    await page.close();
  }, 180_000);

  it('takes another engine with setEngine and refuses a broken one with the banner', async () => {
    const { page, errors } = await openPage(browser, inject('pageUrl'));
    await waitForApp(page);
    await liveDecision(page, 0);
    const result = await page.evaluate(() => {
      type Panel = { engineText: string; setEngine(t: string): boolean };
      const panel = (globalThis as unknown as { stride: { fuzzyPanel: Panel } }).stride.fuzzyPanel;
      const text = panel.engineText;
      const broken = panel.setEngine('Engine: broken\nInputVariable: x\n  range: 1 nope\n');
      const kept = panel.engineText === text;
      const plots = document.querySelectorAll('#membership-plots svg').length;
      const renamed = panel.setEngine(text.replace('Engine: layered_nav', 'Engine: layered_nav_copy'));
      return { broken, kept, plots, renamed, banner: !document.getElementById('error-banner')!.hidden, name: panel.engineText.includes('layered_nav_copy') };
    });
    expect(result).toMatchObject({ broken: false, kept: true, renamed: true, banner: true, name: true });
    expect(result.plots).toBeGreaterThan(4);
    await expect.poll(async () => (await page.locator('#plots-note').textContent()) ?? '').toMatch(/layered_nav_copy/);
    expect(errors).toEqual([]);
    await page.close();
  }, 120_000);
});
