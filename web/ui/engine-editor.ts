/**
 * The FLL editor of the fuzzy planner's engine (CodeMirror 6, with line numbers; the page loads
 * this module, and so CodeMirror, after it has started). Apply puts the edited engine in force
 * (the walk steers with it from the next decision, not restarted) and re-plots the membership
 * plots; a refused engine marks the line the core's FLL reader names, says why in the banner and
 * leaves the engine in force. Engines load from and save to `.fll` files.
 */
import { EditorState, RangeSet, StateEffect, StateField } from '@codemirror/state';
import { Decoration, EditorView, GutterMarker, gutterLineClass, keymap, lineNumbers } from '@codemirror/view';
import { history, historyKeymap, standardKeymap } from '@codemirror/commands';
import { byId, download, onClick } from './dom';
import { clearError, messageOf, showError } from './status';

/** What the editor needs of the page. */
export interface EngineHost {
  /** The engine in force (undefined: the shipped one). */
  readonly engine: string | undefined;
  /** Puts `fll` in force (undefined: the shipped one); throws the core's Error, keeping the old one. */
  setEngine(fll: string | undefined): void;
}

/** Largest `.fll` file loaded, bytes. */
const MAX_FILE_BYTES = 1024 * 1024;

/** The line a core message names (`planner engine: line 12: …`), if any. */
export function faultLine(message: string): number | undefined {
  const m = /\bline (\d+)\b/.exec(message);
  return m ? Number(m[1]) : undefined;
}

/** The engine's name in its `Engine:` line, for the saved file's name. */
export function engineName(fll: string): string {
  const m = /^\s*Engine:\s*([A-Za-z0-9_.-]+)/m.exec(fll);
  return m?.[1] ?? 'engine';
}

// ---- the refused line: a line class in the text and in the gutter ------------------------------

const setFault = StateEffect.define<number | undefined>();

/** The line number the core refused, while it is marked. */
const faultField = StateField.define<number | undefined>({
  create: () => undefined,
  update(line, tr) {
    for (const e of tr.effects) if (e.is(setFault)) line = e.value;
    return line;
  },
});

class FaultMarker extends GutterMarker {
  override elementClass = 'cm-fault-gutter';
}
const FAULT_MARKER = new FaultMarker();

function faultStart(state: EditorState): number | undefined {
  const line = state.field(faultField);
  return line !== undefined && line >= 1 && line <= state.doc.lines ? state.doc.line(line).from : undefined;
}

const faultMarks = [
  faultField,
  EditorView.decorations.compute([faultField, 'doc'], (state) => {
    const at = faultStart(state);
    return at === undefined ? Decoration.none : Decoration.set([Decoration.line({ class: 'cm-fault-line' }).range(at)]);
  }),
  gutterLineClass.compute([faultField, 'doc'], (state) => {
    const at = faultStart(state);
    return at === undefined ? RangeSet.empty : RangeSet.of([FAULT_MARKER.range(at)]);
  }),
];

const theme = EditorView.theme(
  {
    '&': { height: '320px', fontSize: '11px', backgroundColor: '#12151b', border: '1px solid #2a303c', borderRadius: '4px' },
    '&.cm-focused': { outline: '1px solid #4fb3ff' },
    '.cm-scroller': { fontFamily: 'ui-monospace, SFMono-Regular, Menlo, Consolas, monospace', lineHeight: '16px' },
    '.cm-gutters': { backgroundColor: '#12151b', color: '#5a6374', borderRight: '1px solid #2a303c' },
    '.cm-content': { caretColor: '#e6e8ee' },
    '.cm-fault-line': { backgroundColor: '#ff6b6b40' },
    '.cm-fault-gutter': { backgroundColor: '#ff6b6b', color: '#1a0000' },
  },
  { dark: true },
);

export class EngineEditor {
  readonly view: EditorView;
  readonly #note: HTMLElement;

  /**
   * `defaultFll`: the shipped engine (the editor shows it when none other is in force; an edit
   * back to it puts the shipped engine in force, which links do not carry). `onApplied` is
   * told the engine text in force after each change (for the plots).
   */
  constructor(
    readonly host: EngineHost,
    readonly defaultFll: string,
    readonly onApplied: (fll: string) => void = () => undefined,
  ) {
    this.#note = byId('engine-note');
    const parent = byId('engine-code');
    this.view = new EditorView({
      parent,
      state: EditorState.create({
        doc: host.engine ?? defaultFll,
        extensions: [
          lineNumbers(),
          history(),
          faultMarks,
          keymap.of([{ key: 'Mod-Enter', run: () => (this.apply(), true) }, ...standardKeymap, ...historyKeymap]),
          EditorView.contentAttributes.of({ 'aria-label': "the fuzzy planner's FLL engine", spellcheck: 'false' }),
          theme,
        ],
      }),
    });
    onClick('engine-apply', () => this.apply());
    onClick('engine-revert', () => this.showInForce());
    onClick('engine-default', () => {
      this.#show(this.defaultFll);
      this.apply();
    });
    onClick('engine-save', () => this.save());
    byId<HTMLInputElement>('engine-file').addEventListener('change', (e) => {
      const input = e.target as HTMLInputElement;
      const file = input.files?.[0];
      input.value = '';
      if (file) void this.load(file);
    });
    for (const id of ['engine-apply', 'engine-revert', 'engine-default', 'engine-save', 'engine-file']) {
      byId<HTMLButtonElement>(id).disabled = false;
    }
    this.#describe();
  }

  /** The text in the editor. */
  get text(): string {
    return this.view.state.doc.toString();
  }

  /** The line marked as refused, if any. */
  get markedLine(): number | undefined {
    return this.view.state.field(faultField);
  }

  /**
   * Puts the text in force. Returns whether the engine was taken; a refused one marks its line
   * (when the message names one) and shows the core's message in the banner.
   */
  apply(): boolean {
    const fll = this.text;
    try {
      this.host.setEngine(fll === this.defaultFll ? undefined : fll);
    } catch (e) {
      const message = messageOf(e);
      this.#markLine(faultLine(message));
      showError(`The engine was refused: ${message}. The engine in force stays.`);
      this.#note.textContent = 'refused: the engine in force stays';
      return false;
    }
    this.#markLine(undefined);
    clearError();
    this.#describe();
    this.onApplied(fll);
    return true;
  }

  /** Loads an `.fll` file into the editor and applies it. */
  async load(file: Blob): Promise<boolean> {
    if (file.size > MAX_FILE_BYTES) {
      showError(`That engine file is ${file.size} bytes, more than the ${MAX_FILE_BYTES} accepted.`);
      return false;
    }
    this.#show(await file.text());
    return this.apply();
  }

  /** Offers the engine in force as an `.fll` file. */
  save(): void {
    const fll = this.host.engine ?? this.defaultFll;
    download(`${engineName(fll)}.fll`, fll, 'text/plain');
  }

  /** Shows the engine in force (the revert button, or after a link put another in force). */
  showInForce(): void {
    this.#show(this.host.engine ?? this.defaultFll);
    this.#describe();
  }

  #show(fll: string): void {
    this.view.dispatch({ changes: { from: 0, to: this.view.state.doc.length, insert: fll }, effects: setFault.of(undefined) });
  }

  #describe(): void {
    const engine = this.host.engine;
    this.#note.textContent = engine === undefined ? 'the shipped engine is in force' : `edited engine ${engineName(engine)} in force`;
  }

  #markLine(line: number | undefined): void {
    const state = this.view.state;
    const effects: StateEffect<unknown>[] = [setFault.of(line)];
    if (line !== undefined && line >= 1 && line <= state.doc.lines) {
      effects.push(EditorView.scrollIntoView(state.doc.line(line).from, { y: 'center' }));
    }
    this.view.dispatch({ effects });
    const parent = this.view.dom.parentElement;
    if (parent) {
      if (line === undefined) delete parent.dataset.faultLine;
      else parent.dataset.faultLine = String(line);
    }
  }
}
