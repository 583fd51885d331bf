/// <reference lib="webworker" />
/**
 * The Web Worker that trains the pure-RL baseline for one density with the core (the same
 * planner `stride train-pure-rl` makes from the same database, episodes and seed), when no
 * shipped planner fits the walking character's database. One message in, one out.
 */
import { loadCore } from '../bridge/core';
import { trainPureRl } from '../bridge/simulation';
import type { PureRlTrainMessage, PureRlTrainRequest } from './train-protocol';

const post = (m: PureRlTrainMessage): void => (self as unknown as DedicatedWorkerGlobalScope).postMessage(m);

self.addEventListener('message', (e: MessageEvent<PureRlTrainRequest>) => {
  if (e.data?.type !== 'train-pure-rl') return;
  const { dbJson, density, episodes, seed } = e.data;
  loadCore()
    .then(() => {
      const started = performance.now();
      const plannerJson = trainPureRl(dbJson, density, episodes, BigInt(Math.max(0, Math.floor(seed))));
      post({ type: 'done', plannerJson, seconds: (performance.now() - started) / 1000 });
    })
    .catch((error: unknown) => post({ type: 'error', message: error instanceof Error ? error.message : String(error) }));
});
