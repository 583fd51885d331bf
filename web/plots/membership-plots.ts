/**
 * The membership-function plots: one SVG per variable of the fuzzy engine, with the term curves,
 * each term's degree shaded, the current input value (or the defuzzified output) as a line, and
 * for outputs the aggregated set. Built once per engine shape, then only attributes change.
 * Term labels are measured and placed so that none overprints another (`label-layout.ts`).
 * Each plot's `<figure>` carries the value it marks (`data-value`) and its terms' degrees
 * (`data-degrees`), full precision. Text goes in with `textContent` only.
 */
import type { Curve, EngineFrame, EngineShape, VariableShape } from './fuzzy-view';
import { maskingWeight } from './fuzzy-view';
import { placeLabels, shortForms } from './label-layout';

const SVG = 'http://www.w3.org/2000/svg';
const W = 300;
const H = 92;
const PAD_X = 6;
const PAD = PAD_X;
const TOP = 16;
const BOTTOM = 16;
/** Rows of term labels, their spacing and how far a label may move off its peak (plot units). */
const LABEL_ROWS = 3;
const LABEL_ROW_STEP = 13;
const LABEL_GAP = 6;
const LABEL_SLACK = 40;
/** Width of a 10 px label per character when it cannot be measured (not rendered). */
const CHAR_WIDTH_ESTIMATE = 6;
const TERM_COLOURS = ['#4fb3ff', '#ff9f43', '#3ddc84', '#ff6b9a', '#c39bff', '#ffd166', '#6ee7e7', '#f27b5b'];

function el<K extends keyof SVGElementTagNameMap>(name: K, attrs: Record<string, string | number>, parent?: Element): SVGElementTagNameMap[K] {
  const node = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  parent?.appendChild(node);
  return node;
}

function fmt(v: number): string {
  if (!Number.isFinite(v)) return '—';
  return Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 10 ? v.toFixed(1) : v.toFixed(2);
}

class VariablePlot {
  readonly root: HTMLElement;
  #xScale: (x: number) => number;
  #yScale = (y: number) => TOP + (1 - Math.max(0, Math.min(1, y))) * (H - TOP - BOTTOM);
  #shades: SVGPathElement[] = [];
  #spikes: SVGLineElement[] = [];
  #aggregate: SVGPathElement;
  #valueLine: SVGLineElement;
  #valueText: SVGTextElement;
  #labels: SVGTextElement[] = [];
  /** The degree each term is drawn at (none for a term not drawn). */
  #degrees: number[] = [];
  #svg: SVGSVGElement;

  constructor(readonly variable: VariableShape) {
    const span = variable.max - variable.min || 1;
    this.#xScale = (x: number) => PAD_X + ((x - variable.min) / span) * (W - 2 * PAD_X);
    this.root = document.createElement('figure');
    this.root.className = 'plot';
    this.root.dataset.variable = variable.name;
    const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, role: 'img', class: `plot-${variable.kind}` }, this.root);
    el('title', {}, svg).textContent = `${variable.kind} ${variable.name}`;
    el('line', { x1: PAD_X, x2: W - PAD_X, y1: this.#yScale(0), y2: this.#yScale(0), class: 'axis' }, svg);
    el('text', { x: PAD_X, y: H - 3, class: 'tick' }, svg).textContent = fmt(variable.min);
    el('text', { x: W - PAD_X, y: H - 3, class: 'tick', 'text-anchor': 'end' }, svg).textContent = fmt(variable.max);
    el('text', { x: PAD_X, y: 11, class: 'name' }, svg).textContent = `${variable.kind === 'input' ? '▸' : '◂'} ${variable.name}`;
    this.#valueText = el('text', { x: W - PAD_X, y: 11, class: 'value', 'text-anchor': 'end' }, svg);
    this.#aggregate = el('path', { class: 'aggregate', d: '' }, svg);
    variable.terms.forEach((term, i) => {
      const colour = TERM_COLOURS[i % TERM_COLOURS.length]!;
      if (term.constant !== undefined) {
        const xc = this.#xScale(term.constant);
        el('line', { x1: xc, x2: xc, y1: this.#yScale(0), y2: this.#yScale(1), class: 'term', stroke: colour, 'stroke-dasharray': '2 2' }, svg);
        this.#spikes.push(el('line', { x1: xc, x2: xc, y1: this.#yScale(0), y2: this.#yScale(0), class: 'spike', stroke: colour }, svg));
      } else {
        this.#shades.push(el('path', { class: 'shade', fill: colour, d: '' }, svg));
        el('path', { class: 'term', stroke: colour, d: this.#line(term.curve) }, svg);
      }
      const label = el('text', { x: 0, y: TOP + 9, class: 'term-name', fill: colour }, svg);
      label.textContent = term.name;
      this.#labels.push(label);
    });
    this.#svg = svg;
    this.#valueLine = el('line', { x1: 0, x2: 0, y1: TOP - 4, y2: this.#yScale(0), class: 'value-line', visibility: 'hidden' }, svg);
  }

  /**
   * Places the term labels where none overprints another (measured when the plot is in the
   * page, estimated when it is not rendered); a label that fits nowhere is shortened, or left
   * out with its name kept as the tooltip of its curve.
   */
  layoutLabels(): void {
    const measure = (label: SVGTextElement, text: string): number => {
      label.textContent = text;
      const measured = label.getComputedTextLength();
      return measured > 0 ? measured : text.length * CHAR_WIDTH_ESTIMATE;
    };
    const requests = this.variable.terms.map((term, i) => ({
      anchor: this.#xScale(term.constant ?? peakOf(term.curve)),
      forms: shortForms(term.name).map((text) => ({ text, width: measure(this.#labels[i]!, text) })),
    }));
    const placed = placeLabels(requests, { min: PAD, max: W - PAD, rows: LABEL_ROWS, gap: LABEL_GAP, slack: LABEL_SLACK });
    placed.forEach((p, i) => {
      const label = this.#labels[i]!;
      const name = this.variable.terms[i]!.name;
      label.textContent = p.text ?? name;
      label.setAttribute('x', p.left.toFixed(1));
      label.setAttribute('y', String(TOP + 9 + Math.max(0, p.row) * LABEL_ROW_STEP));
      label.setAttribute('visibility', p.text === undefined ? 'hidden' : 'visible');
      label.dataset.term = name;
      if (p.text !== name) el('title', {}, label).textContent = name;
    });
    this.#svg.dataset.labelsHidden = String(placed.filter((p) => p.text === undefined).length);
  }

  #line(curve: Curve): string {
    let d = '';
    for (let i = 0; i < curve.xs.length; i++) {
      d += `${i === 0 ? 'M' : 'L'}${this.#xScale(curve.xs[i]!).toFixed(1)},${this.#yScale(curve.ys[i]!).toFixed(1)}`;
    }
    return d;
  }

  /** A filled area under `min(curve, cap)`, over the stretch where the curve is above 0. */
  #area(curve: Curve, cap: number): string {
    const n = curve.xs.length;
    if (n === 0 || !(cap > 0)) return '';
    let first = 0;
    while (first < n - 1 && !(curve.ys[first + 1]! > 0)) first++;
    let last = n - 1;
    while (last > first && !(curve.ys[last - 1]! > 0)) last--;
    let d = `M${this.#xScale(curve.xs[first]!).toFixed(1)},${this.#yScale(0).toFixed(1)}`;
    for (let i = first; i <= last; i++) {
      d += `L${this.#xScale(curve.xs[i]!).toFixed(1)},${this.#yScale(Math.min(curve.ys[i]!, cap)).toFixed(1)}`;
    }
    return `${d}L${this.#xScale(curve.xs[last]!).toFixed(1)},${this.#yScale(0).toFixed(1)}Z`;
  }

  update(frame: { value: number; degrees: ArrayLike<number>; aggregate?: Curve }): void {
    let shade = 0;
    let spike = 0;
    this.variable.terms.forEach((term, i) => {
      const degree = frame.degrees[i] ?? 0;
      // Only what changed is redrawn (most terms stay at 0 from one decision to the next).
      if (Object.is(this.#degrees[i], degree)) {
        if (term.constant !== undefined) spike++;
        else shade++;
        return;
      }
      this.#degrees[i] = degree;
      if (term.constant !== undefined) this.#spikes[spike++]?.setAttribute('y2', this.#yScale(degree).toFixed(1));
      else this.#shades[shade++]?.setAttribute('d', this.#area(term.curve, degree));
    });
    this.#aggregate.setAttribute('d', frame.aggregate ? this.#area(frame.aggregate, 1) : '');
    const ok = Number.isFinite(frame.value);
    this.#valueLine.setAttribute('visibility', ok ? 'visible' : 'hidden');
    if (ok) {
      const x = this.#xScale(Math.max(this.variable.min, Math.min(this.variable.max, frame.value))).toFixed(1);
      this.#valueLine.setAttribute('x1', x);
      this.#valueLine.setAttribute('x2', x);
    }
    this.#valueText.textContent = `= ${fmt(frame.value)}`;
    this.root.dataset.value = String(frame.value);
    this.root.dataset.degrees = Array.from(frame.degrees, String).join(' ');
  }
}

/** The middle of the curve's highest stretch (a trapezoid's plateau, a triangle's peak). */
function peakOf(curve: Curve): number {
  let best = 0;
  for (let i = 1; i < curve.ys.length; i++) if (curve.ys[i]! > curve.ys[best]!) best = i;
  let last = best;
  while (last + 1 < curve.ys.length && curve.ys[last + 1] === curve.ys[best]) last++;
  return ((curve.xs[best] ?? 0) + (curve.xs[last] ?? 0)) / 2;
}

/** All the plots of one engine, in a container (`data-testid="membership-plots"`). */
export class MembershipPlots {
  #plots: VariablePlot[] = [];
  #mask: { bar: HTMLElement; text: HTMLElement } | undefined;

  constructor(
    readonly container: HTMLElement,
    readonly shape: EngineShape,
  ) {
    container.replaceChildren();
    if (shape.variables.some((v) => v.kind === 'output' && v.name === 'mask')) {
      const box = document.createElement('div');
      box.className = 'mask';
      const label = document.createElement('span');
      label.textContent = 'goal seeking';
      const track = document.createElement('span');
      track.className = 'mask-track';
      const bar = document.createElement('span');
      bar.className = 'mask-bar';
      track.appendChild(bar);
      const label2 = document.createElement('span');
      label2.textContent = 'avoidance';
      const text = document.createElement('span');
      text.className = 'mask-value';
      box.append(label, track, label2, text);
      container.appendChild(box);
      this.#mask = { bar, text };
    }
    for (const variable of shape.variables) {
      const plot = new VariablePlot(variable);
      this.#plots.push(plot);
      container.appendChild(plot.root);
      plot.layoutLabels();
    }
  }

  /** Places every plot's term labels again (after the plots were shown for the first time). */
  layoutLabels(): void {
    for (const plot of this.#plots) plot.layoutLabels();
  }

  update(frame: EngineFrame): void {
    this.#plots.forEach((plot, i) => {
      const v = frame.variables[i];
      if (v) plot.update(v);
    });
    const mask = maskingWeight(this.shape, frame);
    if (this.#mask) {
      this.#mask.bar.style.width = `${((mask ?? 0) * 100).toFixed(1)}%`;
      this.#mask.text.textContent = mask === undefined ? 'mask —' : `mask ${mask.toFixed(2)}`;
    }
  }

  dispose(): void {
    this.container.replaceChildren();
  }
}
