/**
 * Many agents drawn as one instanced mesh (one draw call however many there are): for crowds
 * beyond a few dozen, where a skinned character each would not hold the frame rate.
 */
import { BoxGeometry, CapsuleGeometry, InstancedMesh, Matrix4, MeshLambertMaterial, Quaternion, SphereGeometry, Vector3 } from 'three';
import { mergeGeometries } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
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
    const geometry = lowDetailFigure();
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

/**
 * A lower-detail person, one geometry (about 200 triangles): a capsule body, a head, and a
 * nose-like box in front of the head so the heading reads from afar (glTF +z forward).
 */
function lowDetailFigure(): ReturnType<typeof mergeGeometries> {
  const body = new CapsuleGeometry(0.22, HEIGHT - 0.7, 3, 8);
  body.translate(0, (HEIGHT - 0.7) / 2 + 0.22, 0);
  const head = new SphereGeometry(0.15, 8, 6);
  head.translate(0, HEIGHT - 0.15, 0);
  const nose = new BoxGeometry(0.08, 0.08, 0.16);
  nose.translate(0, HEIGHT - 0.17, 0.16);
  // Same attributes for all three (position, normal, uv), so they merge into one.
  const merged = mergeGeometries([body.toNonIndexed(), head.toNonIndexed(), nose.toNonIndexed()]);
  for (const g of [body, head, nose]) g.dispose();
  return merged;
}
