/**
 * The parts of the core that land one by one (fuzzy engine, motion database, policy, trainer,
 * scene generator, full simulation). The page asks the built module which exports it has, so it
 * builds and runs with any subset, and shows a part as unavailable when it is missing.
 */
import * as wasm from '../wasm-pkg/stride_wasm.js';

/** The names of the bindings the page can use, and what each one enables (for messages). */
export const OPTIONAL_BINDINGS = {
  RawEngine: 'the membership plots (the core\u2019s fuzzy engine)',
  RawMotionDb: 'the skinned character\u2019s poses (the core\u2019s motion database)',
  RawPolicy: 'loading policies (the core\u2019s policy reader)',
  RawTrainer: 'training in the page (the core\u2019s trainer)',
  generateScene: 'random layouts (the core\u2019s scene generator)',
  trainPureRl: 'training the pure-RL baseline in the page (the core\u2019s pure-RL trainer)',
} as const;

export type OptionalBinding = keyof typeof OPTIONAL_BINDINGS;

/** The raw export `name` of the core module, or undefined when this build does not have it. */
export function rawExport<T>(name: OptionalBinding | string): T | undefined {
  return (wasm as unknown as Record<string, unknown>)[name] as T | undefined;
}

export function hasBinding(name: OptionalBinding): boolean {
  return rawExport(name) !== undefined;
}

/** Why a part is unavailable, in words. */
export function unavailable(name: OptionalBinding): string {
  return `${OPTIONAL_BINDINGS[name]} is not in this build of the core yet (no ${name} export)`;
}
