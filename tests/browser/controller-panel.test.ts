import { describe, expect, it } from 'vitest';
import { ControllerPanel } from '../../web/ui/controller-panel';

describe('controller panel', () => {
  it('lists the neighbours with weights and Q-values and marks the chosen one, as text', () => {
    const root = document.createElement('div');
    const panel = new ControllerPanel(root);
    panel.update({
      playing: { id: 3, clip: 'walk', speed: 1.3, turnRate: 0 },
      neighbours: [
        { id: 4, clip: 'walk', weight: 0.9, q: 1.5 },
        { id: 7, clip: '<b>run</b>', weight: 0.7, q: undefined },
      ],
      chosen: 7,
    });
    expect(root.querySelector('p')!.textContent).toBe('playing #3 walk (1.30 m/s, 0°/s)');
    const rows = root.querySelectorAll('tr');
    expect(rows).toHaveLength(3);
    expect(rows[2]!.className).toBe('chosen');
    expect(rows[2]!.textContent).toContain('<b>run</b>'); // shown as text, never parsed
    expect(root.querySelector('b')).toBeNull();
    expect(rows[1]!.textContent).toContain('1.500');
  });
});

describe('controller panel decisions', () => {
  it('shows the pick, the interval played and the reason when they differ, and logs each decision once', () => {
    const root = document.createElement('div');
    const panel = new ControllerPanel(root);
    const neighbours = [
      { id: 4, clip: 'walk', weight: 0.9, q: 1.5 },
      { id: 7, clip: 'turn_left', weight: 0.7, q: 0.2 },
    ];
    panel.update({ playing: { id: 3, clip: 'walk', speed: 1.3, turnRate: 0 }, neighbours, chosen: 7, pick: 4, reason: 'safety' });
    const decision = root.querySelector('p.decision')!;
    expect(decision.textContent).toBe('pick #4 walk, played #7 turn_left (safety: the pick would run into something)');
    expect(root.querySelector('tr.chosen')!.textContent).toContain('#7 turn_left ◀');
    expect(root.textContent).toContain('#4 walk (pick)');
    panel.update({ playing: { id: 7, clip: 'turn_left', speed: 1.0, turnRate: 30 }, neighbours, chosen: 4, pick: 4, reason: 'policy' });
    expect(root.querySelector('p.decision')!.textContent).toBe('pick #4 walk, played as picked');

    const walk = { id: 4, clip: 'walk' };
    panel.logDecision({ count: 1, time: 0.5, pick: walk, played: walk, reason: 'policy' });
    panel.logDecision({ count: 1, time: 0.6, pick: walk, played: walk, reason: 'policy' });
    panel.logDecision({ count: 2, time: 1.0, pick: walk, played: { id: 7, clip: 'turn_left' }, reason: 'safety' });
    const rows = [...root.querySelectorAll<HTMLTableRowElement>('table.decisions tr[data-reason]')];
    expect(rows.map((r) => r.dataset.reason)).toEqual(['safety', 'policy']);
    expect([...rows[0]!.querySelectorAll('td')].map((td) => td.textContent)).toEqual(['1.0', '#4', '#7', 'safety']);
    expect(rows[0]!.cells[2]!.title).toBe('turn_left');
    expect(rows[1]!.lastElementChild!.textContent).toBe('—');
    for (let k = 3; k < 20; k++) panel.logDecision({ count: k, time: k, pick: walk, played: walk, reason: 'policy' });
    expect(root.querySelectorAll('table.decisions tr[data-reason]')).toHaveLength(8);
  });
});
