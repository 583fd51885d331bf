/**
 * The one place where ground-plane coordinates `[x, y]` (files, core) meet three.js, which is
 * y-up: ground x -> three x, ground y -> three -z, so that counter-clockwise seen from above
 * (positive angles, to the left) stays counter-clockwise on screen.
 */
import { Vector3 } from 'three';

export function groundToThree(x: number, y: number, height = 0, out = new Vector3()): Vector3 {
  return out.set(x, height, -y);
}

export function threeToGround(v: Vector3): [number, number] {
  return [v.x, -v.z];
}

/** A heading in the ground plane (degrees, 0 = +x, positive left) as a three.js yaw (radians about +y). */
export function headingToYaw(headingDeg: number): number {
  // glTF characters face +z; ground heading 0 faces three +x, which is +z rotated by +90 deg about y.
  return ((headingDeg + 90) * Math.PI) / 180;
}
