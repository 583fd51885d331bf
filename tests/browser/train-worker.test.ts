/** The training worker loads the core in its own thread and reports the core's errors. */
import { describe, expect, it } from 'vitest';
import type { TrainMessage, TrainRequest } from '../../web/policy/train-protocol';
import { loadCore } from '../../web/bridge/core';

function run(request: TrainRequest): Promise<TrainMessage> {
  const worker = new Worker(new URL('../../web/policy/train-worker.ts', import.meta.url), { type: 'module' });
  return new Promise((resolve, reject) => {
    worker.addEventListener('message', (e: MessageEvent<TrainMessage>) => {
      if (e.data.type === 'progress') return;
      worker.terminate();
      resolve(e.data);
    });
    worker.addEventListener('error', (e) => reject(new Error(e.message)));
    worker.postMessage(request);
  });
}

describe('training worker', () => {
  it('reports the core trainer refusing a database that is not one', async () => {
    await loadCore();
    const reply = await run({ type: 'train', dbJson: '{"format": "not-a-db"}', seed: 1, episodes: 10, algorithm: 'q' });
    expect(reply.type).toBe('error');
    expect(reply.type === 'error' && reply.message).toMatch(/motion database/);
  }, 60_000);
});
