/**
 * The three.js stage: renderer, camera, lights, ground with its grid, obstacles, goal and start
 * markers, the agent's figure, the trail and the overlays. It shows a scene document; it never
 * decides anything about the walk (the core does).
 */
import {
  Box3,
  Box3Helper,
  BoxGeometry,
  BufferGeometry,
  Color,
  ConeGeometry,
  CylinderGeometry,
  DirectionalLight,
  ExtrudeGeometry,
  BufferAttribute,
  LineBasicMaterial,
  LineSegments,
  Group,
  HemisphereLight,
  type InstancedMesh,
  type Material,
  Mesh,
  MeshBasicMaterial,
  MeshLambertMaterial,
  MeshStandardMaterial,
  type Object3D,
  PCFShadowMap,
  PerspectiveCamera,
  PlaneGeometry,
  Scene,
  Shape,
  TorusGeometry,
  Vector2,
  Vector3,
  WebGLRenderer,
} from 'three';
import type { ObstacleDoc, SceneDoc } from '../share/scene-doc';
import type { Handle } from '../scene-doc/scene-edits';
import { groundToThree, headingToYaw } from './ground-plane';
import { Trail } from './trail';
import type { QualityLevel } from './quality';
import { boundsOf, type InstancePlacement, ObstacleInstances, obstacleMatrix } from './obstacle-instances';

export const OBSTACLE_HEIGHT = 1.2;
/** `tinted` is white, for instanced obstacles whose colour is per instance. */
type Surface = 'ground' | 'obstacle' | 'selected' | 'tinted' | 'goal' | 'start' | 'agent';
const OBSTACLE_COLOR = 0xc98b4f;
const SELECTED_COLOR = 0xf2b36b;
const GROUND_SIZE = 80;
/** What draws one obstacle of the document: a polygon's own mesh, or an instance of its shape's mesh. */
type DrawnObstacle = { mesh: Mesh } | { instances: ObstacleInstances; instance: number };

/** A pair of materials per surface, so the quality level can swap PBR for Lambert in place. */
class SurfaceMaterial {
  readonly standard: MeshStandardMaterial;
  readonly lambert: MeshLambertMaterial;
  constructor(color: number, roughness = 0.8, emissive = 0x000000, pushBack = false) {
    // The ground is pushed back in depth so the grid lines on it never fight with it.
    const offset = pushBack ? { polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 4 } : {};
    this.standard = new MeshStandardMaterial({ color, roughness, metalness: 0.05, emissive, ...offset });
    this.lambert = new MeshLambertMaterial({ color, emissive, ...offset });
  }
  pick(kind: QualityLevel['material']): Material {
    return kind === 'standard' ? this.standard : this.lambert;
  }
}

export class Stage {
  readonly renderer: WebGLRenderer;
  readonly camera: PerspectiveCamera;
  readonly scene = new Scene();
  readonly ground: Mesh;
  /** Where the figure stands; the point agent's cone or the character hangs below it. */
  readonly agentRoot = new Group();
  readonly trail = new Trail();
  readonly goal = new Group();
  readonly start = new Group();
  #pointFigure: Group;
  /** Polygon obstacles, one mesh each (each has a geometry of its own). */
  #obstacles = new Group();
  /** Boxes and cylinders: one instanced mesh per shape, unit-sized. */
  #boxes: ObstacleInstances;
  #cylinders: ObstacleInstances;
  /** What draws obstacle `i` of the document: a polygon's mesh or an instance. */
  #drawn: DrawnObstacle[] = [];
  #boundingBoxes = new Group();
  #selection: Box3Helper;
  #sun: DirectionalLight;
  #materials: Record<Surface, SurfaceMaterial> = {
    ground: new SurfaceMaterial(0x3a4150, 0.95, 0x000000, true),
    obstacle: new SurfaceMaterial(OBSTACLE_COLOR, 0.7),
    selected: new SurfaceMaterial(SELECTED_COLOR, 0.6, 0x331a00),
    // Its own material: one shared with plain meshes would be rebuilt for each kind in turn.
    tinted: new SurfaceMaterial(0xffffff, 0.7),
    goal: new SurfaceMaterial(0x3ddc84, 0.5, 0x0b3d20),
    start: new SurfaceMaterial(0x8fa3c0, 0.6),
    agent: new SurfaceMaterial(0x4fb3ff, 0.6),
  };
  #quality: QualityLevel['material'] = 'lambert';
  #selected: number | undefined;
  showBoundingBoxes = false;

  constructor(container: HTMLElement) {
    this.renderer = new WebGLRenderer({ antialias: false, preserveDrawingBuffer: true, powerPreference: 'high-performance' });
    // three 0.187 removed PCFSoftShadowMap (it warned and used PCFShadowMap): say what is drawn.
    this.renderer.shadowMap.type = PCFShadowMap;
    container.appendChild(this.renderer.domElement);
    this.camera = new PerspectiveCamera(50, 1, 0.1, 500);
    this.camera.position.set(2, 16, 16);

    this.scene.background = new Color(0x1b1f27);
    this.scene.add(new HemisphereLight(0xdde8ff, 0x30281e, 1.6));
    this.#sun = new DirectionalLight(0xffffff, 2.2);
    this.#sun.position.set(6, 14, 5);
    this.#sun.shadow.mapSize.set(1024, 1024);
    const cam = this.#sun.shadow.camera;
    cam.left = cam.bottom = -16;
    cam.right = cam.top = 16;
    cam.near = 1;
    cam.far = 50;
    this.scene.add(this.#sun, this.#sun.target);

    this.ground = new Mesh(new PlaneGeometry(GROUND_SIZE, GROUND_SIZE), this.#materials.ground.lambert);
    this.ground.rotation.x = -Math.PI / 2;
    this.ground.receiveShadow = true;
    this.ground.userData.surface = 'ground';
    this.scene.add(this.ground);
    // The scale: fine lines every metre, strong ones every 5 m (the legend says so).
    const fine = groundGrid(GROUND_SIZE, 1, 0x4a5366);
    fine.position.y = 0.005;
    const coarse = groundGrid(GROUND_SIZE, 5, 0x7d8ba3);
    coarse.position.y = 0.01;
    this.#boxes = this.#instances(new BoxGeometry(1, OBSTACLE_HEIGHT, 1));
    this.#cylinders = this.#instances(new CylinderGeometry(1, 1, OBSTACLE_HEIGHT, 32));
    this.#obstacles.add(this.#boxes.mesh, this.#cylinders.mesh);
    this.scene.add(fine, coarse, this.#obstacles, this.#boundingBoxes, this.trail.line);

    const ring = this.#mesh(new TorusGeometry(0.35, 0.06, 8, 32), 'goal');
    ring.rotation.x = Math.PI / 2;
    ring.position.y = 0.06;
    const pole = this.#mesh(new CylinderGeometry(0.04, 0.04, 1.4, 8), 'goal');
    pole.position.y = 0.7;
    const flag = this.#mesh(new BoxGeometry(0.4, 0.25, 0.02), 'goal');
    flag.position.set(0.2, 1.25, 0);
    this.goal.add(ring, pole, flag, pickDisk(0.6));
    this.goal.userData.handle = { kind: 'goal' } satisfies Handle;

    const pad = this.#mesh(new CylinderGeometry(0.4, 0.4, 0.03, 24), 'start');
    pad.position.y = 0.015;
    const arrow = this.#mesh(new ConeGeometry(0.15, 0.35, 12), 'start');
    arrow.rotation.x = Math.PI / 2;
    arrow.position.set(0, 0.06, 0.45);
    this.start.add(pad, arrow, pickDisk(0.6));
    this.start.userData.handle = { kind: 'start' } satisfies Handle;

    this.#pointFigure = new Group();
    const body = this.#mesh(new ConeGeometry(0.3, 1.7, 16), 'agent');
    body.position.y = 0.85;
    const nose = this.#mesh(new BoxGeometry(0.1, 0.1, 0.4), 'agent');
    nose.position.set(0, 1.3, 0.3);
    this.#pointFigure.add(body, nose);
    this.agentRoot.add(this.#pointFigure);
    this.scene.add(this.goal, this.start, this.agentRoot);

    this.#selection = new Box3Helper(new Box3(), 0xffe08a);
    this.#selection.visible = false;
    this.scene.add(this.#selection);
    this.resize(container.clientWidth, container.clientHeight);
  }

  #instances(geometry: BufferGeometry): ObstacleInstances {
    const replace = (old: InstancedMesh, next: InstancedMesh): void => {
      this.#obstacles.remove(old);
      this.#obstacles.add(next);
    };
    return new ObstacleInstances(geometry, this.#materials.tinted.pick(this.#quality), 'tinted', replace);
  }

  #mesh(geometry: BufferGeometry, surface: Surface): Mesh {
    const mesh = new Mesh(geometry, this.#materials[surface].pick(this.#quality));
    mesh.castShadow = true;
    mesh.receiveShadow = true;
    mesh.userData.surface = surface;
    return mesh;
  }

  /** Replaces the point agent's cone with a character (or puts the cone back). */
  setFigure(figure: Object3D | undefined): void {
    this.agentRoot.clear();
    this.agentRoot.add(figure ?? this.#pointFigure);
  }

  showScene(doc: SceneDoc): void {
    for (const drawn of this.#drawn) {
      if ('mesh' in drawn) {
        drawn.mesh.geometry.dispose();
        this.#obstacles.remove(drawn.mesh);
      }
    }
    const boxes: InstancePlacement[] = [];
    const cylinders: InstancePlacement[] = [];
    this.#drawn = (doc.obstacles ?? []).map((o, index) => {
      const handle = { kind: 'obstacle', index } satisfies Handle;
      if (o.shape === 'polygon') {
        const mesh = this.#polygonMesh(o);
        mesh.userData.handle = handle;
        this.#obstacles.add(mesh);
        return { mesh };
      }
      const [instances, list] = o.shape === 'box' ? [this.#boxes, boxes] : [this.#cylinders, cylinders];
      list.push({ matrix: obstacleMatrix(o, OBSTACLE_HEIGHT), handle });
      return { instances, instance: list.length - 1 };
    });
    this.#boxes.show(boxes);
    this.#cylinders.show(cylinders);
    groundToThree(doc.goal[0], doc.goal[1], 0, this.goal.position);
    groundToThree(doc.agent.position[0], doc.agent.position[1], 0, this.start.position);
    this.start.rotation.y = headingToYaw(doc.agent.heading_deg ?? 0);
    this.select(this.#selected !== undefined && this.#selected < this.#drawn.length ? this.#selected : undefined);
    this.#updateBoundingBoxes();
  }

  /** Marks one obstacle as selected (or none). */
  select(index: number | undefined): void {
    this.#selected = index;
    this.#drawn.forEach((drawn, i) => {
      const surface = i === index ? 'selected' : 'obstacle';
      if ('mesh' in drawn) drawn.mesh.material = this.#materials[surface].pick(this.#quality);
      else drawn.instances.setColor(drawn.instance, i === index ? SELECTED_COLOR : OBSTACLE_COLOR);
    });
    const drawn = index === undefined ? undefined : this.#drawn[index];
    this.#selection.visible = drawn !== undefined;
    if (drawn) this.#boundsOf(drawn, this.#selection.box).expandByScalar(0.05);
  }

  #boundsOf(drawn: DrawnObstacle, target = new Box3()): Box3 {
    return 'mesh' in drawn ? boundsOf(drawn.mesh, undefined, target) : boundsOf(drawn.instances.mesh, drawn.instance, target);
  }

  /** The colour obstacle `index` is drawn with (material times instance colour), as 0xrrggbb. */
  obstacleColor(index: number): number | undefined {
    const drawn = this.#drawn[index];
    if (!drawn) return undefined;
    if ('mesh' in drawn) return (drawn.mesh.material as MeshLambertMaterial | MeshStandardMaterial).color.getHex();
    const tint = (drawn.instances.mesh.material as MeshLambertMaterial | MeshStandardMaterial).color;
    return new Color(drawn.instances.colorOf(drawn.instance)).multiply(tint).getHex();
  }

  /** World bounds of obstacle `index` as drawn (for tests and the console). */
  obstacleBounds(index: number): Box3 | undefined {
    const drawn = this.#drawn[index];
    return drawn && this.#boundsOf(drawn);
  }

  get selected(): number | undefined {
    return this.#selected;
  }

  #updateBoundingBoxes(): void {
    this.#boundingBoxes.clear();
    this.#boundingBoxes.visible = this.showBoundingBoxes;
    if (!this.showBoundingBoxes) return;
    for (const drawn of this.#drawn) this.#boundingBoxes.add(new Box3Helper(this.#boundsOf(drawn), 0x9ad0ff));
  }

  setBoundingBoxesVisible(visible: boolean): void {
    this.showBoundingBoxes = visible;
    this.#updateBoundingBoxes();
  }

  /**
   * The objects a pointer may pick, each carrying `userData.handle` on itself or an ancestor, or
   * (instanced obstacles) `userData.instanceHandles`.
   */
  pickables(): Object3D[] {
    return [this.goal, this.start, ...this.#obstacles.children.filter((o) => (o as InstancedMesh).count !== 0)];
  }

  placeAgent(x: number, y: number, headingDeg: number): void {
    groundToThree(x, y, 0, this.agentRoot.position);
    this.agentRoot.rotation.y = headingToYaw(headingDeg);
    // The shadow camera follows the character so its small map stays sharp where it matters.
    this.#sun.target.position.copy(this.agentRoot.position);
    this.#sun.position.copy(this.agentRoot.position).add(SUN_OFFSET);
  }

  applyQuality(level: QualityLevel): void {
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, level.pixelRatio));
    this.renderer.shadowMap.enabled = level.shadows;
    this.#sun.castShadow = level.shadows;
    if (level.material !== this.#quality) {
      this.#quality = level.material;
      this.scene.traverse((o) => {
        const surface = o.userData.surface as Surface | undefined;
        if (surface && o instanceof Mesh) o.material = this.#materials[surface].pick(level.material);
      });
      this.select(this.#selected);
    }
    // Materials compiled without shadows must be rebuilt for them, and the other way round.
    this.scene.traverse((o) => {
      if (o instanceof Mesh) (o.material as Material).needsUpdate = true;
    });
    const canvas = this.renderer.domElement;
    this.resize(canvas.clientWidth, canvas.clientHeight);
  }

  resize(width: number, height: number): void {
    const w = Math.max(1, width);
    const h = Math.max(1, height);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  render(): void {
    this.renderer.render(this.scene, this.camera);
  }

  #polygonMesh(o: Extract<ObstacleDoc, { shape: 'polygon' }>): Mesh {
    // Extruded along +z in shape space (x, y = ground x, y), then stood up: rotating -90 deg
    // about x maps shape (x, y, z) to three (x, z, -y), which is groundToThree with height z.
    const shape = new Shape(o.points.map(([x, y]) => new Vector2(x, y)));
    const mesh = this.#mesh(new ExtrudeGeometry(shape, { depth: OBSTACLE_HEIGHT, bevelEnabled: false }), 'obstacle');
    mesh.rotation.x = -Math.PI / 2;
    return mesh;
  }
}

const SUN_OFFSET = new Vector3(6, 14, 5);

/**
 * A square grid of lines every `step` metres, each line cut into short pieces: software WebGL
 * (SwiftShader) was seen to drop whole lines that pass behind the camera, which made every line
 * running away from the viewer vanish with three's GridHelper.
 */
function groundGrid(size: number, step: number, color: number): LineSegments {
  const half = size / 2;
  const piece = 2;
  const positions: number[] = [];
  for (let k = -half; k <= half + 1e-9; k += step) {
    for (let t = -half; t < half - 1e-9; t += piece) {
      positions.push(t, 0, k, t + piece, 0, k); // along x
      positions.push(k, 0, t, k, 0, t + piece); // along z
    }
  }
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(new Float32Array(positions), 3));
  return new LineSegments(geometry, new LineBasicMaterial({ color }));
}

/** An invisible disk that makes a thin marker easy to grab (it is drawn, fully transparent, so rays hit it). */
function pickDisk(radius: number): Mesh {
  const disk = new Mesh(new CylinderGeometry(radius, radius, 0.1, 16), new MeshBasicMaterial({ transparent: true, opacity: 0, depthWrite: false }));
  disk.position.y = 0.05;
  return disk;
}
