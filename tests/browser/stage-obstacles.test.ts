/**
 * The stage's obstacles in a real WebGL context: boxes and cylinders are instances of one mesh per
 * shape (polygons stay meshes), and everything that worked with a mesh per obstacle still does:
 * picking names the document's obstacle, the selected one is drawn in the selection colour, the
 * bounds (selection box, overlay, drag offset) are the one obstacle's, the quality switch keeps
 * the colours, and a scene with more obstacles than room grows the mesh.
 */
import { afterEach, beforeEach, describe, expect, it } from 'vitest';
import { Box3Helper, InstancedMesh, Mesh, MeshLambertMaterial, MeshStandardMaterial, Raycaster, Vector3 } from 'three';
import { Stage } from '../../web/scene/stage';
import { handleOf } from '../../web/scene/pointer-editor';
import { groundToThree } from '../../web/scene/ground-plane';
import { QUALITY_LEVELS } from '../../web/scene/quality';
import { obstacleCenter, type ObstacleDoc, type SceneDoc } from '../../web/share/scene-doc';

const OBSTACLE = 0xc98b4f;
const SELECTED = 0xf2b36b;

const OBSTACLES: ObstacleDoc[] = [
  { shape: 'cylinder', center: [3, 2], radius: 0.5 },
  { shape: 'box', center: [6, -1], size: [1.2, 0.8], rotation_deg: 30 },
  { shape: 'polygon', points: [[-6, -6], [-4, -6], [-5, -4]] },
  { shape: 'box', center: [-4, 2], size: [2, 1.2], rotation_deg: 0 },
  { shape: 'cylinder', center: [-2, -3], radius: 0.3 },
];

const scene = (obstacles: ObstacleDoc[]): SceneDoc => ({ version: 1, agent: { position: [0, 0] }, goal: [10, 0], obstacles });

let container: HTMLDivElement;
let stage: Stage;

beforeEach(() => {
  container = document.createElement('div');
  container.style.width = '320px';
  container.style.height = '240px';
  document.body.appendChild(container);
  stage = new Stage(container);
});

afterEach(() => {
  stage.renderer.dispose();
  container.remove();
});

/** What a ray straight down onto ground point `at` picks. */
function pickAt(at: readonly [number, number]): ReturnType<typeof handleOf> {
  const ray = new Raycaster(groundToThree(at[0], at[1], 10), new Vector3(0, -1, 0));
  stage.scene.updateMatrixWorld();
  const hits = ray.intersectObjects(stage.pickables(), true);
  return hits[0] && handleOf(hits[0].object, hits[0].instanceId);
}

/** The colour of the canvas pixel right below a camera looking straight down at ground point `at`. */
function pixelAbove(at: readonly [number, number]): [number, number, number] {
  const eye = groundToThree(at[0], at[1], 12);
  stage.camera.position.copy(eye);
  stage.camera.up.set(0, 0, -1);
  stage.camera.lookAt(groundToThree(at[0], at[1], 0));
  stage.render();
  const gl = stage.renderer.getContext();
  const pixel = new Uint8Array(4);
  gl.readPixels(Math.floor(gl.drawingBufferWidth / 2), Math.floor(gl.drawingBufferHeight / 2), 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
  return [pixel[0]!, pixel[1]!, pixel[2]!];
}

describe('the stage draws boxes and cylinders as instances', () => {
  it('has one instanced mesh per shape and a mesh per polygon', () => {
    stage.showScene(scene(OBSTACLES));
    const pickables = stage.pickables();
    const instanced = pickables.filter((o): o is InstancedMesh => o instanceof InstancedMesh);
    expect(instanced.map((m) => m.count).sort()).toEqual([2, 2]);
    expect(pickables.filter((o) => o instanceof Mesh && !(o instanceof InstancedMesh))).toHaveLength(1);
  });

  it('picks the document obstacle under the pointer, for every shape', () => {
    stage.showScene(scene(OBSTACLES));
    OBSTACLES.forEach((o, index) => expect(pickAt(obstacleCenter(o))).toEqual({ kind: 'obstacle', index }));
    expect(pickAt([0, 5])).toBeUndefined();
  });

  it('follows a moved obstacle: the instance moves, picking and bounds with it', () => {
    stage.showScene(scene(OBSTACLES));
    const moved = OBSTACLES.map((o, i) => (i === 1 ? { ...o, center: [1, 5] as [number, number] } : o));
    stage.showScene(scene(moved));
    expect(pickAt([6, -1])).toBeUndefined();
    expect(pickAt([1, 5])).toEqual({ kind: 'obstacle', index: 1 });
    const box = stage.obstacleBounds(1)!;
    const center = box.getCenter(new Vector3());
    expect([center.x, center.z]).toEqual([expect.closeTo(1, 6), expect.closeTo(-5, 6)]);
    // The box turned by 30 degrees: its bounds on the ground are 1.2 cos 30 + 0.8 sin 30 wide.
    expect(box.max.x - box.min.x).toBeCloseTo(1.2 * Math.cos(Math.PI / 6) + 0.8 * Math.sin(Math.PI / 6), 5);
    expect(box.max.y).toBeCloseTo(1.2, 6);
  });

  it('outlines each obstacle alone in the bounding-box overlay and the selection box', () => {
    stage.showScene(scene(OBSTACLES));
    stage.setBoundingBoxesVisible(true);
    stage.select(3);
    const helpers: Box3Helper[] = [];
    stage.scene.traverseVisible((o) => {
      if (o instanceof Box3Helper) helpers.push(o);
    });
    const key = (b: Box3Helper['box']): string => [b.min.x, b.min.z, b.max.x, b.max.z].map((v) => v.toFixed(3)).join(' ');
    const outlined = helpers.map((h) => key(h.box));
    // Five overlay boxes and the selection box (a little larger than obstacle 3's).
    expect(outlined).toHaveLength(OBSTACLES.length + 1);
    OBSTACLES.forEach((_, i) => expect(outlined).toContain(key(stage.obstacleBounds(i)!)));
    expect(outlined).toContain(key(stage.obstacleBounds(3)!.expandByScalar(0.05)));
  });

  it('draws the selected obstacle in the selection colour, and only that one', () => {
    stage.showScene(scene(OBSTACLES));
    stage.select(3);
    expect(OBSTACLES.map((_, i) => stage.obstacleColor(i))).toEqual([OBSTACLE, OBSTACLE, OBSTACLE, SELECTED, OBSTACLE]);
    stage.select(2);
    expect(OBSTACLES.map((_, i) => stage.obstacleColor(i))).toEqual([OBSTACLE, OBSTACLE, SELECTED, OBSTACLE, OBSTACLE]);
    stage.select(undefined);
    expect(OBSTACLES.map((_, i) => stage.obstacleColor(i))).toEqual(OBSTACLES.map(() => OBSTACLE));
  });

  it('shows the selection colour on screen, with either material', () => {
    stage.showScene(scene(OBSTACLES));
    for (const level of [QUALITY_LEVELS[2]!, QUALITY_LEVELS[0]!]) {
      stage.applyQuality(level);
      stage.select(undefined);
      const plain = pixelAbove([-4, 2]);
      stage.select(3);
      const selected = pixelAbove([-4, 2]);
      // Seen from above the top face is lit the same way: the selected one is lighter in every channel.
      expect(selected[0] + selected[1] + selected[2]).toBeGreaterThan(plain[0] + plain[1] + plain[2] + 30);
      expect(plain[0]).toBeGreaterThan(plain[2]); // still the obstacles' orange, not the ground
    }
  });

  it('keeps the selection colour when the quality level swaps the material', () => {
    stage.showScene(scene(OBSTACLES));
    stage.select(1);
    stage.applyQuality(QUALITY_LEVELS[0]!);
    const instanced = stage.pickables().filter((o): o is InstancedMesh => o instanceof InstancedMesh);
    expect(instanced.every((m) => m.material instanceof MeshStandardMaterial)).toBe(true);
    expect(stage.obstacleColor(1)).toBe(SELECTED);
    stage.applyQuality(QUALITY_LEVELS[2]!);
    expect(instanced.every((m) => m.material instanceof MeshLambertMaterial)).toBe(true);
    expect([stage.obstacleColor(0), stage.obstacleColor(1)]).toEqual([OBSTACLE, SELECTED]);
  });

  it('grows past its first room: 40 boxes are all drawn and pickable', () => {
    const many: ObstacleDoc[] = Array.from({ length: 40 }, (_, i) => ({ shape: 'box', center: [(i % 8) * 3 - 12, Math.floor(i / 8) * 3 - 6], size: [1, 1] }));
    stage.showScene(scene(OBSTACLES));
    stage.showScene(scene(many));
    const boxes = stage.pickables().filter((o): o is InstancedMesh => o instanceof InstancedMesh);
    expect(boxes.map((m) => m.count)).toEqual([40]);
    expect(stage.scene.getObjectById(boxes[0]!.id)).toBe(boxes[0]);
    many.forEach((o, index) => expect(pickAt(obstacleCenter(o))).toEqual({ kind: 'obstacle', index }));
    stage.select(39);
    expect(stage.obstacleColor(39)).toBe(SELECTED);
    stage.render();
  });
});
