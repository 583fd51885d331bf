/**
 * The other agents of a crowd (agent 0 is the stage's own figure): the first few as full
 * skinned characters posed by the core (clones of the loaded character, SkeletonUtils), the
 * rest as one instanced lower-detail figure each (one draw call for all of them), and a small
 * goal marker per agent.
 */
import { CylinderGeometry, Group, InstancedMesh, Matrix4, MeshLambertMaterial, type Object3D, Vector3, Quaternion } from 'three';
import { clone as cloneSkinned } from 'three/examples/jsm/utils/SkeletonUtils.js';
import type { PoseBuffer } from '../bridge/pose-buffer';
import { Character } from './character';
import { Crowd } from './crowd';
import { groundToThree, headingToYaw } from './ground-plane';

/** Most agents besides agent 0 drawn as skinned characters; beyond them, instanced figures. */
export const SKINNED_AGENTS = 8;

export class CrowdFigures {
  readonly group = new Group();
  #skinned: Character[] = [];
  #instanced: Crowd | undefined;
  #goals: InstancedMesh | undefined;
  #template: Character | undefined;
  #jointNames: readonly string[] = [];
  #count = 0;
  /** Skinned agents allowed now (the quality level lowers it when frames are slow). */
  #skinnedLimit = SKINNED_AGENTS;
  #states = new Float64Array(0);
  #matrix = new Matrix4();
  #position = new Vector3();
  #unit = new Vector3(1, 1, 1);
  #identity = new Quaternion();

  /** How many agents besides agent 0 there are. */
  get count(): number {
    return this.#count;
  }

  /** How many of them are skinned characters (the rest are instanced). */
  get skinnedCount(): number {
    return this.#skinned.filter((c) => c.root.visible).length;
  }

  /** How many are instanced figures (drawn from the next `update`). */
  get instancedCount(): number {
    return this.#count - this.skinnedCount;
  }

  /** The character the skinned agents are clones of (undefined: every agent instanced). */
  setTemplate(template: Character | undefined, jointNames: readonly string[]): void {
    if (template === this.#template) return;
    this.#template = template;
    this.#jointNames = jointNames;
    for (const c of this.#skinned) this.group.remove(c.root);
    this.#skinned = [];
    this.resize(this.#count);
  }

  /** At most `n` skinned agents (0..SKINNED_AGENTS); the others become instanced figures. */
  setSkinnedLimit(n: number): void {
    const limit = Math.max(0, Math.min(SKINNED_AGENTS, Math.floor(n)));
    if (limit === this.#skinnedLimit) return;
    this.#skinnedLimit = limit;
    this.resize(this.#count);
  }

  /** Makes room for `n` agents besides agent 0 (their goals are `goals`, ground `[x, y]`). */
  resize(n: number, goals?: readonly (readonly [number, number])[]): void {
    this.#count = Math.max(0, n);
    const skinned = this.#template ? Math.min(this.#skinnedLimit, this.#count) : 0;
    while (this.#template && this.#skinned.length < skinned) {
      const source = this.#template.root.children[0];
      if (!source) break;
      const figure = new Character(cloneSkinned(source), this.#template.clipNames);
      figure.bindJoints(this.#jointNames);
      this.#skinned.push(figure);
      this.group.add(figure.root);
    }
    this.#skinned.forEach((c, k) => (c.root.visible = k < skinned));
    const instanced = this.#count - skinned;
    if (instanced > 0 && (this.#instanced?.capacity ?? 0) < instanced) {
      if (this.#instanced) {
        this.group.remove(this.#instanced.mesh);
        this.#instanced.dispose();
      }
      this.#instanced = new Crowd(Math.max(instanced, 2 * (this.#instanced?.capacity ?? 0)));
      this.#instanced.mesh.castShadow = true;
      this.group.add(this.#instanced.mesh);
    }
    if (this.#instanced) this.#instanced.place([]);
    if (goals) this.#placeGoals(goals);
    this.#states = new Float64Array(3 * instanced);
  }

  #placeGoals(goals: readonly (readonly [number, number])[]): void {
    if (!this.#goals || this.#goals.count < goals.length) {
      if (this.#goals) {
        this.group.remove(this.#goals);
        this.#goals.dispose();
      }
      // A flat translucent disk: visible on the grid and big enough to grab.
      const disk = new CylinderGeometry(0.3, 0.3, 0.04, 20);
      disk.translate(0, 0.03, 0);
      const material = new MeshLambertMaterial({ color: 0x9ad0ff, transparent: true, opacity: 0.7 });
      this.#goals = new InstancedMesh(disk, material, Math.max(1, goals.length));
      this.#goals.frustumCulled = false;
      // Dragging one moves that agent's goal (the pointer editor reads the instance).
      this.#goals.userData.instanceHandle = 'agent-goal';
      this.group.add(this.#goals);
    }
    goals.forEach(([x, y], i) => {
      groundToThree(x, y, 0, this.#position);
      this.#matrix.compose(this.#position, this.#identity, this.#unit);
      this.#goals!.setMatrixAt(i, this.#matrix);
    });
    this.#goals.count = goals.length;
    this.#goals.instanceMatrix.needsUpdate = true;
    // Raycasts test against the bounds of all instances: they moved.
    this.#goals.boundingSphere = null;
    this.#goals.boundingBox = null;
  }

  /** What a pointer may pick among the crowd: the goal markers. */
  pickables(): Object3D[] {
    return this.#goals && this.#goals.count > 0 ? [this.#goals] : [];
  }

  /** Ground position of crowd agent `index`'s goal marker (`agents[index]`), if shown. */
  goalMarker(index: number): Vector3 | undefined {
    if (!this.#goals || index < 0 || index >= this.#goals.count) return undefined;
    this.#goals.getMatrixAt(index, this.#matrix);
    return new Vector3().setFromMatrixPosition(this.#matrix);
  }

  /**
   * Places every agent but agent 0 from the core's `[x, y, heading_deg]` per agent (agent 0
   * first), posing the skinned ones from `poses` (the poses of agents 0.., when there are any).
   */
  update(states: Float64Array, poses: PoseBuffer | undefined): void {
    const n = Math.min(this.#count, Math.floor(states.length / 3) - 1);
    let k = 0;
    for (; k < n && k < this.#skinned.length && this.#skinned[k]!.root.visible; k++) {
      const figure = this.#skinned[k]!;
      const agent = k + 1;
      groundToThree(states[3 * agent]!, states[3 * agent + 1]!, 0, figure.root.position);
      figure.root.rotation.y = headingToYaw(states[3 * agent + 2]!);
      if (poses) figure.applyPose(poses, agent);
    }
    if (!this.#instanced) return;
    const rest = Math.max(0, n - k);
    const view = this.#states.length >= 3 * rest ? this.#states : (this.#states = new Float64Array(3 * rest));
    view.set(states.subarray(3 * (k + 1), 3 * (k + 1 + rest)));
    this.#instanced.place(view.subarray(0, 3 * rest));
  }
}
