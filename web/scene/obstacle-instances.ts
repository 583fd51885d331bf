/**
 * Boxes and cylinders drawn as one instanced mesh per shape: a unit geometry placed, turned and
 * scaled per obstacle. With software WebGL most of the render call's JavaScript is per draw call
 * (uniforms, program and buffer state, each command copied into the command buffer), and every
 * obstacle as its own mesh was two draw calls with shadows; a shape's instances are two in all.
 */
import { Box3, type BufferGeometry, Color, InstancedMesh, type Material, Matrix4, type Object3D, Quaternion, Vector3 } from 'three';
import type { ObstacleDoc } from '../share/scene-doc';
import type { Handle } from '../scene-doc/scene-edits';
import { groundToThree } from './ground-plane';

/** The obstacles one instanced mesh shows, in instance order. */
export interface InstancePlacement {
  matrix: Matrix4;
  handle: Handle;
}

const UP = new Vector3(0, 1, 0);

/**
 * The instance matrix of a box or cylinder of height `height` for a unit geometry (a 1 x height x 1
 * box, a cylinder of radius 1) standing on the ground.
 */
export function obstacleMatrix(o: Exclude<ObstacleDoc, { shape: 'polygon' }>, height: number, target = new Matrix4()): Matrix4 {
  const position = groundToThree(o.center[0], o.center[1], height / 2);
  if (o.shape === 'cylinder') return target.compose(position, new Quaternion(), new Vector3(o.radius, 1, o.radius));
  // Ground rotation is counter-clockwise seen from above, which is +y in three.js (y up), and
  // the box's own x/y extents are along three x/-z, so the same angle applies directly.
  const turn = new Quaternion().setFromAxisAngle(UP, ((o.rotation_deg ?? 0) * Math.PI) / 180);
  return target.compose(position, turn, new Vector3(o.size[0], 1, o.size[1]));
}

/**
 * World bounds of what a ray hit or a handle names: one instance of an instanced mesh, else the
 * object with its children (Box3.setFromObject takes all instances together).
 */
export function boundsOf(object: Object3D, instanceId?: number, target = new Box3()): Box3 {
  if (!(object instanceof InstancedMesh) || instanceId === undefined) return target.setFromObject(object);
  if (!object.geometry.boundingBox) object.geometry.computeBoundingBox();
  object.updateWorldMatrix(true, false);
  const matrix = new Matrix4();
  object.getMatrixAt(instanceId, matrix);
  return target.copy(object.geometry.boundingBox!).applyMatrix4(matrix.premultiply(object.matrixWorld));
}

/**
 * One shape's obstacles. The instanced mesh is replaced by a larger one when more obstacles
 * come than it has room for; `mesh` is the one to add to the scene (`onReplace` says when it changed).
 */
export class ObstacleInstances {
  #mesh: InstancedMesh;
  #handles: Handle[] = [];
  #color = new Color();

  constructor(
    readonly geometry: BufferGeometry,
    material: Material,
    /** Tells the stage which surface's material the mesh wears (the quality level swaps them). */
    readonly surface: string,
    readonly onReplace: (old: InstancedMesh, next: InstancedMesh) => void,
    capacity = 16,
  ) {
    this.#mesh = this.#make(material, capacity);
  }

  get mesh(): InstancedMesh {
    return this.#mesh;
  }

  get count(): number {
    return this.#mesh.count;
  }

  /** Shows these obstacles (all of them in one draw call per pass). */
  show(placements: readonly InstancePlacement[]): void {
    if (placements.length > this.#mesh.instanceMatrix.count) {
      const old = this.#mesh;
      this.#mesh = this.#make(old.material as Material, Math.max(placements.length, 2 * old.instanceMatrix.count));
      this.onReplace(old, this.#mesh);
      old.dispose();
    }
    placements.forEach((p, i) => this.#mesh.setMatrixAt(i, p.matrix));
    this.#handles.length = 0;
    this.#handles.push(...placements.map((p) => p.handle));
    this.#mesh.count = placements.length;
    this.#mesh.instanceMatrix.needsUpdate = true;
    // Culling and raycasts test the bounds of all instances first: they moved.
    this.#mesh.boundingSphere = null;
    this.#mesh.boundingBox = null;
  }

  /** Colours one instance (multiplied with the material's colour, which is white). */
  setColor(instance: number, color: number): void {
    this.#mesh.setColorAt(instance, this.#color.setHex(color));
    this.#mesh.instanceColor!.needsUpdate = true;
  }

  /** The colour instance `instance` is drawn with, as 0xrrggbb. */
  colorOf(instance: number): number {
    this.#mesh.getColorAt(instance, this.#color);
    return this.#color.getHex();
  }

  #make(material: Material, capacity: number): InstancedMesh {
    const mesh = new InstancedMesh(this.geometry, material, capacity);
    mesh.count = 0;
    mesh.castShadow = true;
    mesh.receiveShadow = true;
    mesh.userData.surface = this.surface;
    // The pointer editor reads instance `i`'s handle from here (see handleOf).
    mesh.userData.instanceHandles = this.#handles;
    // The colour attribute exists from the start, so the material's program is built with it.
    for (let i = 0; i < capacity; i++) mesh.setColorAt(i, this.#color.setHex(0xffffff));
    return mesh;
  }
}
