/**
 * Rigs whose feet are IK control bones, drawn from the core's pose over the real core:
 * RobotExpressive's and Quaternius' `Foot.L`/`Foot.R` are children of the armature's root (their
 * foot meshes are skinned to them), beside the legs the rest of the mesh follows (`Body` ->
 * `UpperLeg` -> `LowerLeg`). The pose carries their translations, which the core's foot lock puts at those
 * legs' ankles, and the page sets them on the bones: the drawn foot bone stays at the end of the
 * shin it rests on while the character walks. Skipped with a message when ../shared is absent.
 */
import { describe, expect, it } from 'vitest';
import { Vector3, type Bone } from 'three';
import { loadCore } from '../../web/bridge/core';
import { MotionDb } from '../../web/bridge/motion-db';
import { coreTrainer } from '../../web/bridge/policy';
import { WalkingCharacter } from '../../web/bridge/simulation';
import { parseCharacter } from '../../web/scene/character';
import { SimSession } from '../../web/sim/session';
import { DEFAULT_SCENE } from '../../web/share/scene-doc';

/** `../shared/motion-data` as an absolute path, put in by vite.config.ts ('' when absent). */
declare const __STRIDE_SHARED_MOTION__: string;

const RIGS = [
  { label: 'RobotExpressive', file: 'threejs-robotexpressive/RobotExpressive.glb' },
  { label: 'Quaternius cyberpunk', file: 'quaternius-cyberpunk-cc0/Character.glb' },
];

describe('foot control bones', () => {
  for (const { label, file } of RIGS) {
    it(`draws ${label}\u2019s feet at the ankles of the legs they rest on while it walks`, async (ctx) => {
      if (__STRIDE_SHARED_MOTION__ === '') {
        console.log('skipped: ../shared/motion-data (the shared characters) is absent');
        ctx.skip();
        return;
      }
      await loadCore();
      const response = await fetch(`/@fs${__STRIDE_SHARED_MOTION__}/${file}`);
      expect(response.ok, `${file} through the test server`).toBe(true);
      const bytes = new Uint8Array(await response.arrayBuffer());
      const db = MotionDb.build(bytes, file.split('/').pop()!);
      const dbJson = db.toJson();
      db.dispose();
      const trainer = coreTrainer(dbJson, 1n, 0, 'sarsa');
      while (!trainer.isDone()) trainer.trainEpisodes(100_000);
      const policyJson = trainer.policyJson();
      trainer.free();
      const walking = new WalkingCharacter(dbJson, bytes, policyJson);
      const figure = await parseCharacter(bytes.slice().buffer, file);
      expect(figure.bindJoints(walking.jointNames)).toEqual([]);
      const names = walking.jointNames;
      const bone = (name: string): Bone => {
        const b = figure.boneOf(names.indexOf(name));
        if (!b) throw new Error(`no bone for ${name}`);
        return b;
      };
      const session = new SimSession(DEFAULT_SCENE, walking);
      const sim = session.simulation!;
      const translated = Array.from(sim.translatedJoints, (j) => names[j]);
      expect(translated).toEqual(expect.arrayContaining(['Foot.L', 'Foot.R', 'Body']));
      // The ankle: the foot's bind position in its shin's frame (where the core's leg chain ends).
      const sides = (['L', 'R'] as const).map((side) => {
        const foot = bone(`Foot.${side}`);
        const shin = bone(`LowerLeg.${side}`);
        figure.root.updateMatrixWorld(true);
        const ankle = shin.worldToLocal(foot.getWorldPosition(new Vector3()));
        return { side, foot, shin, ankle };
      });
      const [f, a, h, hips] = [new Vector3(), new Vector3(), new Vector3(), new Vector3()];
      const hipsBone = figure.boneOf(0)!;
      let [lowest, worstHips] = [Infinity, 0];
      const worst = { L: 0, R: 0 };
      let sum = 0;
      let samples = 0;
      let walked = 0;
      const start = session.agent();
      for (let step = 0; step < 8 * 60; step++) {
        session.step(1 / 60);
        if (step < 30 || step % 3 !== 0) continue;
        const pose = sim.pose(0);
        figure.applyPose(pose, 0);
        figure.root.updateMatrixWorld(true);
        // The hips where the core has them in the root frame (the figure's root is the world's
        // here), under the file's armature (100x, a quarter turn) as under none.
        pose.hips(0, hips);
        worstHips = Math.max(worstHips, hipsBone.getWorldPosition(h).distanceTo(hips));
        for (const { side, foot, shin, ankle } of sides) {
          foot.getWorldPosition(f);
          shin.localToWorld(a.copy(ankle));
          const d = f.distanceTo(a);
          worst[side] = Math.max(worst[side], d);
          lowest = Math.min(lowest, f.y);
          sum += d;
          samples++;
        }
      }
      const end = session.agent();
      walked = Math.hypot(end.x - start.x, end.y - start.y);
      console.log(
        `${label}, ${walked.toFixed(2)} m walked: drawn foot bone to its leg's ankle, mean ${((sum / samples) * 1000).toFixed(1)} mm, worst ${(worst.L * 1000).toFixed(1)} / ${(worst.R * 1000).toFixed(1)} mm (left / right); lowest ankle at ${(lowest * 1000).toFixed(0)} mm`,
      );
      expect(walked).toBeGreaterThan(3);
      expect(worstHips).toBeLessThan(1e-4);
      // Standing on the ground (not lying down, nor 100x off): the lowest ankle within centimetres
      // of it (Quaternius' dips 4.6 cm under it in some double-support steps of its turns).
      expect(lowest).toBeGreaterThan(-0.1);
      expect(lowest).toBeLessThan(0.2);
      expect(worst.L).toBeLessThan(0.03);
      expect(worst.R).toBeLessThan(0.03);
      session.dispose();
      walking.dispose();
    }, 180_000);
  }
});
