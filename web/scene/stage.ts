/**
 * The three.js stage: renderer, camera, lights, ground, obstacles, goal and agent.
 */
import {
  AmbientLight,
  BoxGeometry,
  CylinderGeometry,
  DirectionalLight,
  GridHelper,
  Group,
  Mesh,
  MeshLambertMaterial,
  PerspectiveCamera,
  PlaneGeometry,
  Scene,
  ConeGeometry,
  WebGLRenderer,
  Color,
} from 'three';
import type { SceneDoc, ObstacleDoc } from '../share/scene-doc';
import { groundToThree, headingToYaw } from './ground-plane';

const OBSTACLE_HEIGHT = 1.2;

export class Stage {
  readonly renderer: WebGLRenderer;
  readonly camera: PerspectiveCamera;
  readonly scene = new Scene();
  readonly agent: Group;
  readonly goal: Mesh;
  #obstacles = new Group();

  constructor(container: HTMLElement) {
    this.renderer = new WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 1.5));
    container.appendChild(this.renderer.domElement);
    this.camera = new PerspectiveCamera(50, 1, 0.1, 500);
    this.camera.position.set(6, 14, 14);
    this.camera.lookAt(6, 0, -2);

    this.scene.background = new Color(0x1b1f27);
    this.scene.add(new AmbientLight(0xffffff, 0.6));
    const sun = new DirectionalLight(0xffffff, 1.6);
    sun.position.set(5, 12, 4);
    this.scene.add(sun);

    const ground = new Mesh(new PlaneGeometry(60, 60), new MeshLambertMaterial({ color: 0x3a4150 }));
    ground.rotation.x = -Math.PI / 2;
    this.scene.add(ground);
    const grid = new GridHelper(60, 60, 0x5a6478, 0x485060);
    grid.position.y = 0.002;
    this.scene.add(grid);
    this.scene.add(this.#obstacles);

    this.goal = new Mesh(new CylinderGeometry(0.3, 0.3, 0.05, 32), new MeshLambertMaterial({ color: 0x3ddc84 }));
    this.scene.add(this.goal);

    this.agent = new Group();
    const body = new Mesh(new ConeGeometry(0.3, 1.7, 16), new MeshLambertMaterial({ color: 0x4fb3ff }));
    body.position.y = 0.85;
    const nose = new Mesh(new BoxGeometry(0.1, 0.1, 0.4), new MeshLambertMaterial({ color: 0xffffff }));
    nose.position.set(0, 1.3, 0.3);
    this.agent.add(body, nose);
    this.scene.add(this.agent);
    this.resize(container.clientWidth, container.clientHeight);
  }

  showScene(doc: SceneDoc): void {
    this.#obstacles.clear();
    for (const o of doc.obstacles ?? []) this.#obstacles.add(obstacleMesh(o));
    groundToThree(doc.goal[0], doc.goal[1], 0.025, this.goal.position);
  }

  placeAgent(x: number, y: number, headingDeg: number): void {
    groundToThree(x, y, 0, this.agent.position);
    this.agent.rotation.y = headingToYaw(headingDeg);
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
}

function obstacleMesh(o: ObstacleDoc): Mesh {
  const material = new MeshLambertMaterial({ color: 0xc98b4f });
  if (o.shape === 'cylinder') {
    const mesh = new Mesh(new CylinderGeometry(o.radius, o.radius, OBSTACLE_HEIGHT, 32), material);
    groundToThree(o.center[0], o.center[1], OBSTACLE_HEIGHT / 2, mesh.position);
    return mesh;
  }
  const mesh = new Mesh(new BoxGeometry(o.size[0], OBSTACLE_HEIGHT, o.size[1]), material);
  groundToThree(o.center[0], o.center[1], OBSTACLE_HEIGHT / 2, mesh.position);
  mesh.rotation.y = ((o.rotation_deg ?? 0) * Math.PI) / 180;
  return mesh;
}
