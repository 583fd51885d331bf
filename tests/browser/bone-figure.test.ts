/** A character without a mesh (a BVH set) is drawn as bones: bound by joint name, posed from the pose buffer, cloned with its own bones. */
import { describe, expect, it } from 'vitest';
import { Quaternion, Vector3, type Bone } from 'three';
import { clone as cloneSkinned } from 'three/examples/jsm/utils/SkeletonUtils.js';
import { boneFigure } from '../../web/scene/bone-figure';
import { Character } from '../../web/scene/character';
import { PoseBuffer } from '../../web/bridge/pose-buffer';

const SKELETON = {
  names: ['Hips', 'Spine', 'Head', 'LeftUpLeg'],
  parents: [-1, 0, 1, 0],
  offsets: [0, 1, 0, 0, 0.3, 0, 0, 0.4, 0, 0.1, -0.05, 0],
  rotations: [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1],
};

describe('bone figure', () => {
  it('binds every joint by name, draws a stick per bone with a parent, and follows the pose buffer', () => {
    const figure = boneFigure(SKELETON, ['walk']);
    expect(figure.skinnedMeshes.length).toBe(0);
    expect(figure.bindJoints(SKELETON.names)).toEqual([]);
    expect(figure.jointCount).toBe(4);
    const sticks: number[] = [];
    figure.root.traverse((o) => {
      if ((o as { isMesh?: boolean }).isMesh) sticks.push(o.scale.y);
    });
    expect(sticks.map((l) => Number(l.toFixed(3))).sort()).toEqual([0.112, 0.3, 0.4]);

    // One agent: Spine turned 90 degrees about z, the hips at (0.2, 0.9, 0.1).
    const q = new Quaternion().setFromAxisAngle(new Vector3(0, 0, 1), Math.PI / 2);
    const floats = new Float32Array(4 * 4 + 3);
    for (let j = 0; j < 4; j++) floats[4 * j + 3] = 1;
    floats.set([q.x, q.y, q.z, q.w], 4);
    floats.set([0.2, 0.9, 0.1], 16);
    const pose = new PoseBuffer().assign(floats, 1);
    figure.applyPose(pose, 0);
    const spine = figure.bones.get('Spine') as Bone;
    expect(spine.quaternion.angleTo(q)).toBeLessThan(1e-3);
    expect(figure.bones.get('Hips')!.position.toArray()).toEqual([0.2, 0.9, 0.1].map((v) => Math.fround(v)));
    figure.root.updateMatrixWorld(true);
    const head = new Vector3().setFromMatrixPosition(figure.bones.get('Head')!.matrixWorld);
    // The head swings from above the spine to its left (-x) with the spine's turn.
    expect(head.x).toBeCloseTo(0.2 - 0.4, 4);

    // The crowd's copies and the ghost clone the scene: the copy has bones of its own.
    const copy = new Character(cloneSkinned(figure.root.children[0]!), ['walk']);
    expect(copy.bindJoints(SKELETON.names)).toEqual([]);
    expect(copy.bones.get('Spine')).not.toBe(spine);
  });
});
