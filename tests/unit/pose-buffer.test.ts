import { describe, expect, it } from 'vitest';
import { Quaternion, Vector3 } from 'three';
import { PoseBuffer, poseStride } from '../../web/bridge/pose-buffer';

/**
 * Poses as the core lays them out: per agent, a quaternion per joint, then the hips, then a
 * translation for each of `translated` joints.
 */
function corePoses(agents: number, joints: number, translated = 0): Float32Array {
  const stride = poseStride(joints, translated);
  const floats = new Float32Array(agents * stride);
  for (let a = 0; a < agents; a++) {
    const at = a * stride;
    for (let j = 0; j < joints; j++) floats.set([a, j, 0.5, 1], at + 4 * j);
    floats.set([a + 0.25, 1, -a], at + 4 * joints);
    for (let k = 0; k < translated; k++) floats.set([a, k, -0.5], at + 4 * joints + 3 + 3 * k);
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

  it('reads the translations of the translated joints after the hips', () => {
    const joints = [1, 4];
    const poses = new PoseBuffer().assign(corePoses(3, 5, 2), 3, joints);
    expect([poses.count, poses.jointCount, poses.stride, poses.translatedCount]).toEqual([3, 5, 29, 2]);
    expect([poses.translatedJoint(0), poses.translatedJoint(1)]).toEqual([1, 4]);
    const q = new Quaternion();
    poses.quaternion(2, 4, q);
    expect(q.toArray()).toEqual([2, 4, 0.5, 1]);
    const v = new Vector3();
    poses.hips(1, v);
    expect(v.toArray()).toEqual([1.25, 1, -1]);
    poses.translation(2, 1, v);
    expect(v.toArray()).toEqual([2, 1, -0.5]);
    poses.translation(0, 0, v);
    expect(v.toArray()).toEqual([0, 0, -0.5]);
    // Without the translated joints the same floats are not whole poses of 5 joints.
    expect(new PoseBuffer().assign(corePoses(3, 5, 2), 3).jointCount).not.toBe(5);
    expect(new PoseBuffer().assign(corePoses(1, 5), 1, joints).count).toBe(0);
    expect(new PoseBuffer().assign(corePoses(1, 5), 1).translatedCount).toBe(0);
  });

  it('holds no pose when the copy is empty or not whole poses', () => {
    const poses = new PoseBuffer();
    expect(poses.assign(new Float32Array(0), 1).count).toBe(0);
    expect(poses.assign(corePoses(2, 5), 3).count).toBe(0);
    expect(poses.assign(new Float32Array(3), 1).count).toBe(0); // the hips but no joint
    expect(poses.assign(corePoses(1, 2), 1).jointCount).toBe(2);
  });
});
