import { describe, expect, it } from 'vitest';
import { Quaternion, Vector3 } from 'three';
import { PoseBuffer, poseStride } from '../../web/bridge/pose-buffer';

/** Poses as the core lays them out: per agent, a quaternion per joint, then the hips. */
function corePoses(agents: number, joints: number): Float32Array {
  const floats = new Float32Array(agents * poseStride(joints));
  for (let a = 0; a < agents; a++) {
    const at = a * poseStride(joints);
    for (let j = 0; j < joints; j++) floats.set([a, j, 0.5, 1], at + 4 * j);
    floats.set([a + 0.25, 1, -a], at + 4 * joints);
  }
  return floats;
}

describe('PoseBuffer', () => {
  it('reads each agent\u2019s joint rotations and then its hips from the core\u2019s layout', () => {
    const poses = new PoseBuffer().assign(corePoses(3, 5), 3);
    expect([poses.count, poses.jointCount, poses.stride]).toEqual([3, 5, 23]);
    const q = new Quaternion();
    poses.quaternion(2, 4, q);
    expect(q.toArray()).toEqual([2, 4, 0.5, 1]);
    const hips = new Vector3();
    poses.hips(1, hips);
    expect(hips.toArray()).toEqual([1.25, 1, -1]);
    expect([poses.has(0), poses.has(2), poses.has(3), poses.has(-1)]).toEqual([true, true, false, false]);
  });

  it('holds no pose when the copy is empty or not whole poses', () => {
    const poses = new PoseBuffer();
    expect(poses.assign(new Float32Array(0), 1).count).toBe(0);
    expect(poses.assign(corePoses(2, 5), 3).count).toBe(0);
    expect(poses.assign(new Float32Array(3), 1).count).toBe(0); // the hips but no joint
    expect(poses.assign(corePoses(1, 2), 1).jointCount).toBe(2);
  });
});
