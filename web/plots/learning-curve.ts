/** The live learning curve: mean reward per episode, as an SVG polyline (text via textContent). */
import type { CurvePoint } from '../bridge/policy';

const SVG = 'http://www.w3.org/2000/svg';
const W = 300;
const H = 80;
const PAD = 6;

export class LearningCurvePlot {
  #line: SVGPolylineElement;
  #label: SVGTextElement;

  constructor(readonly svg: SVGSVGElement) {
    svg.replaceChildren();
    this.#line = document.createElementNS(SVG, 'polyline');
    this.#line.setAttribute('fill', 'none');
    this.#line.setAttribute('stroke', '#4fb3ff');
    this.#line.setAttribute('stroke-width', '1.5');
    this.#label = document.createElementNS(SVG, 'text');
    this.#label.setAttribute('x', String(PAD));
    this.#label.setAttribute('y', '12');
    this.#label.setAttribute('font-size', '10');
    this.#label.setAttribute('fill', '#9aa3b2');
    svg.append(this.#line, this.#label);
  }

  update(points: CurvePoint[]): void {
    if (points.length === 0) {
      this.#line.setAttribute('points', '');
      this.#label.textContent = 'mean reward per episode';
      return;
    }
    let lo = Infinity;
    let hi = -Infinity;
    for (const p of points) {
      lo = Math.min(lo, p.meanReward);
      hi = Math.max(hi, p.meanReward);
    }
    const span = hi - lo || 1;
    const last = points[points.length - 1]!;
    const maxEpisode = Math.max(1, last.episode);
    this.#line.setAttribute(
      'points',
      points
        .map((p) => `${(PAD + (p.episode / maxEpisode) * (W - 2 * PAD)).toFixed(1)},${(H - PAD - ((p.meanReward - lo) / span) * (H - 2 * PAD - 10)).toFixed(1)}`)
        .join(' '),
    );
    this.#label.textContent = `mean reward ${last.meanReward.toFixed(3)} at episode ${last.episode}`;
  }
}
