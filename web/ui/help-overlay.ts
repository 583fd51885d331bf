/** The help overlay, filled from the shortcut table (so the two cannot disagree). */
import { SHORTCUTS } from './shortcuts';

export class HelpOverlay {
  constructor(readonly root: HTMLElement, table: HTMLTableElement) {
    table.replaceChildren(
      ...SHORTCUTS.map((s) => {
        const row = document.createElement('tr');
        const key = document.createElement('th');
        const kbd = document.createElement('kbd');
        kbd.textContent = s.label;
        key.appendChild(kbd);
        const what = document.createElement('td');
        what.textContent = s.description;
        row.append(key, what);
        return row;
      }),
    );
  }

  toggle(): void {
    this.root.hidden = !this.root.hidden;
  }
}
