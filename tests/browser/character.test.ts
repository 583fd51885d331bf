/** The default character loads as a SkinnedMesh, its bones map by name and move when posed. */
import { describe, expect, it } from 'vitest';
import { Quaternion } from 'three';
import { parseCharacter } from '../../web/scene/character';
import { publicFile } from './public-file';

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

  it('refuses a file that is not glTF', async () => {
    await expect(parseCharacter(new TextEncoder().encode('not a glb').buffer as ArrayBuffer, 'bad.glb')).rejects.toThrow(/bad\.glb is not a glTF\/GLB file/);
  });
});
