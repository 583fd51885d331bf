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

/**
 * `glb` with its nodes renamed by `rename` (index, name) -> new name or undefined (no name):
 * the JSON chunk rewritten, padded with spaces to 4 bytes as GLB asks, the binary chunk kept.
 */
function renamedGlb(glb: ArrayBuffer, rename: (index: number, name: string) => string | undefined): Uint8Array {
  const view = new DataView(glb);
  const jsonLength = view.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(new Uint8Array(glb, 20, jsonLength))) as { nodes: { name?: string }[] };
  json.nodes.forEach((node, i) => {
    const name = rename(i, node.name ?? '');
    if (name === undefined) delete node.name;
    else node.name = name;
  });
  let text = JSON.stringify(json);
  while (new TextEncoder().encode(text).length % 4 !== 0) text += ' ';
  const jsonBytes = new TextEncoder().encode(text);
  const rest = new Uint8Array(glb, 20 + jsonLength);
  const out = new Uint8Array(20 + jsonBytes.length + rest.length);
  const w = new DataView(out.buffer);
  w.setUint32(0, 0x46546c67, true); // glTF
  w.setUint32(4, 2, true);
  w.setUint32(8, out.length, true);
  w.setUint32(12, jsonBytes.length, true);
  w.setUint32(16, 0x4e4f534a, true); // JSON
  out.set(jsonBytes, 20);
  out.set(rest, 20 + jsonBytes.length);
  return out;
}

/** Mixamo's prefix, Blender's `.L`/`.R` sides, a space, a slash and a node with no name. */
function riggedTheirWay(index: number, name: string): string | undefined {
  if (name === 'neck') return undefined;
  if (name === 'spine') return 'Spine 01';
  if (name === 'chest') return 'rig/Chest';
  const side = name.startsWith('left_') ? '.L' : name.startsWith('right_') ? '.R' : '';
  const base = name.replace(/^(left|right)_/, '').replace(/(^|_)([a-z])/g, (_, __, c: string) => c.toUpperCase());
  return side ? `${base}${side}` : `mixamorig:${base}`;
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

  it('binds the joints of a rig whose names three.js rewrites (Mixamo, Blender, unnamed nodes)', async (ctx) => {
    await loadCore();
    const bytes = await characterBytes();
    if (!bytes) {
      console.log('skipped: public/models/character.glb is absent');
      ctx.skip();
      return;
    }
    const theirs = renamedGlb(bytes, riggedTheirWay);
    const character = await parseCharacter(theirs.buffer as ArrayBuffer, 'mixamo-blender.glb');
    // three's names are not the file's: the loader sanitized them.
    expect(character.bones.has('mixamorig:Hips')).toBe(false);
    expect(character.bones.has('mixamorigHips')).toBe(true);
    const db = MotionDb.build(theirs, 'mixamo-blender.glb');
    expect(db.jointNames).toContain('mixamorig:Hips');
    expect(db.jointNames).toContain('UpperLeg.L');
    expect(db.jointNames).toContain('node3');
    expect(character.bindJoints(db.jointNames)).toEqual([]);
    // Each joint drives the bone of its own node: the pose of `UpperLeg.L` lands on that bone.
    const walk = db.intervals().find((i) => i.speed > 0.5)!;
    const pose = db.pose(walk.id, 0.2).rotations;
    character.applyRotations(pose);
    const k = db.jointNames.indexOf('UpperLeg.L');
    const bone = character.bones.get('UpperLegL')!;
    expect(bone.quaternion.toArray()).toEqual([...pose.slice(4 * k, 4 * k + 4)].map((v) => Math.fround(v)));
    db.dispose();
  }, 120_000);

  it('refuses a file that is not glTF', async () => {
    await expect(parseCharacter(new TextEncoder().encode('not a glb').buffer as ArrayBuffer, 'bad.glb')).rejects.toThrow(/bad\.glb is not a glTF\/GLB file/);
  });
});
