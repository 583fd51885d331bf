/**
 * Keeps the address bar carrying the current scene (`#scene=...`, with the edited FLL engine in
 * `planner.engine_fll` when there is one), with `history.replaceState`
 * after edits settle, so dragging does not flood the history or compress on every pointer move.
 */
import { encodeShared, withSceneFragment } from './link-codec';
import type { SceneDoc } from './scene-doc';

export class AddressBar {
  #timer: ReturnType<typeof setTimeout> | undefined;
  #latest: { doc: SceneDoc; engine: string | undefined } | undefined;
  /** The engine links carry (undefined: the shipped one, never carried). */
  #engine: string | undefined;
  /** Told after each write whether the engine had to be left out of the link (too large). */
  onEngineLeftOut: (leftOut: boolean) => void = () => undefined;
  /** Whether the link last written left the edited engine out (too large to share). */
  engineLeftOut = false;
  #written: Promise<string> = Promise.resolve(location.href);
  /** Encodings finish out of order; only the newest one may write the address bar. */
  #sequence = 0;
  /** The `#scene=` value last written (to tell our own hash changes from the user's). */
  lastValue = '';

  constructor(readonly delayMs = 250) {}

  /**
   * Writes `doc` into the address bar once edits pause for `delayMs`, with the edited engine
   * (`setEngine`) when there is one.
   */
  schedule(doc: SceneDoc): void {
    this.#latest = { doc, engine: this.#engine };
    clearTimeout(this.#timer);
    this.#timer = setTimeout(() => void this.flush(), this.delayMs);
  }

  /** The engine the next links carry (undefined: the shipped one); `doc` is written with it. */
  setEngine(engine: string | undefined, doc: SceneDoc): void {
    this.#engine = engine;
    this.schedule(doc);
  }

  /** Writes the latest scheduled scene now; resolves to the full link. */
  flush(): Promise<string> {
    clearTimeout(this.#timer);
    const latest = this.#latest;
    this.#latest = undefined;
    if (latest) {
      const sequence = ++this.#sequence;
      this.#written = encodeShared(latest.doc, latest.engine).then(({ value, engineLeftOut }) => {
        const url = withSceneFragment(location.href, value);
        if (sequence !== this.#sequence) return url; // a newer scene is being written
        this.lastValue = value;
        history.replaceState(history.state, '', url);
        this.engineLeftOut = engineLeftOut;
        this.onEngineLeftOut(engineLeftOut);
        return url;
      });
    }
    return this.#written;
  }
}
