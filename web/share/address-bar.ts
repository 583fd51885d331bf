/**
 * Keeps the address bar carrying the current scene (`#scene=...`), with `history.replaceState`
 * after edits settle, so dragging does not flood the history or compress on every pointer move.
 */
import { encodeScene, withSceneFragment } from './link-codec';
import type { SceneDoc } from './scene-doc';

export class AddressBar {
  #timer: ReturnType<typeof setTimeout> | undefined;
  #latest: SceneDoc | undefined;
  #written: Promise<string> = Promise.resolve(location.href);
  /** Encodings finish out of order; only the newest one may write the address bar. */
  #sequence = 0;
  /** The `#scene=` value last written (to tell our own hash changes from the user's). */
  lastValue = '';

  constructor(readonly delayMs = 250) {}

  /** Writes `doc` into the address bar once edits pause for `delayMs`. */
  schedule(doc: SceneDoc): void {
    this.#latest = doc;
    clearTimeout(this.#timer);
    this.#timer = setTimeout(() => void this.flush(), this.delayMs);
  }

  /** Writes the latest scheduled scene now; resolves to the full link. */
  flush(): Promise<string> {
    clearTimeout(this.#timer);
    const doc = this.#latest;
    this.#latest = undefined;
    if (doc) {
      const sequence = ++this.#sequence;
      this.#written = encodeScene(doc).then((value) => {
        const url = withSceneFragment(location.href, value);
        if (sequence !== this.#sequence) return url; // a newer scene is being written
        this.lastValue = value;
        history.replaceState(history.state, '', url);
        return url;
      });
    }
    return this.#written;
  }
}
