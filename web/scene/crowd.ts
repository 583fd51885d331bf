/**
 * Many agents drawn as one instanced mesh (one draw call however many there are): for crowds
 * beyond a few dozen, where a skinned character each would not hold the frame rate.
 */
import { ConeGeometry, InstancedMesh, Matrix4, MeshLambertMaterial, Quaternion, Vector3 } from 'three';
import { groundToThree, headingToYaw } from './ground-plane';

const HEIGHT = 1.7;
const UP = new Vector3(0, 1, 0);

export class Crowd {
  readonly mesh: InstancedMesh;
  #matrix = new Matrix4();
  #position = new Vector3();
  #rotation = new Quaternion();
  #scale = new Vector3(1, 1, 1);

  constructor(readonly capacity: number) {
    const geometry = new ConeGeometry(0.3, HEIGHT, 10);
    geometry.translate(0, HEIGHT / 2, 0);
    this.mesh = new InstancedMesh(geometry, new MeshLambertMaterial({ color: 0x9ad0ff }), Math.max(1, capacity));
    this.mesh.count = 0;
    this.mesh.frustumCulled = false;
  }

  /** Places the agents from `[x, y, heading_deg]` triples (ground plane); extra ones are dropped. */
  place(states: ArrayLike<number>): void {
    const n = Math.min(this.capacity, Math.floor(states.length / 3));
    for (let i = 0; i < n; i++) {
      groundToThree(states[3 * i]!, states[3 * i + 1]!, 0, this.#position);
      this.#rotation.setFromAxisAngle(UP, headingToYaw(states[3 * i + 2]!));
      this.#matrix.compose(this.#position, this.#rotation, this.#scale);
      this.mesh.setMatrixAt(i, this.#matrix);
    }
    this.mesh.count = n;
    this.mesh.instanceMatrix.needsUpdate = true;
  }

  dispose(): void {
    this.mesh.geometry.dispose();
    this.mesh.dispose();
  }
}
