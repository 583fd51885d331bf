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
