/**
 * Dragging with the mouse or a finger (pointer events): pick the goal, the start or an obstacle
 * with a raycast, then follow the pointer on the ground plane. While a drag is on, the orbit
 * controls are off; a press on nothing leaves the orbit controls to it.
 */
import { type Camera, type Object3D, Plane, Raycaster, Vector2, Vector3 } from 'three';
import type { Point } from '../share/scene-doc';
import type { Handle } from '../scene-doc/scene-edits';
import { threeToGround } from './ground-plane';
import { boundsOf } from './obstacle-instances';

export interface PointerEditorEvents {
  /**
   * The pointer pressed on a handle, or on none (`undefined`: then the press may pick an agent
   * at the client point, and the orbit controls get it too).
   */
  onPick(handle: Handle | undefined, clientX: number, clientY: number): void;
  /** The handle moves to a ground point (called as the pointer moves). */
  onDrag(handle: Handle, to: Point): void;
  /** The drag ended. */
  onDrop(handle: Handle): void;
}

const GROUND = new Plane(new Vector3(0, 1, 0), 0);

/**
 * The handle a ray hit: the nearest object (or ancestor) carrying `userData.handle`; for an
 * instanced mesh of markers, `userData.instanceHandle` names the kind and the instance is the index;
 * for instanced obstacles, `userData.instanceHandles` holds each instance's handle.
 */
export function handleOf(object: Object3D | null, instanceId?: number): Handle | undefined {
  if (object?.userData.instanceHandle === 'agent-goal' && instanceId !== undefined) return { kind: 'agent-goal', index: instanceId };
  const handles = object?.userData.instanceHandles as readonly Handle[] | undefined;
  if (handles && instanceId !== undefined) return handles[instanceId];
  for (let o: Object3D | null = object; o; o = o.parent) {
    if (o.userData.handle) return o.userData.handle as Handle;
  }
  return undefined;
}

export class PointerEditor {
  #raycaster = new Raycaster();
  #ndc = new Vector2();
  #hit = new Vector3();
  #drag: { handle: Handle; pointerId: number; offset: Point } | undefined;

  constructor(
    readonly element: HTMLElement,
    readonly camera: Camera,
    readonly pickables: () => Object3D[],
    readonly events: PointerEditorEvents,
    /** Turns the orbit controls on or off. */
    readonly setOrbitEnabled: (enabled: boolean) => void,
  ) {
    // Capture phase, so this runs before OrbitControls' own listener on the same element.
    element.addEventListener('pointerdown', this.#down, { capture: true });
    element.addEventListener('pointermove', this.#move);
    element.addEventListener('pointerup', this.#up);
    element.addEventListener('pointercancel', this.#up);
  }

  get dragging(): boolean {
    return this.#drag !== undefined;
  }

  /** The ground point under client coordinates, or undefined (pointing at the sky). */
  groundPoint(clientX: number, clientY: number): Point | undefined {
    this.#aim(clientX, clientY);
    return this.#raycaster.ray.intersectPlane(GROUND, this.#hit) ? threeToGround(this.#hit) : undefined;
  }

  #aim(clientX: number, clientY: number): void {
    const r = this.element.getBoundingClientRect();
    this.#ndc.set(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    this.#raycaster.setFromCamera(this.#ndc, this.camera);
  }

  #down = (e: PointerEvent): void => {
    if (e.button !== 0 || this.#drag) return;
    this.#aim(e.clientX, e.clientY);
    const hits = this.#raycaster.intersectObjects(this.pickables(), true);
    const handle = hits.length > 0 ? handleOf(hits[0]!.object, hits[0]!.instanceId) : undefined;
    this.events.onPick(handle, e.clientX, e.clientY);
    if (!handle) return;
    const at = this.groundPoint(e.clientX, e.clientY);
    const { object: anchor, instanceId } = hits[0]!;
    let offset: Point = [0, 0];
    // An instanced marker is small: its centre may snap to the pointer.
    if (at && handle.kind !== 'agent-goal') {
      // Keep the grab point under the pointer instead of snapping the centre to it.
      let root: Object3D = anchor;
      while (instanceId === undefined && root.parent && !root.userData.handle) root = root.parent;
      // The box centre, since a polygon's mesh sits at the origin with its vertices in place; of
      // the one instance hit, for an instanced obstacle.
      const [cx, cy] = threeToGround(boundsOf(root, instanceId).getCenter(new Vector3()));
      offset = [cx - at[0], cy - at[1]];
    }
    this.#drag = { handle, pointerId: e.pointerId, offset };
    this.setOrbitEnabled(false);
    this.element.setPointerCapture?.(e.pointerId);
    e.preventDefault();
    e.stopImmediatePropagation();
  };

  #move = (e: PointerEvent): void => {
    if (!this.#drag || e.pointerId !== this.#drag.pointerId) return;
    const at = this.groundPoint(e.clientX, e.clientY);
    if (at) this.events.onDrag(this.#drag.handle, [at[0] + this.#drag.offset[0], at[1] + this.#drag.offset[1]]);
  };

  #up = (e: PointerEvent): void => {
    if (!this.#drag || e.pointerId !== this.#drag.pointerId) return;
    const { handle } = this.#drag;
    this.#drag = undefined;
    this.element.releasePointerCapture?.(e.pointerId);
    this.setOrbitEnabled(true);
    this.events.onDrop(handle);
  };
}
