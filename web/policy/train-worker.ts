/// <reference lib="webworker" />
/**
 * The page's training Web Worker, one script for both kinds of training so that the page ships
 * one copy of the core's JavaScript glue for workers, not two (about 5 KB gzipped each):
 *
 * - `train`: a policy with the core's trainer, in slices of episodes so it can report progress
 *   and the learning curve between them without freezing the page;
 * - `train-pure-rl`: the pure-RL baseline for one density (the same planner `stride
 *   train-pure-rl` makes from the same database, episodes and seed), when no shipped planner
 *   fits the walking character's database. One message in, one out.
 */
import { loadCore } from '../bridge/core';
import { coreTrainer, curveColumns, curvePoints } from '../bridge/policy';
import { trainPureRl } from '../bridge/simulation';
import type { PureRlTrainMessage, PureRlTrainRequest, TrainMessage, TrainRequest } from './train-protocol';

/** Aim for a progress message about this often, ms. */
const SLICE_MS = 100;

const post = (m: TrainMessage | PureRlTrainMessage): void => (self as unknown as DedicatedWorkerGlobalScope).postMessage(m);
const messageOf = (error: unknown): string => (error instanceof Error ? error.message : String(error));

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

async function trainPlanner(request: PureRlTrainRequest): Promise<void> {
  await loadCore();
  const started = performance.now();
  const plannerJson = trainPureRl(request.dbJson, request.density, request.episodes, BigInt(Math.max(0, Math.floor(request.seed))));
  post({ type: 'done', plannerJson, seconds: (performance.now() - started) / 1000 });
}

self.addEventListener('message', (e: MessageEvent<TrainRequest | PureRlTrainRequest>) => {
  const request = e.data;
  if (request?.type === 'train') train(request).catch((error: unknown) => post({ type: 'error', message: messageOf(error) }));
  else if (request?.type === 'train-pure-rl') trainPlanner(request).catch((error: unknown) => post({ type: 'error', message: messageOf(error) }));
});
