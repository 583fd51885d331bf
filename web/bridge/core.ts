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
