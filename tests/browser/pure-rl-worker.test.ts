/**
 * The pure-RL planner trained in a Web Worker is the very planner the CLI made for the shipped
 * file (same database, density, episodes and seed): WebAssembly and native agree byte for byte.
 */
import { describe, expect, it } from 'vitest';
import { trainPureRlInWorker } from '../../web/policy/pure-rl-training';
import { publicFile } from './public-file';

describe('the pure-RL planner worker', () => {
  it('trains the same planner as `stride train-pure-rl` made for public/planners', async (ctx) => {
    const [db, shipped] = await Promise.all([publicFile('motion/default-db.json'), publicFile('planners/pure-rl-sparse.json')]);
    if (!db || !shipped) {
      console.log('skipped: public/motion/default-db.json or public/planners/pure-rl-sparse.json is absent');
      return ctx.skip();
    }
    const { plannerJson, seconds } = await trainPureRlInWorker(await db.text(), 'sparse');
    expect(seconds).toBeGreaterThan(0);
    expect(plannerJson).toBe(await shipped.text());
  }, 120_000);

  it('says what is wrong with a bad database', async () => {
    await expect(trainPureRlInWorker('{"format":"stride-motion-db"', 'sparse')).rejects.toThrow(/motion database/);
  });
});
