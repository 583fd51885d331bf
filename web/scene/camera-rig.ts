/**
 * The camera: orbit with the mouse or touch (three's OrbitControls), and a follow mode that
 * carries the orbit target (and the camera with it) along with the character, so orbiting still
 * works while following.
 */
import { type PerspectiveCamera, Vector3 } from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

/** From the target towards the camera: about 45 degrees up, from the side of ground -y. */
const VIEW_DIRECTION = new Vector3(0, 1.1, 1.15).normalize();

export class CameraRig {
  readonly controls: OrbitControls;
  following = false;
  #shift = new Vector3();

  constructor(
    readonly camera: PerspectiveCamera,
    element: HTMLElement,
  ) {
    this.controls = new OrbitControls(camera, element);
    this.controls.enableDamping = true;
    this.controls.maxPolarAngle = Math.PI * 0.48; // stay above the ground
    this.controls.minDistance = 2;
    this.controls.maxDistance = 120;
  }

  /** Frames a ground rectangle (three.js coordinates: centre and radius). */
  frame(center: Vector3, radius: number): void {
    const r = Math.max(radius, 3) + 1; // a metre of margin around the markers
    // The distance at which a sphere of radius r fills the narrower of the two fields of view.
    const vertical = (this.camera.fov * Math.PI) / 180;
    const horizontal = 2 * Math.atan(Math.tan(vertical / 2) * this.camera.aspect);
    const distance = r / Math.sin(Math.min(vertical, horizontal) / 2);
    this.controls.target.copy(center);
    this.camera.position.copy(center).addScaledVector(VIEW_DIRECTION, distance);
    this.controls.update();
  }

  toggleFollow(): boolean {
    this.following = !this.following;
    return this.following;
  }

  /** Per frame: follows `agentPosition` when following, then applies damping. */
  update(agentPosition: Vector3): void {
    if (this.following) {
      this.#shift.copy(agentPosition).sub(this.controls.target);
      this.#shift.y = 0;
      this.controls.target.add(this.#shift);
      this.camera.position.add(this.#shift);
    }
    this.controls.update();
  }
}
