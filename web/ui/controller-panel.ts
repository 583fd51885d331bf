/**
 * The animation controller panel: the playing interval, its K neighbours with their equation (3)
 * weights and the policy's Q-values, the chooser's pick and the interval played (and why they
 * differ: the look-ahead's safety override, the progress or arrival choice, a dead end), and the
 * last few decisions. It draws plain data; the simulation binding fills it (text only).
 */
import type { ControllerDecision, DecisionReason, IntervalSummary, Simulation, WalkingCharacter } from '../bridge/simulation';
import { byId } from './dom';

export interface ControllerView {
  playing: { id: number; clip: string; speed: number; turnRate: number };
  neighbours: { id: number; clip: string; weight: number; q: number | undefined }[];
  /** The interval played at the last decision. */
  chosen: number | undefined;
  /** The chooser's own pick at the last decision (the policy's, or the greedy or random choice). */
  pick?: number | undefined;
  /** Why `chosen` is not `pick` (`policy` when it is). */
  reason?: DecisionReason | undefined;
}

/** An interval as the log names it: `#id`, its clip in the cell's tooltip. */
export interface IntervalLabel {
  id: number;
  clip: string;
}

/** One decision in the panel's log. */
export interface DecisionRow {
  count: number;
  time: number;
  pick: IntervalLabel;
  played: IntervalLabel;
  reason: DecisionReason;
}

/** How many decisions the log keeps, newest first. */
export const DECISION_LOG_ROWS = 8;

/** What each reason means, in words. */
export const REASON_TEXT: Record<DecisionReason, string> = {
  policy: '',
  safety: 'safety: the pick would run into something',
  progress: 'progress: no progress for a while, the way furthest down the field',
  arrival: 'arrival: the way that reaches the goal soonest',
  dead_end: 'dead end: the pick has no way back to walking',
};

function cells(tr: HTMLTableRowElement, texts: string[], tag: 'td' | 'th' = 'td'): HTMLTableRowElement {
  for (const text of texts) {
    const cell = document.createElement(tag);
    cell.textContent = text;
    tr.appendChild(cell);
  }
  return tr;
}

export class ControllerPanel {
  #title: HTMLElement;
  #decision: HTMLElement;
  #table: HTMLTableElement;
  #log: HTMLTableElement;
  #rows: DecisionRow[] = [];

  constructor(readonly root: HTMLElement) {
    this.#title = document.createElement('p');
    this.#decision = document.createElement('p');
    this.#decision.className = 'decision';
    this.#table = document.createElement('table');
    this.#table.className = 'neighbours';
    this.#log = document.createElement('table');
    this.#log.className = 'neighbours decisions';
    this.#log.setAttribute('aria-label', 'the last decisions, newest first');
    root.replaceChildren(this.#title, this.#decision, this.#table, this.#log);
  }

  update(view: ControllerView): void {
    const p = view.playing;
    this.#title.textContent = `playing #${p.id} ${p.clip} (${p.speed.toFixed(2)} m/s, ${p.turnRate.toFixed(0)}°/s)`;
    const name = (id: number | undefined): string => {
      if (id === undefined) return '—';
      const n = view.neighbours.find((x) => x.id === id);
      return n ? `#${id} ${n.clip}` : `#${id}`;
    };
    if (view.pick === undefined || view.chosen === undefined) this.#decision.textContent = '';
    else if (view.reason === undefined || view.reason === 'policy' || view.pick === view.chosen)
      this.#decision.textContent = `pick ${name(view.pick)}, played as picked`;
    else this.#decision.textContent = `pick ${name(view.pick)}, played ${name(view.chosen)} (${REASON_TEXT[view.reason]})`;
    this.#decision.dataset.reason = view.reason ?? '';
    const head = cells(document.createElement('tr'), ['neighbour', 'weight', 'Q'], 'th');
    const rows = view.neighbours.map((n) => {
      const tr = document.createElement('tr');
      const marks = `${n.id === view.chosen ? ' ◀' : ''}${n.id === view.pick && view.pick !== view.chosen ? ' (pick)' : ''}`;
      if (n.id === view.chosen) tr.className = 'chosen';
      return cells(tr, [`#${n.id} ${n.clip}${marks}`, n.weight.toFixed(3), n.q === undefined ? '—' : n.q.toFixed(3)]);
    });
    this.#table.replaceChildren(head, ...rows);
  }

  /** Adds a decision to the log (once per decision: a repeated `count` is ignored). */
  logDecision(row: DecisionRow): void {
    if (this.#rows[0]?.count === row.count) return;
    this.#rows = [row, ...this.#rows].slice(0, DECISION_LOG_ROWS);
    const head = cells(document.createElement('tr'), ['t (s)', 'pick', 'played', 'reason'], 'th');
    const rows = this.#rows.map((r) => {
      const tr = cells(document.createElement('tr'), [r.time.toFixed(1), `#${r.pick.id}`, `#${r.played.id}`, r.reason === 'policy' ? '—' : r.reason]);
      tr.cells[1]!.title = r.pick.clip;
      tr.cells[2]!.title = r.played.clip;
      tr.dataset.reason = r.reason;
      if (r.reason !== 'policy') tr.title = REASON_TEXT[r.reason];
      return tr;
    });
    this.#log.replaceChildren(head, ...rows);
  }

  clearLog(): void {
    this.#rows = [];
    this.#log.replaceChildren();
  }
}

/** What the controller panel needs of the application. */
export interface ControllerHost {
  readonly session: { readonly simulation: Simulation | undefined; readonly character: WalkingCharacter | undefined; readonly time: number };
  /** Called each frame after the core stepped. */
  readonly afterStep: (() => void)[];
  /** Called when a new scene replaced the old one. */
  readonly afterSceneRestart: (() => void)[];
}

/** Fills the panel from agent 0's decisions, once per decision. */
export function wireControllerPanel(app: ControllerHost): void {
  const panel = new ControllerPanel(byId('controller-panel'));
  const names = new WeakMap<WalkingCharacter, Map<number, IntervalSummary | undefined>>();
  const interval = (character: WalkingCharacter, id: number): IntervalSummary => {
    let known = names.get(character);
    if (!known) names.set(character, (known = new Map()));
    if (!known.has(id)) known.set(id, character.interval(id));
    return known.get(id) ?? { clip: '?', speed: NaN, turnRate: NaN };
  };
  let simulation: Simulation | undefined;
  let last = -1;
  app.afterSceneRestart.push(() => panel.clearLog());
  app.afterStep.push(() => {
    const sim = app.session.simulation;
    const character = app.session.character;
    if (!sim || !character) return;
    if (sim !== simulation) {
      simulation = sim;
      last = -1;
      panel.clearLog();
    }
    const d: ControllerDecision | undefined = sim.decision(0);
    if (!d || d.count === last) return;
    last = d.count;
    const state = sim.controllerState(0);
    if (!state) return;
    const label = (id: number): IntervalLabel => ({ id, clip: interval(character, id).clip });
    const playing = interval(character, state.playing);
    panel.update({
      playing: { id: state.playing, ...playing },
      neighbours: state.neighbours.map((n) => ({ ...n, clip: interval(character, n.id).clip })),
      chosen: d.played,
      pick: d.pick,
      reason: d.reason,
    });
    panel.logDecision({ count: d.count, time: app.session.time, pick: label(d.pick), played: label(d.played), reason: d.reason });
  });
}
