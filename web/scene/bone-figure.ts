/**
 * A character without a mesh (a BVH set): its skeleton as three.js bones in the bind pose, each
 * bone drawn as a thin box from the joint to its child, posed by the same pose buffer as a
 * skinned character (`Character.applyPose`: the bones carry the core's joint names).
 */
import { Bone, BoxGeometry, Group, Mesh, MeshLambertMaterial, Quaternion, Vector3 } from 'three';
import { Character } from './character';

const UP = new Vector3(0, 1, 0);

export interface BoneSkeleton {
  names: readonly string[];
  /** Parent of every joint, -1 for the root; parents come before children. */
  parents: ArrayLike<number>;
  /** Bind translation relative to the parent, 3 numbers a joint, metres. */
  offsets: ArrayLike<number>;
  /** Bind rotation, `[x, y, z, w]` a joint. */
  rotations: ArrayLike<number>;
}

/** The bone figure of `skeleton`; `thickness` is each bone's width, metres. */
export function boneFigure(skeleton: BoneSkeleton, clipNames: string[], thickness = 0.035): Character {
  const scene = new Group();
  scene.name = 'bone figure';
  const geometry = new BoxGeometry(1, 1, 1);
  geometry.translate(0, 0.5, 0);
  const material = new MeshLambertMaterial({ color: 0x5ab0ff });
  const bones: Bone[] = [];
  skeleton.names.forEach((name, j) => {
    const bone = new Bone();
    bone.name = name;
    bone.position.set(skeleton.offsets[3 * j]!, skeleton.offsets[3 * j + 1]!, skeleton.offsets[3 * j + 2]!);
    bone.quaternion.set(skeleton.rotations[4 * j]!, skeleton.rotations[4 * j + 1]!, skeleton.rotations[4 * j + 2]!, skeleton.rotations[4 * j + 3]!);
    const parent = bones[skeleton.parents[j]!];
    (parent ?? scene).add(bone);
    bones.push(bone);
    const length = bone.position.length();
    if (parent && length > 1e-4) {
      // The bone from the parent joint to this one, in the parent's frame.
      const stick = new Mesh(geometry, material);
      stick.quaternion.copy(new Quaternion().setFromUnitVectors(UP, bone.position.clone().normalize()));
      stick.scale.set(thickness, length, thickness);
      stick.castShadow = true;
      parent.add(stick);
    }
  });
  return new Character(scene, clipNames);
}
