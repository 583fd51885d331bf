import { describe, expect, it } from 'vitest';
import { Matrix4, Vector3 } from 'three';
import { Crowd } from '../../web/scene/crowd';
import { threeToGround } from '../../web/scene/ground-plane';

describe('Crowd', () => {
  it('places one instance per agent at its ground position', () => {
    const crowd = new Crowd(3);
    crowd.place([1, 2, 0, -3, 4, 90, 5, 5, 0, 9, 9, 9]); // four given, three fit
    expect(crowd.mesh.count).toBe(3);
    const m = new Matrix4();
    crowd.mesh.getMatrixAt(1, m);
    expect(threeToGround(new Vector3().setFromMatrixPosition(m))).toEqual([-3, 4]);
    crowd.place([]);
    expect(crowd.mesh.count).toBe(0);
    crowd.dispose();
  });
});
