/** The membership plots draw real SVG from plain data, and from the core's engine when it has one. */
import { afterEach, describe, expect, it } from 'vitest';
import { MembershipPlots } from '../../web/plots/membership-plots';
import type { EngineShape } from '../../web/plots/fuzzy-view';
import { loadCore } from '../../web/bridge/core';
import { FuzzyEngine } from '../../web/bridge/fuzzy-engine';
import { publicFile } from './public-file';

const triangle = (a: number, b: number, c: number) => {
  const xs: number[] = [];
  const ys: number[] = [];
  for (let k = 0; k <= 60; k++) {
    const x = -10 + k / 3;
    xs.push(x);
    ys.push(Math.max(0, Math.min((x - a) / (b - a), (c - x) / (c - b))));
  }
  return { xs, ys };
};

const SHAPE: EngineShape = {
  name: 'test',
  variables: [
    { name: 'angle', kind: 'input', min: -10, max: 10, terms: [{ name: 'left', curve: triangle(-10, -5, 0) }, { name: 'right', curve: triangle(0, 5, 10) }] },
    { name: 'turn', kind: 'output', min: -10, max: 10, terms: [{ name: 'l', curve: triangle(-10, -5, 0) }, { name: 'r', curve: triangle(0, 5, 10) }] },
    { name: 'mask', kind: 'output', min: 0, max: 1, terms: [{ name: 'none', constant: 0, curve: { xs: [], ys: [] } }, { name: 'full', constant: 1, curve: { xs: [], ys: [] } }] },
  ],
};

let container: HTMLElement;
afterEach(() => container?.remove());

function mount(): HTMLElement {
  container = document.createElement('div');
  container.style.width = '320px';
  document.body.appendChild(container);
  return container;
}

describe('membership plots', () => {
  it('draws one SVG per variable with term curves, shaded degrees, the value line and the mask', () => {
    const plots = new MembershipPlots(mount(), SHAPE);
    const svgs = container.querySelectorAll('svg');
    expect(svgs).toHaveLength(3);
    expect(svgs[0]!.querySelectorAll('path.term')).toHaveLength(2);
    plots.update({
      variables: [
        { value: -2.5, degrees: [0.5, 0] },
        { value: -4, degrees: [0.5, 0], aggregate: triangle(-10, -5, 0) },
        { value: 0.8, degrees: [0.2, 0.8] },
      ],
    });
    const shades = svgs[0]!.querySelectorAll('path.shade');
    expect(shades[0]!.getAttribute('d')).toMatch(/^M.*Z$/);
    expect(shades[1]!.getAttribute('d')).toBe(''); // degree 0: nothing shaded
    // The shaded area of "left" is capped at its degree: its top is at half height.
    const box = (shades[0] as SVGGraphicsElement).getBBox();
    const curveBox = (svgs[0]!.querySelectorAll('path.term')[0] as SVGGraphicsElement).getBBox();
    expect(box.height).toBeGreaterThan(curveBox.height * 0.4);
    expect(box.height).toBeLessThan(curveBox.height * 0.6);
    const line = svgs[0]!.querySelector('line.value-line')!;
    expect(line.getAttribute('visibility')).toBe('visible');
    expect(Number(line.getAttribute('x1'))).toBeCloseTo(6 + (7.5 / 20) * 288, 0);
    expect(svgs[1]!.querySelector('path.aggregate')!.getAttribute('d')).toMatch(/Z$/);
    expect(svgs[0]!.querySelector('text.value')!.textContent).toBe('= -2.50');
    expect(container.querySelector('.mask-value')!.textContent).toBe('mask 0.80');
    expect(getComputedStyle(container.querySelector('.mask-bar')!).width).not.toBe('0px');
  });

  it('hides the value line when there is no value', () => {
    const plots = new MembershipPlots(mount(), SHAPE);
    plots.update({ variables: [{ value: NaN, degrees: [0, 0] }, { value: NaN, degrees: [0, 0] }, { value: NaN, degrees: [0, 0] }] });
    expect(container.querySelector('line.value-line')!.getAttribute('visibility')).toBe('hidden');
    expect(container.querySelector('.mask-value')!.textContent).toBe('mask —');
  });

  it('plots the core engine', async (ctx) => {
    await loadCore();
    const response = await publicFile('engines/layered_nav.fll');
    if (!response) {
      console.log('skipped: public/engines/layered_nav.fll is absent');
      ctx.skip();
      return;
    }
    const engine = new FuzzyEngine(await response.text());
    const plots = new MembershipPlots(mount(), engine.shape);
    engine.evaluate(engine.inputs.map((v) => (v.min + v.max) / 2));
    plots.update(engine.frame());
    expect(container.querySelectorAll('svg').length).toBe(engine.shape.variables.length);
    expect([...container.querySelectorAll('path.shade')].some((p) => (p.getAttribute('d') ?? '') !== '')).toBe(true);
    engine.dispose();
  });
});
