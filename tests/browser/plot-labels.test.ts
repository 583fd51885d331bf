/**
 * The real engine's plots are legible at phone width and at the desktop panel's: no two labels
 * of a plot (term names, the variable's name and value, the range ticks) overprint each other,
 * and the text stays at least 9 px high.
 */
import { afterEach, describe, expect, it } from 'vitest';
import { MembershipPlots } from '../../web/plots/membership-plots';
import { loadCore } from '../../web/bridge/core';
import { FuzzyEngine } from '../../web/bridge/fuzzy-engine';
import { publicFile } from './public-file';
// The page's own style sheet: the plots' text sizes are set there.
import '../../web/ui/style.css';

let container: HTMLElement | undefined;
afterEach(() => container?.remove());

/** The page's panel content widths: a 360 px phone (full width less padding), the 340 px desktop panel, and 360 itself. */
const WIDTHS = [336, 316, 360];

function mount(width: number): HTMLElement {
  container = document.createElement('div');
  container.style.width = `${width}px`;
  container.style.fontFamily = 'system-ui, sans-serif';
  document.body.appendChild(container);
  return container;
}

const overlap = (a: DOMRect, b: DOMRect): boolean => a.left < b.right - 0.5 && b.left < a.right - 0.5 && a.top < b.bottom - 0.5 && b.top < a.bottom - 0.5;

describe('plot labels of the real engine', () => {
  for (const width of WIDTHS) {
    it(`never overlap at ${width} px`, async (ctx) => {
      await loadCore();
      const response = await publicFile('engines/layered_nav.fll');
      if (!response) return ctx.skip();
      const engine = new FuzzyEngine(await response.text());
      const plots = new MembershipPlots(mount(width), engine.shape);
      engine.evaluate([-170, 9.5, 170]); // long value texts at both ends
      plots.update(engine.frame());
      const figures = [...container!.querySelectorAll<HTMLElement>('figure.plot')];
      expect(figures).toHaveLength(engine.shape.variables.length);
      for (const figure of figures) {
        const texts = [...figure.querySelectorAll<SVGTextElement>('text')].filter((t) => t.getAttribute('visibility') !== 'hidden' && (t.textContent ?? '') !== '');
        const boxes = texts.map((t) => t.getBoundingClientRect());
        const svg = figure.querySelector('svg')!.getBoundingClientRect();
        const terms = figure.querySelectorAll('text.term-name');
        const shownTerms = [...terms].filter((t) => t.getAttribute('visibility') !== 'hidden');
        expect(shownTerms.length, `${figure.dataset.variable}: terms labelled`).toBeGreaterThanOrEqual(Math.ceil(terms.length / 2));
        boxes.forEach((a, i) => {
          expect(a.height, `${figure.dataset.variable} "${texts[i]!.textContent}" height`).toBeGreaterThanOrEqual(9);
          expect(a.left >= svg.left - 0.5 && a.right <= svg.right + 0.5, `${figure.dataset.variable} "${texts[i]!.textContent}" inside`).toBe(true);
          boxes.forEach((b, j) => {
            if (j > i) expect(overlap(a, b), `${figure.dataset.variable}: "${texts[i]!.textContent}" and "${texts[j]!.textContent}"`).toBe(false);
          });
        });
      }
      engine.dispose();
    });
  }
});
