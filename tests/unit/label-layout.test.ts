/** Term labels are placed so that none overlaps another, shortened or left out when crowded. */
import { describe, expect, it } from 'vitest';
import { placeLabels, shortForms } from '../../web/plots/label-layout';

const bounds = { min: 6, max: 294, rows: 3, gap: 4, slack: 40 };
const request = (anchor: number, name: string) => ({ anchor, forms: shortForms(name).map((text) => ({ text, width: text.length * 6 })) });

function overlaps(placed: ReturnType<typeof placeLabels>): boolean {
  const shown = placed.filter((p) => p.text !== undefined);
  return shown.some((a, i) => shown.some((b, j) => i < j && a.row === b.row && a.left < b.left + b.width && b.left < a.left + a.width));
}

describe('label layout', () => {
  it('keeps far-apart labels on the first row at their anchors', () => {
    const placed = placeLabels([request(50, 'left'), request(250, 'right')], bounds);
    expect(placed.map((p) => p.row)).toEqual([0, 0]);
    expect(placed[0]!.left + placed[0]!.width / 2).toBe(50);
    expect(placed[1]!.left + placed[1]!.width / 2).toBe(250);
  });

  it('stacks crowded labels in rows with no overlap and within the plot', () => {
    // obstacle_distance's eight terms, most of them within its first two metres.
    const names = ['near', 'medium', 'far', 'contact', 'close', 'spacious', 'open', 'wide_open'];
    const anchors = [15, 42, 183, 7, 18, 58, 136, 258];
    const placed = placeLabels(names.map((n, i) => request(anchors[i]!, n)), bounds);
    expect(overlaps(placed)).toBe(false);
    for (const p of placed) if (p.text) expect(p.left >= bounds.min && p.left + p.width <= bounds.max).toBe(true);
    expect(new Set(placed.map((p) => p.row)).size).toBeGreaterThan(1);
  });

  it('shortens, then leaves out, what fits nowhere', () => {
    const spread = placeLabels(Array.from({ length: 12 }, (_, i) => request(20 + 20 * i, `term_number_${i}`)), bounds);
    expect(overlaps(spread)).toBe(false);
    expect(spread.some((p) => p.text?.endsWith('…'))).toBe(true);
    const dense = placeLabels(Array.from({ length: 12 }, (_, i) => request(20 + i, `term_number_${i}`)), bounds);
    expect(overlaps(dense)).toBe(false);
    expect(dense.some((p) => p.text === undefined)).toBe(true);
    expect(dense.filter((p) => p.text !== undefined).length).toBeGreaterThanOrEqual(3);
    expect(shortForms('wide_open')).toEqual(['wide_open', 'wide_o…', 'wide…', 'wid…']);
  });
});
