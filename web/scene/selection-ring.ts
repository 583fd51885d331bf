/**
 * The mark of the agent whose planner the fuzzy panel shows: a flat ring on the ground around
 * it, placed each frame from the core's `[x, y, heading_deg]` of every agent.
 */
import { Mesh, MeshBasicMaterial, RingGeometry } from 'three';
import { groundToThree } from './ground-plane';

export class SelectionRing {
  readonly mesh: Mesh;

  constructor() {
    const geometry = new RingGeometry(0.42, 0.52, 40);
    geometry.rotateX(-Math.PI / 2); // its face up, seen from the camera above the ground
    // One-sided: three.js draws a transparent double-sided mesh in two passes (two draw calls).
    const material = new MeshBasicMaterial({ color: 0xffd166, transparent: true, opacity: 0.9, depthWrite: false });
    this.mesh = new Mesh(geometry, material);
    this.mesh.position.y = 0.02;
    this.mesh.renderOrder = 1;
    this.mesh.visible = false;
    this.mesh.name = 'selected-agent';
  }

  /**
   * Around agent `index` of `states` (three numbers per agent); shown when there is a choice
   * (a crowd), hidden for a lone character (the one the panel shows) or no such agent.
   */
  place(states: ArrayLike<number> | undefined, index: number): void {
    const x = states?.[3 * index];
    const y = states?.[3 * index + 1];
    this.mesh.visible = x !== undefined && y !== undefined && (states?.length ?? 0) > 3;
    if (x !== undefined && y !== undefined) groundToThree(x, y, 0.02, this.mesh.position);
  }

  dispose(): void {
    this.mesh.geometry.dispose();
    (this.mesh.material as MeshBasicMaterial).dispose();
  }
}
