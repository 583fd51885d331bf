/**
 * The crowd scenarios the preset picker lists (web/ui/crowd-presets.ts): every file is in
 * public/scenes/, reads as a scene with all its agents, and the presets' crowds are the page's
 * own crowd control's: `stride crowd-bench --scenario preset-* --agents 50 --seed 1` wrote them
 * (the core's `scene/crowd_layout.rs`, checked against the files by the CLI's tests), and
 * `withCrowd(preset, 49, 1)` must give the same scene, so the command walks the crowd the page
 * shows.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { withCrowd } from '../../web/scene-doc/crowd-layout';
import { readSceneShape, type SceneDoc } from '../../web/share/scene-doc';
import { CROWD_PRESETS } from '../../web/ui/crowd-presets';

const read = (name: string): SceneDoc => readSceneShape(JSON.parse(readFileSync(`public/scenes/${name}.json`, 'utf8')));

describe('crowd scenario presets', () => {
  it('each loads with all its agents', () => {
    expect(CROWD_PRESETS.length).toBe(8);
    for (const preset of CROWD_PRESETS) {
      const doc = read(preset.name);
      expect(1 + (doc.agents?.length ?? 0), preset.name).toBe(preset.agents);
      expect(preset.label, preset.name).toMatch(String(preset.agents));
    }
    expect(read('circle-24-obstacles').obstacles).toHaveLength(4);
    expect(read('bottleneck-20').obstacles).toHaveLength(5);
    expect(read('circle-24').obstacles).toHaveLength(0);
  });

  it('the circles send every agent to its antipode', () => {
    for (const name of ['circle-24', 'circle-48', 'circle-24-obstacles']) {
      const doc = read(name);
      for (const a of [{ position: doc.agent.position, goal: doc.goal }, ...(doc.agents ?? [])]) {
        expect([a.goal[0] + a.position[0], a.goal[1] + a.position[1]], name).toEqual([0, 0]);
      }
    }
  });

  it("the presets' crowds are withCrowd's, agent for agent", () => {
    for (const [file, density] of [
      ['preset-sparse-50', 'sparse'],
      ['preset-semi-50', 'semi-cluttered'],
      ['preset-cluttered-50', 'cluttered'],
    ] as const) {
      const page = withCrowd(read(density), 49, 1);
      const core = read(file);
      expect(core.agents).toHaveLength(49);
      expect(core.agents, file).toEqual(page.agents);
      expect(core.obstacles).toEqual(page.obstacles);
      expect([core.agent, core.goal]).toEqual([page.agent, page.goal]);
    }
  });
});
