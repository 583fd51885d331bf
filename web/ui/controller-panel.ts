/**
 * The animation controller panel: the playing interval, its K neighbours with their equation (3)
 * weights and the policy's Q-values, and the one chosen. It draws plain data; the simulation
 * binding fills it (text only).
 */
export interface ControllerView {
  playing: { id: number; clip: string; speed: number; turnRate: number };
  neighbours: { id: number; clip: string; weight: number; q: number | undefined }[];
  chosen: number | undefined;
}

export class ControllerPanel {
  #title: HTMLElement;
  #table: HTMLTableElement;

  constructor(readonly root: HTMLElement) {
    this.#title = document.createElement('p');
    this.#table = document.createElement('table');
    this.#table.className = 'neighbours';
    root.replaceChildren(this.#title, this.#table);
  }

  update(view: ControllerView): void {
    const p = view.playing;
    this.#title.textContent = `playing #${p.id} ${p.clip} (${p.speed.toFixed(2)} m/s, ${p.turnRate.toFixed(0)}°/s)`;
    const head = document.createElement('tr');
    for (const h of ['neighbour', 'weight', 'Q']) {
      const th = document.createElement('th');
      th.textContent = h;
      head.appendChild(th);
    }
    const rows = view.neighbours.map((n) => {
      const tr = document.createElement('tr');
      if (n.id === view.chosen) tr.className = 'chosen';
      for (const text of [`#${n.id} ${n.clip}${n.id === view.chosen ? ' ◀' : ''}`, n.weight.toFixed(3), n.q === undefined ? '—' : n.q.toFixed(3)]) {
        const td = document.createElement('td');
        td.textContent = text;
        tr.appendChild(td);
      }
      return tr;
    });
    this.#table.replaceChildren(head, ...rows);
  }
}
