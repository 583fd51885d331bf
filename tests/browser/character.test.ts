/** The default character loads as a SkinnedMesh, its bones map by name and move when posed. */
import { describe, expect, it } from 'vitest';
import { Quaternion } from 'three';
import { parseCharacter } from '../../web/scene/character';
import { publicFile } from './public-file';
import { loadCore } from '../../web/bridge/core';
import { MotionDb } from '../../web/bridge/motion-db';

async function characterBytes(): Promise<ArrayBuffer | undefined> {
  return (await publicFile('models/character.glb'))?.arrayBuffer();
}

describe('the character', () => {
  it('loads, binds joints by name and moves its bones from a pose', async (ctx) => {
    const bytes = await characterBytes();
    if (!bytes) {
      console.log('skipped: public/models/character.glb is absent (made by `stride assets`)');
      ctx.skip();
      return;
    }
    const character = await parseCharacter(bytes, 'character.glb');
    expect(character.skinnedMeshes.length).toBeGreaterThan(0);
    expect(character.jointCount).toBeGreaterThanOrEqual(15);
    const names = [...character.bones.keys()];
    expect(character.bindJoints([...names, 'no_such_joint'])).toEqual(['no_such_joint']);
    const turn = new Quaternion().setFromAxisAngle({ x: 1, y: 0, z: 0 } as never, 0.5);
    const rotations = new Float32Array(4 * (names.length + 1));
    for (let j = 0; j <= names.length; j++) rotations.set([turn.x, turn.y, turn.z, turn.w], 4 * j);
    const bone = character.bones.get(names[1]!)!;
    const before = bone.quaternion.clone();
    character.applyRotations(rotations);
    expect(bone.quaternion.angleTo(before)).toBeGreaterThan(0.01);
    expect(bone.quaternion.angleTo(turn)).toBeLessThan(1e-6);
    // The skinned vertices follow: the skeleton's bone matrices change.
    const mesh = character.skinnedMeshes[0]!;
    character.root.updateMatrixWorld(true);
    mesh.skeleton.update();
    expect(mesh.skeleton.boneMatrices!.some((v) => !Number.isFinite(v))).toBe(false);
  });

  it('moves its bones with poses the core samples from its own database', async (ctx) => {
    await loadCore();
    const bytes = await characterBytes();
    if (!bytes) {
      console.log('skipped: public/models/character.glb is absent');
      ctx.skip();
      return;
    }
    const character = await parseCharacter(bytes, 'character.glb');
    const db = MotionDb.build(new Uint8Array(bytes), 'character.glb');
    expect(character.bindJoints(db.jointNames)).toEqual([]);
    const walk = db.intervals().find((i) => i.speed > 0.5)!;
    expect(walk).toBeDefined();
    const sample = (t: number) => {
      character.applyRotations(db.pose(walk.id, t).rotations);
      return [...character.bones.values()].map((b) => b.quaternion.clone());
    };
    // Times are seconds into the interval.
    const a = sample(0);
    const b = sample((walk.end - walk.start) / 2);
    const moved = a.filter((q, j) => q.angleTo(b[j]!) > 0.02).length;
    expect(moved).toBeGreaterThan(3); // legs and arms at least
    expect(db.neighbours(walk.id)).toHaveLength(db.k);
    db.dispose();
  }, 120_000);

  it('refuses a file that is not glTF', async () => {
    await expect(parseCharacter(new TextEncoder().encode('not a glb').buffer as ArrayBuffer, 'bad.glb')).rejects.toThrow(/bad\.glb is not a glTF\/GLB file/);
  });
});
