/**
 * The typed bridge over the WebAssembly core. It loads the module once and wraps each raw
 * binding object in a class that owns its memory: call `dispose()` when done (wasm-bindgen
 * objects are not garbage-collected reliably).
 */
import init, { RawWorld, coreVersion } from '../wasm-pkg/stride_wasm.js';

let ready: Promise<void> | undefined;

/** Loads and instantiates the WebAssembly core (idempotent). */
export function loadCore(wasmUrl?: string | URL): Promise<void> {
  if (!ready) {
    ready = init(wasmUrl ? { module_or_path: wasmUrl } : undefined).then(() => undefined);
  }
  return ready;
}

export function version(): string {
  return coreVersion();
}

export interface AgentState {
  x: number;
  y: number;
  headingDeg: number;
}

/** A simulated world, made from a scene JSON document (throws an Error naming the bad field). */
/**
 * What the core's `setScene` says an edit changed: nothing; only goals (walked to from where the
 * agents are); the obstacles (walked among from where the agents are); or a start, the crowd or
 * the planner settings, so the walk started again at time 0.
 */
export type SceneChange = 'unchanged' | 'goals' | 'obstacles' | 'restart';

const SCENE_CHANGES: readonly SceneChange[] = ['unchanged', 'goals', 'obstacles', 'restart'];

/** The core's answer, checked: a word this bridge does not know is an error, not a guess. */
export function sceneChangeOf(word: string): SceneChange {
  const change = SCENE_CHANGES.find((c) => c === word);
  if (!change) throw new Error(`the core's setScene answered '${word}', not one of ${SCENE_CHANGES.join(', ')}`);
  return change;
}

export class World {
  #raw: RawWorld | undefined;

  constructor(sceneJson: string) {
    this.#raw = new RawWorld(sceneJson);
  }

  #live(): RawWorld {
    if (!this.#raw) throw new Error('World used after dispose()');
    return this.#raw;
  }

  step(dt: number): void {
    this.#live().step(dt);
  }

  setGoal(x: number, y: number): void {
    this.#live().setGoal(x, y);
  }

  /** Takes an edited scene and says what it changed (the point agent ignores obstacles). */
  setScene(sceneJson: string): SceneChange {
    return sceneChangeOf(this.#live().setScene(sceneJson));
  }

  agent(): AgentState {
    const [x = 0, y = 0, headingDeg = 0] = this.#live().agentState();
    return { x, y, headingDeg };
  }

  get time(): number {
    return this.#live().time();
  }

  get reached(): boolean {
    return this.#live().reached();
  }

  dispose(): void {
    this.#raw?.free();
    this.#raw = undefined;
  }
}
