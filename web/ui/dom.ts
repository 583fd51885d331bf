/** The page's elements, looked up by id, and small helpers over them (text only, never HTML). */

/** The element `#id` of the page; throws when the page has none. */
export function byId<T extends HTMLElement = HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`the page has no #${id} element`);
  return el as T;
}

/** Sets `el`'s text, writing only when it changed (a write each frame would cost a layout). */
export function setText(el: HTMLElement, text: string): void {
  if (el.textContent !== text) el.textContent = text;
}

/**
 * Calls `f` on a click of `#id`, then gives the focus back, so that Space is the pause key, not
 * "press the last button again".
 */
export function onClick(id: string, f: () => void): void {
  byId(id).addEventListener('click', (e) => {
    f();
    (e.currentTarget as HTMLElement).blur();
  });
}

/** Offers `text` as a file named `name` to download. */
export function download(name: string, text: string, type = 'application/json'): void {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** A table row of `cells` as text (`th` cells when `header`). */
export function tableRow(cells: string[], header = false): HTMLTableRowElement {
  const tr = document.createElement('tr');
  for (const c of cells) {
    const td = document.createElement(header ? 'th' : 'td');
    td.textContent = c;
    tr.appendChild(td);
  }
  return tr;
}
