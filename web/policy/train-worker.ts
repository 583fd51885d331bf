/// <reference lib="webworker" />
/**
 * The Web Worker that trains a policy with the core's trainer, in slices of episodes so it can
 * report progress and the learning curve between them without freezing the page.
 */
import { loadCore } from '../bridge/core';
import { coreTrainer, curveColumns, curvePoints } from '../bridge/policy';
import type { TrainMessage, TrainRequest } from './train-protocol';

/** Aim for a progress message about this often, ms. */
const SLICE_MS = 100;

const post = (m: TrainMessage): void => (self as unknown as DedicatedWorkerGlobalScope).postMessage(m);

async function train(request: TrainRequest): Promise<void> {
  await loadCore();
  const columns = curveColumns();
  const trainer = coreTrainer(request.dbJson, BigInt(Math.max(0, Math.floor(request.seed))), request.episodes, request.algorithm);
  const started = performance.now();
  try {
    let slice = 1;
    while (!trainer.isDone()) {
      const t0 = performance.now();
      const fraction = trainer.trainEpisodes(slice);
      const ms = performance.now() - t0;
      // Grow or shrink the slice so each takes about SLICE_MS.
      slice = Math.max(1, Math.min(100_000, Math.round(slice * (ms > 0 ? Math.min(4, SLICE_MS / ms) : 4))));
      post({
        type: 'progress',
        fraction,
        episodesDone: trainer.episodesDone(),
        episodesTotal: trainer.episodesTotal(),
        curve: curvePoints(trainer.curve(), columns),
      });
    }
    post({
      type: 'done',
      policyJson: trainer.policyJson(),
      curveCsv: trainer.curveCsv(),
      curve: curvePoints(trainer.curve(), columns),
      seconds: (performance.now() - started) / 1000,
    });
  } finally {
    trainer.free();
  }
}

self.addEventListener('message', (e: MessageEvent<TrainRequest>) => {
  if (e.data?.type !== 'train') return;
  train(e.data).catch((error: unknown) => post({ type: 'error', message: error instanceof Error ? error.message : String(error) }));
});
