/**
 * Where the term labels of a membership plot go so that no two overprint each other: each label
 * wants to sit centred over its term's peak; taken left to right, it goes in the first row where
 * it fits beside the labels already there (nudged sideways by at most `slack`), else in a shorter
 * form, else it is left out (its term keeps its colour and its name as a tooltip).
 */

export interface LabelRequest {
  /** Where the label wants its centre, in plot units. */
  anchor: number;
  /** The forms of the text to try, longest first, with their widths in plot units. */
  forms: { text: string; width: number }[];
}

export interface LabelPlacement {
  /** The form used (undefined: left out). */
  text: string | undefined;
  /** Left edge and width of the label, plot units. */
  left: number;
  width: number;
  row: number;
}

export interface LabelBounds {
  /** The plot's drawable span, plot units. */
  min: number;
  max: number;
  rows: number;
  /** Space kept between two labels of a row. */
  gap: number;
  /** How far a label may move from its anchor. */
  slack: number;
}

/** The shorter forms of a term name: `wide_open` → `wide_o…`, `wide…`. */
export function shortForms(name: string): string[] {
  const forms = [name];
  for (const n of [6, 4, 3]) if (name.length > n + 1) forms.push(`${name.slice(0, n)}…`);
  return forms;
}

/** Places every label (in the requests' order in the result). */
export function placeLabels(requests: readonly LabelRequest[], bounds: LabelBounds): LabelPlacement[] {
  const order = requests.map((_, i) => i).sort((a, b) => requests[a]!.anchor - requests[b]!.anchor);
  /** Per row, the right edge of its rightmost label. */
  const rowEnds = new Array<number>(bounds.rows).fill(-Infinity);
  const out: LabelPlacement[] = requests.map(() => ({ text: undefined, left: 0, width: 0, row: -1 }));
  for (const i of order) {
    const r = requests[i]!;
    out[i] = placeOne(r, rowEnds, bounds) ?? { text: undefined, left: 0, width: 0, row: -1 };
  }
  return out;
}

function placeOne(r: LabelRequest, rowEnds: number[], b: LabelBounds): LabelPlacement | undefined {
  for (const form of r.forms) {
    if (form.width > b.max - b.min) continue;
    for (let row = 0; row < b.rows; row++) {
      const wanted = clamp(r.anchor - form.width / 2, b.min, b.max - form.width);
      const left = Math.max(wanted, rowEnds[row]! + b.gap);
      if (left + form.width > b.max || Math.abs(left + form.width / 2 - r.anchor) > b.slack) continue;
      rowEnds[row] = left + form.width;
      return { text: form.text, left, width: form.width, row };
    }
  }
  return undefined;
}

function clamp(v: number, lo: number, hi: number): number {
  return Math.max(lo, Math.min(hi, v));
}
