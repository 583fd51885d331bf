/**
 * The page's policies: the motion database they are checked against and trained on (its JSON
 * document), and the active policy. One instance, held by the application; the panels that
 * load characters and policies change it through these methods only.
 */
import { readPolicy, type LoadedPolicy } from './policy-file';

export class PolicyState {
  #dbJson: string | undefined;
  #active: LoadedPolicy | undefined;

  /** The motion database in use, as its JSON document (undefined until one is loaded). */
  get dbJson(): string | undefined {
    return this.#dbJson;
  }

  get active(): LoadedPolicy | undefined {
    return this.#active;
  }

  /**
   * Makes `json` the database policies are checked against. The active policy was for the old
   * database, so it is dropped, unless `keepPolicy` (the default database read on start).
   */
  setDatabase(json: string, keepPolicy = false): void {
    this.#dbJson = json;
    if (keepPolicy) return;
    this.#active?.raw.free();
    this.#active = undefined;
  }

  /**
   * Reads a policy for the database in use; on success it becomes the active one. Throws an
   * Error saying what is wrong, and the previous policy stays active.
   */
  offer(text: string, label: string): LoadedPolicy {
    const next = readPolicy(text, label, this.#dbJson);
    this.#active?.raw.free();
    this.#active = next;
    return next;
  }
}
