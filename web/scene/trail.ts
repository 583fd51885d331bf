/** The trail of the path walked: a line strip with a fixed capacity (oldest points dropped). */
import { BufferAttribute, BufferGeometry, Line, LineBasicMaterial } from 'three';
import { groundToThree } from './ground-plane';

const HEIGHT = 0.03;
/** Skip points closer than this to the previous one, m. */
const MIN_SPACING = 0.05;

export class Trail {
  readonly line: Line;
  #positions: Float32Array;
  #count = 0;
  #lastX = NaN;
  #lastY = NaN;

  constructor(readonly capacity = 4000, color = 0xffd166) {
    this.#positions = new Float32Array(capacity * 3);
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(this.#positions, 3));
    geometry.setDrawRange(0, 0);
    this.line = new Line(geometry, new LineBasicMaterial({ color }));
    this.line.frustumCulled = false;
  }

  get length(): number {
    return this.#count;
  }

  clear(): void {
    this.#count = 0;
    this.#lastX = NaN;
    this.#lastY = NaN;
    this.line.geometry.setDrawRange(0, 0);
  }

  push(x: number, y: number): void {
    if (Math.hypot(x - this.#lastX, y - this.#lastY) < MIN_SPACING) return;
    this.#lastX = x;
    this.#lastY = y;
    if (this.#count === this.capacity) {
      this.#positions.copyWithin(0, 3);
      this.#count--;
    }
    const v = groundToThree(x, y, HEIGHT);
    this.#positions.set([v.x, v.y, v.z], this.#count * 3);
    this.#count++;
    const attribute = this.line.geometry.getAttribute('position') as BufferAttribute;
    attribute.needsUpdate = true;
    this.line.geometry.setDrawRange(0, this.#count);
  }
}
