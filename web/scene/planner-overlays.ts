/**
 * What the planner of agent 0 perceived and decided, drawn over the scene (each a toggle):
 * a ray from the agent to the nearest surface point of every obstacle it perceived, the
 * bounding box of the obstacle it avoids, its command as an arrow (desired heading: the
 * current heading turned by the commanded turn; length: the desired speed, 1 m per m/s), and
 * the point its goal-seeking layer aims at (a line to it: the goal itself with the paper's
 * direct guidance, a point down the navigation field with the default field guidance).
 */
import { ArrowHelper, BufferAttribute, BufferGeometry, Group, LineBasicMaterial, LineSegments, Vector3 } from 'three';
import { groundToThree, headingToYaw } from './ground-plane';

/** Rays drawn at most (a perception within range rarely holds more obstacles). */
const MAX_RAYS = 256;
/** Height above the ground the overlays are drawn at, m (above the grid, below the knees). */
const HEIGHT = 0.25;
/** Height of the perceived obstacle's box, m (the obstacles are 1.2 m tall). */
const BOX_HEIGHT = 1.3;

export interface PerceivedState {
  /** Agent 0 `[x, y, heading_deg]`. */
  agent: readonly [number, number, number];
  /** Nearest surface points `[x, y]` pairs. */
  points: ArrayLike<number>;
  /** `[index, min x, min y, max x, max y]` or empty. */
  avoided: ArrayLike<number>;
  /** `[turn_deg, speed_mps]` or empty (pure-RL gives no command). */
  command: ArrayLike<number>;
  /** `[x, y]` the goal-seeking layer aims at, or empty. */
  aim: ArrayLike<number>;
}

export class PlannerOverlays {
  readonly group = new Group();
  readonly rays: LineSegments;
  readonly box: LineSegments;
  readonly arrow: ArrowHelper;
  readonly aim: LineSegments;
  #aimPositions = new Float32Array(2 * 3);
  #rayPositions = new Float32Array(MAX_RAYS * 6);
  #boxPositions = new Float32Array(24 * 3);
  #a = new Vector3();
  #b = new Vector3();

  constructor() {
    const rays = new BufferGeometry();
    rays.setAttribute('position', new BufferAttribute(this.#rayPositions, 3));
    rays.setDrawRange(0, 0);
    this.rays = new LineSegments(rays, new LineBasicMaterial({ color: 0xff8fa3 }));
    const box = new BufferGeometry();
    box.setAttribute('position', new BufferAttribute(this.#boxPositions, 3));
    box.setDrawRange(0, 0);
    this.box = new LineSegments(box, new LineBasicMaterial({ color: 0xffe08a }));
    this.arrow = new ArrowHelper(new Vector3(1, 0, 0), new Vector3(), 1, 0x7cf2c0, 0.3, 0.18);
    const aim = new BufferGeometry();
    aim.setAttribute('position', new BufferAttribute(this.#aimPositions, 3));
    aim.setDrawRange(0, 0);
    this.aim = new LineSegments(aim, new LineBasicMaterial({ color: 0x9ecbff }));
    for (const o of [this.rays, this.box, this.arrow, this.aim]) o.frustumCulled = false;
    this.group.add(this.rays, this.box, this.arrow, this.aim);
    this.setVisible({ rays: false, box: false, command: false, aim: false });
  }

  setVisible(v: { rays?: boolean; box?: boolean; command?: boolean; aim?: boolean }): void {
    if (v.rays !== undefined) this.rays.visible = v.rays;
    if (v.box !== undefined) this.box.visible = v.box;
    if (v.command !== undefined) this.arrow.visible = v.command;
    if (v.aim !== undefined) this.aim.visible = v.aim;
  }

  get anyVisible(): boolean {
    return this.rays.visible || this.box.visible || this.arrow.visible || this.aim.visible;
  }

  /** How many rays, box edges, arrows and aim lines are drawn now (the end-to-end tests read it). */
  get drawn(): { rays: number; boxEdges: number; arrow: boolean; aim: boolean } {
    return {
      rays: this.rays.visible ? this.rays.geometry.drawRange.count / 2 : 0,
      boxEdges: this.box.visible ? this.box.geometry.drawRange.count / 2 : 0,
      arrow: this.arrow.visible && this.arrow.line.visible,
      aim: this.aim.visible && this.aim.geometry.drawRange.count === 2,
    };
  }

  update(s: PerceivedState): void {
    const [x, y, heading] = s.agent;
    groundToThree(x, y, HEIGHT, this.#a);
    if (this.rays.visible) this.#updateRays(s.points);
    if (this.box.visible) this.#updateBox(s.avoided);
    if (this.aim.visible) this.#updateAim(s.aim);
    if (this.arrow.visible) {
      const speed = s.command[1];
      const turn = s.command[0];
      const show = speed !== undefined && turn !== undefined && Number.isFinite(speed) && Number.isFinite(turn) && speed > 0;
      this.arrow.line.visible = this.arrow.cone.visible = show;
      if (show) {
        const yaw = headingToYaw(heading + turn);
        this.arrow.position.copy(this.#a);
        this.arrow.setDirection(this.#b.set(Math.sin(yaw), 0, Math.cos(yaw)));
        this.arrow.setLength(Math.max(0.4, speed), 0.3, 0.18);
      }
    }
  }

  /** A line from the agent to its aim point at overlay height. */
  #updateAim(aim: ArrayLike<number>): void {
    const g = this.aim.geometry;
    const [x, y] = [aim[0], aim[1]];
    if (x === undefined || y === undefined || !Number.isFinite(x) || !Number.isFinite(y)) {
      g.setDrawRange(0, 0);
      return;
    }
    groundToThree(x, y, HEIGHT, this.#b);
    this.#aimPositions.set([this.#a.x, this.#a.y, this.#a.z, this.#b.x, this.#b.y, this.#b.z]);
    g.setDrawRange(0, 2);
    (g.getAttribute('position') as BufferAttribute).needsUpdate = true;
  }

  #updateRays(points: ArrayLike<number>): void {
    const n = Math.min(MAX_RAYS, Math.floor(points.length / 2));
    const p = this.#rayPositions;
    for (let i = 0; i < n; i++) {
      groundToThree(points[2 * i]!, points[2 * i + 1]!, HEIGHT, this.#b);
      p.set([this.#a.x, this.#a.y, this.#a.z, this.#b.x, this.#b.y, this.#b.z], 6 * i);
    }
    const g = this.rays.geometry;
    g.setDrawRange(0, 2 * n);
    (g.getAttribute('position') as BufferAttribute).needsUpdate = true;
  }

  /** The twelve edges of the avoided obstacle's box (ground AABB, 0 to BOX_HEIGHT). */
  #updateBox(avoided: ArrayLike<number>): void {
    const g = this.box.geometry;
    if (avoided.length < 5) {
      g.setDrawRange(0, 0);
      return;
    }
    const [x0, y0, x1, y1] = [avoided[1]!, avoided[2]!, avoided[3]!, avoided[4]!];
    const corners = [groundToThree(x0, y0), groundToThree(x1, y0), groundToThree(x1, y1), groundToThree(x0, y1)];
    const p = this.#boxPositions;
    let k = 0;
    const edge = (a: Vector3, ah: number, b: Vector3, bh: number): void => {
      p.set([a.x, ah, a.z, b.x, bh, b.z], k);
      k += 6;
    };
    for (let i = 0; i < 4; i++) {
      const a = corners[i]!;
      const b = corners[(i + 1) % 4]!;
      edge(a, 0.02, b, 0.02);
      edge(a, BOX_HEIGHT, b, BOX_HEIGHT);
      edge(a, 0.02, a, BOX_HEIGHT);
    }
    g.setDrawRange(0, 24);
    (g.getAttribute('position') as BufferAttribute).needsUpdate = true;
  }
}
