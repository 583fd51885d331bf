/**
 * A skinned glTF character: loaded with three's GLTFLoader, its bones matched to the core's
 * joints, and posed from the core's pose (local joint rotations as quaternions, in the core's
 * joint order).
 *
 * Matching: the core names a joint by its glTF node's name as written in the file (`node{n}`
 * when it has none). three's loader renames nodes (`PropertyBinding.sanitizeNodeName` drops
 * `[ ] . : /` and turns spaces into `_`, and duplicates get a suffix), so `mixamorig:Hips` or
 * `Shoulder.L` are not three's bone names. Each bone is therefore also known by its node's name
 * in the file, found through the loader's node index (`parser.associations`).
 */
import { type Bone, type Object3D, type SkinnedMesh, Group, Matrix4, Quaternion, Vector3 } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { fetchAsset } from '../bridge/assets';
import type { PoseBuffer } from '../bridge/pose-buffer';

export const DEFAULT_CHARACTER_URL = './models/character.glb';
/** Largest character file accepted, bytes. */
export const MAX_CHARACTER_BYTES = 32 * 1024 * 1024;

export class Character {
  readonly root = new Group();
  readonly skinnedMeshes: SkinnedMesh[] = [];
  readonly bones = new Map<string, Bone>();
  readonly clipNames: string[];
  /** For each core joint (in the order last given to `bindJoints`), its bone or undefined. */
  #jointBones: (Bone | undefined)[] = [];
  /**
   * For each core joint, 1 over the scale its bone's parent applies to it (the product of the
   * node scales above the bone in the file, each the mean of its three, as the core folds them
   * into translations): what turns the core's translation in metres into the bone's position.
   */
  #unscale: number[] = [];
  /**
   * The inverse of the transform above the first joint's bone in the file (an armature's
   * rotation and scale, which the core folds into that joint: RobotExpressive's is 100x and a
   * quarter turn), and of its rotation; undefined where there is none (the default character).
   */
  #belowRoot: { matrix: Matrix4; rotation: Quaternion } | undefined;
  /** Bones by their node's name in the file, where three renamed them. */
  readonly #byFileName = new Map<string, Bone>();

  /**
   * `fileName(object)`: the name the file gives the node `object` was made from, as the core
   * names its joints (undefined for objects not made from a node).
   */
  constructor(scene: Object3D, clipNames: string[], fileName: (o: Object3D) => string | undefined = () => undefined) {
    this.clipNames = clipNames;
    this.root.add(scene);
    scene.traverse((o) => {
      if ((o as SkinnedMesh).isSkinnedMesh) {
        const mesh = o as SkinnedMesh;
        mesh.castShadow = true;
        mesh.frustumCulled = false; // its bounds are the bind pose's, not the animated one's
        this.skinnedMeshes.push(mesh);
        for (const bone of mesh.skeleton.bones) {
          this.bones.set(bone.name, bone);
          const named = fileName(bone);
          if (named !== undefined && named !== bone.name) this.#byFileName.set(named, bone);
        }
      }
    });
    // A figure without a mesh (a bone figure, or its clone): its bones are the scene's own.
    if (this.skinnedMeshes.length === 0) {
      scene.traverse((o) => {
        if ((o as Bone).isBone) this.bones.set(o.name, o as Bone);
      });
    }
  }

  get jointCount(): number {
    return this.bones.size;
  }

  /**
   * Maps the core's joint names to bones (by the node's name in the file, else three's name);
   * returns the names with no bone.
   */
  bindJoints(jointNames: readonly string[]): string[] {
    this.#jointBones = jointNames.map((n) => this.#byFileName.get(n) ?? this.bones.get(n));
    this.#unscale = this.#jointBones.map((bone) => {
      let scale = 1;
      for (let o = bone?.parent; o && o !== this.root; o = o.parent) scale *= (o.scale.x + o.scale.y + o.scale.z) / 3;
      return 1 / scale;
    });
    const above = new Matrix4();
    for (let o = this.#jointBones[0]?.parent; o && o !== this.root; o = o.parent) {
      o.updateMatrix();
      above.premultiply(o.matrix);
    }
    const rotation = new Quaternion();
    above.decompose(new Vector3(), rotation, new Vector3());
    this.#belowRoot = above.equals(new Matrix4()) ? undefined : { matrix: above.clone().invert(), rotation: rotation.invert() };
    return jointNames.filter((_, i) => this.#jointBones[i] === undefined);
  }

  /** The bone of core joint `joint` (as last bound by `bindJoints`), if it has one. */
  boneOf(joint: number): Bone | undefined {
    return this.#jointBones[joint];
  }

  /**
   * Poses the bones from `agent`'s pose in `pose` (the core's simulation): each bound joint's
   * local rotation, the first joint (the hips) placed in the character's root frame (x left,
   * y up, z forward: glTF's own), and the local translation of each joint the pose carries one
   * for (a rig's animated `Body`, or a foot that is an IK control bone, which the core's foot
   * lock puts at its leg's ankle; none for the default character). Nothing when `pose` does
   * not hold that agent.
   */
  applyPose(pose: PoseBuffer, agent = 0): void {
    if (!pose.has(agent)) return;
    const n = Math.min(this.#jointBones.length, pose.jointCount);
    for (let j = 0; j < n; j++) {
      const bone = this.#jointBones[j];
      if (bone) pose.quaternion(agent, j, bone.quaternion);
    }
    const hips = this.#jointBones[0];
    if (hips) {
      pose.hips(agent, hips.position);
      // The core's hips are in the character's root frame: under the file's armature, undo it.
      if (this.#belowRoot) {
        hips.position.applyMatrix4(this.#belowRoot.matrix);
        hips.quaternion.premultiply(this.#belowRoot.rotation);
      }
    }
    for (let k = 0; k < pose.translatedCount; k++) {
      const j = pose.translatedJoint(k);
      const bone = j > 0 && j < n ? this.#jointBones[j] : undefined;
      if (!bone) continue;
      pose.translation(agent, k, bone.position);
      const unscale = this.#unscale[j]!;
      if (unscale !== 1) bone.position.multiplyScalar(unscale);
    }
  }

  /** Sets the bones' local rotations from `[x, y, z, w]` per joint (the core's order; a motion database's sampled pose). */
  applyRotations(rotations: ArrayLike<number>): void {
    const n = Math.min(this.#jointBones.length, Math.floor(rotations.length / 4));
    for (let j = 0; j < n; j++) {
      const bone = this.#jointBones[j];
      if (!bone) continue;
      bone.quaternion.set(rotations[4 * j]!, rotations[4 * j + 1]!, rotations[4 * j + 2]!, rotations[4 * j + 3]!);
    }
  }
}

/** Loads a character from a GLB/glTF file's bytes; throws an Error saying what is wrong. */
export async function parseCharacter(data: ArrayBuffer, label: string): Promise<Character> {
  if (data.byteLength > MAX_CHARACTER_BYTES) throw new Error(`${label} is larger than ${MAX_CHARACTER_BYTES} bytes`);
  const gltf = await new GLTFLoader().parseAsync(data, '').catch((e: unknown) => {
    throw new Error(`${label} is not a glTF/GLB file three.js can read (${e instanceof Error ? e.message : String(e)})`);
  });
  const nodes = (gltf.parser.json as { nodes?: { name?: unknown }[] }).nodes ?? [];
  const fileName = (o: Object3D): string | undefined => {
    const index = gltf.parser.associations.get(o)?.nodes;
    if (index === undefined) return undefined;
    const name = nodes[index]?.name;
    return typeof name === 'string' ? name : `node${index}`;
  };
  const character = new Character(gltf.scene, gltf.animations.map((a) => a.name), fileName);
  if (character.skinnedMeshes.length === 0) throw new Error(`${label} has no skinned mesh (no skin to animate)`);
  return character;
}

export async function fetchCharacter(url = DEFAULT_CHARACTER_URL): Promise<Character> {
  const response = await fetchAsset(url, MAX_CHARACTER_BYTES);
  return parseCharacter(await response.arrayBuffer(), url);
}
