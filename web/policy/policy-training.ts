/**
 * Trains a policy for a motion database in the training Web Worker (`train-worker.ts`, the
 * core's trainer) and resolves with its JSON, reporting the fraction done as it goes: how an
 * imported character gets the policy it walks with.
 */
import type { TrainMessage, TrainRequest } from './train-protocol';

export function trainPolicyInWorker(
  dbJson: string,
  episodes: number,
  seed: number,
  onProgress: (fraction: number) => void,
  algorithm: TrainRequest['algorithm'] = 'sarsa',
): Promise<{ policyJson: string; seconds: number }> {
  return new Promise((resolve, reject) => {
    const worker = new Worker(new URL('./train-worker.ts', import.meta.url), { type: 'module' });
    worker.addEventListener('message', (e: MessageEvent<TrainMessage>) => {
      const m = e.data;
      if (m.type === 'progress') {
        onProgress(m.fraction);
        return;
      }
      worker.terminate();
      if (m.type === 'error') reject(new Error(`training failed: ${m.message}`));
      else resolve({ policyJson: m.policyJson, seconds: m.seconds });
    });
    worker.addEventListener('error', (e) => {
      worker.terminate();
      reject(new Error(`the training worker failed: ${e.message}`));
    });
    const request: TrainRequest = { type: 'train', dbJson, seed, episodes, algorithm };
    worker.postMessage(request);
  });
}
