/** The metrics panel: one column per planner, text only, "—" with a reason for what is unknown. */
import { describe, expect, it } from 'vitest';
import { MetricsPanel } from '../../web/ui/metrics-panel';

describe('MetricsPanel', () => {
  it('shows one column, then two for compare mode, each cell addressable by metric and column', () => {
    const root = document.createElement('dl');
    const panel = new MetricsPanel(root, 'not measured');
    panel.setColumns(['fuzzy+RL']);
    panel.update({ outcome: 'reached', time_s: 12.44, distance_m: 13.1, path_length_ratio: 1.0613, transitions: 9, foot_skate_mm_per_frame: 4.2 });
    const cell = (key: string, column = 0) => root.querySelector(`[data-metric="${key}"][data-column="${column}"]`)?.textContent;
    expect(cell('time_s')).toBe('12.4 s');
    expect(cell('path_length_ratio')).toBe('1.061');
    expect(cell('outcome')).toBe('reached');
    panel.setColumns(['fuzzy+RL', 'pure-RL']);
    expect(root.dataset.columns).toBe('2');
    expect([...root.querySelectorAll('.column-name')].map((e) => e.textContent)).toEqual(['fuzzy+RL', 'pure-RL']);
    panel.update({ outcome: 'running', time_s: 3, distance_m: 2.5 }, 1);
    expect(cell('distance_m', 1)).toBe('2.50 m');
    const unknown = root.querySelector('[data-metric="path_length_ratio"][data-column="1"]') as HTMLElement;
    expect(unknown.textContent).toBe('—');
    expect(unknown.title).toMatch(/once the goal is reached/);
    // Text from data is never markup.
    panel.update({ outcome: '<b>x</b>' }, 1);
    expect(root.querySelector('b')).toBeNull();
    expect(cell('outcome', 1)).toBe('<b>x</b>');
  });
});
