/**
 * The metrics panel: time, distance walked, path-length ratio, transitions, foot-skate. Every
 * figure comes from the core; one it does not provide yet reads "—" with the reason as a title.
 */
export interface Metrics {
  time_s?: number;
  distance_m?: number;
  path_length_ratio?: number;
  transitions?: number;
  foot_skate_mm_per_frame?: number;
}

const ROWS: { key: keyof Metrics; label: string; unit: string; digits: number }[] = [
  { key: 'time_s', label: 'time', unit: 's', digits: 1 },
  { key: 'distance_m', label: 'distance walked', unit: 'm', digits: 2 },
  { key: 'path_length_ratio', label: 'path-length ratio', unit: '', digits: 3 },
  { key: 'transitions', label: 'transitions', unit: '', digits: 0 },
  { key: 'foot_skate_mm_per_frame', label: 'foot-skate', unit: 'mm/frame', digits: 2 },
];

export class MetricsPanel {
  #cells = new Map<keyof Metrics, HTMLElement>();

  constructor(root: HTMLElement, readonly missingReason: string) {
    root.replaceChildren();
    for (const row of ROWS) {
      const dt = document.createElement('dt');
      dt.textContent = row.label;
      const dd = document.createElement('dd');
      dd.dataset.metric = row.key;
      root.append(dt, dd);
      this.#cells.set(row.key, dd);
    }
  }

  update(m: Metrics): void {
    for (const row of ROWS) {
      const cell = this.#cells.get(row.key)!;
      const v = m[row.key];
      const text = v === undefined || !Number.isFinite(v) ? '—' : `${v.toFixed(row.digits)}${row.unit ? ` ${row.unit}` : ''}`;
      if (cell.textContent !== text) cell.textContent = text;
      cell.title = v === undefined ? this.missingReason : '';
    }
  }
}
