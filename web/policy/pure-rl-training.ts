/**
 * The page's side of the pure-RL planner training: trains a planner for a database and density
 * in the training Web Worker (`train-worker.ts`; the page keeps running) and resolves with its JSON.
 */
import type { PureRlTrainMessage, PureRlTrainRequest } from './train-protocol';

/** Episodes of the planners the page trains, as of those it ships (docs/pure-rl.md). */
export const PAGE_PURE_RL_EPISODES = 5000;
export const PAGE_PURE_RL_SEED = 1;

export function trainPureRlInWorker(dbJson: string, density: PureRlTrainRequest['density']): Promise<{ plannerJson: string; seconds: number }> {
  return new Promise((resolve, reject) => {
    const worker = new Worker(new URL('./train-worker.ts', import.meta.url), { type: 'module' });
    const done = (): void => worker.terminate();
    worker.addEventListener('message', (e: MessageEvent<PureRlTrainMessage>) => {
      done();
      if (e.data.type === 'done') resolve({ plannerJson: e.data.plannerJson, seconds: e.data.seconds });
      else reject(new Error(e.data.message));
    });
    worker.addEventListener('error', (e) => {
      done();
      reject(new Error(`the planner worker failed: ${e.message || 'it could not start'}`));
    });
    const request: PureRlTrainRequest = { type: 'train-pure-rl', dbJson, density, episodes: PAGE_PURE_RL_EPISODES, seed: PAGE_PURE_RL_SEED };
    worker.postMessage(request);
  });
}
