import { describe, expect, it } from 'vitest';
import { Vector3 } from 'three';
import { groundToThree, headingToYaw, threeToGround } from '../../web/scene/ground-plane';

describe('ground plane <-> three.js', () => {
  it('round-trips points', () => {
    for (const [x, y] of [
      [0, 0],
      [3.5, -2],
      [-7, 11.25],
    ] as const) {
      expect(threeToGround(groundToThree(x, y))).toEqual([x, y]);
    }
  });

  it('keeps counter-clockwise counter-clockwise seen from above', () => {
    // Ground +y is 90 degrees left of ground +x; in three.js (y up) seen from above that is -z.
    const left = groundToThree(0, 1);
    const forward = groundToThree(1, 0);
    const cross = new Vector3().crossVectors(forward, left);
    expect(cross.y).toBeGreaterThan(0);
  });

  it('faces a +z glTF character along the ground heading', () => {
    for (const heading of [0, 45, 90, -120]) {
      const forward = new Vector3(0, 0, 1).applyAxisAngle(new Vector3(0, 1, 0), headingToYaw(heading));
      const [gx, gy] = threeToGround(forward);
      expect(gx).toBeCloseTo(Math.cos((heading * Math.PI) / 180), 9);
      expect(gy).toBeCloseTo(Math.sin((heading * Math.PI) / 180), 9);
    }
  });
});
