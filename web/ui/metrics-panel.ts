/**
 * The metrics panel: outcome, time, distance walked, path-length ratio, transitions,
 * foot-skate; one column per planner shown (two in compare mode: fuzzy+RL and pure-RL). Every
 * figure comes from the core; one it does not give for this walk reads "—" with the reason as a
 * title.
 * Cells carry `data-metric` (the key) and `data-column` (0, 1) for tests; text only.
 */
export interface Metrics {
  outcome?: string;
  time_s?: number;
  distance_m?: number;
  path_length_ratio?: number;
  transitions?: number;
  foot_skate_mm_per_frame?: number;
}

type NumberKey = Exclude<keyof Metrics, 'outcome'>;

const ROWS: { key: NumberKey; label: string; unit: string; digits: number; missing?: string }[] = [
  { key: 'time_s', label: 'time', unit: 's', digits: 1 },
  { key: 'distance_m', label: 'distance walked', unit: 'm', digits: 2 },
  {
    key: 'path_length_ratio',
    label: 'path-length ratio',
    unit: '',
    digits: 3,
    missing: 'walked over the shortest collision-free path: known once the goal is reached',
  },
  { key: 'transitions', label: 'transitions', unit: '', digits: 0 },
  { key: 'foot_skate_mm_per_frame', label: 'foot-skate', unit: 'mm/frame', digits: 2 },
];

export class MetricsPanel {
  #root: HTMLElement;
  /** Per column, the cell of each key. */
  #cells: Map<keyof Metrics, HTMLElement>[] = [];
  #columns: string[] = [];

  constructor(root: HTMLElement, readonly missingReason: string) {
    this.#root = root;
    this.setColumns(['']);
  }

  get columns(): readonly string[] {
    return this.#columns;
  }

  /** One column per name (a single unnamed column shows no header row). */
  setColumns(names: string[]): void {
    if (names.length === this.#columns.length && names.every((n, i) => n === this.#columns[i])) return;
    this.#columns = [...names];
    this.#root.replaceChildren();
    this.#root.dataset.columns = String(names.length); // the style sheet lays out the columns
    this.#cells = names.map(() => new Map());
    const row = (label: string, key: keyof Metrics | undefined, header = false): void => {
      const dt = document.createElement('dt');
      dt.textContent = label;
      this.#root.append(dt);
      names.forEach((name, column) => {
        const dd = document.createElement('dd');
        if (header) {
          dd.textContent = name;
          dd.className = 'column-name';
        } else if (key) {
          dd.dataset.metric = key;
          dd.dataset.column = String(column);
          this.#cells[column]!.set(key, dd);
        }
        this.#root.append(dd);
      });
    };
    if (names.length > 1 || names[0]) row('planner', undefined, true);
    row('outcome', 'outcome');
    for (const r of ROWS) row(r.label, r.key);
  }

  update(m: Metrics, column = 0): void {
    this.#show(m, column, false);
  }

  /** Only the figures `m` has (the outcome and the time every frame, in step with the status). */
  updateSome(m: Metrics, column = 0): void {
    this.#show(m, column, true);
  }

  #show(m: Metrics, column: number, onlyGiven: boolean): void {
    const cells = this.#cells[column];
    if (!cells) return;
    const outcome = cells.get('outcome')!;
    const text = m.outcome ?? '—';
    if ((!onlyGiven || 'outcome' in m) && outcome.textContent !== text) outcome.textContent = text;
    for (const row of ROWS) {
      if (onlyGiven && !(row.key in m)) continue;
      const cell = cells.get(row.key)!;
      const v = m[row.key];
      const value = v === undefined || !Number.isFinite(v) ? '—' : `${v.toFixed(row.digits)}${row.unit ? ` ${row.unit}` : ''}`;
      if (cell.textContent !== value) cell.textContent = value;
      cell.title = v === undefined ? (row.missing ?? this.missingReason) : '';
    }
  }
}
