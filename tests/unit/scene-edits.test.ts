import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import {
  addObstacle,
  deleteObstacle,
  makeObstacle,
  moveHandle,
  resizeObstacle,
  rotateObstacle,
  setObstacleShape,
  sizeClassOf,
} from '../../web/scene-doc/scene-edits';
import { BOX_SIZES, CYLINDER_RADII } from '../../web/scene-doc/obstacle-sizes';
import { DEFAULT_SCENE, obstacleCenter, type SceneDoc } from '../../web/share/scene-doc';

const scene = (): SceneDoc => JSON.parse(JSON.stringify(DEFAULT_SCENE)) as SceneDoc;

describe('scene edits', () => {
  it('move the goal, the start and obstacles without touching the original', () => {
    const doc = scene();
    const before = JSON.stringify(doc);
    expect(moveHandle(doc, { kind: 'goal' }, [1.23456, -2]).goal).toEqual([1.235, -2]);
    expect(moveHandle(doc, { kind: 'start' }, [3, 4]).agent.position).toEqual([3, 4]);
    const moved = moveHandle(doc, { kind: 'obstacle', index: 1 }, [0, 0]);
    expect(obstacleCenter(moved.obstacles![1]!)).toEqual([0, 0]);
    expect(moveHandle(doc, { kind: 'obstacle', index: 9 }, [0, 0])).toBe(doc);
    expect(JSON.stringify(doc)).toBe(before);
  });

  it('moves a crowd agent goal and nothing else', () => {
    const doc: SceneDoc = { ...scene(), agents: [{ position: [1, 1], goal: [5, 5] }, { position: [2, 2], goal: [6, 6] }] };
    const moved = moveHandle(doc, { kind: 'agent-goal', index: 1 }, [-3.00049, 4]);
    expect(moved.agents).toEqual([{ position: [1, 1], goal: [5, 5] }, { position: [2, 2], goal: [-3, 4] }]);
    expect(moved.goal).toEqual(doc.goal);
    expect(doc.agents![1]!.goal).toEqual([6, 6]);
    expect(moveHandle(doc, { kind: 'agent-goal', index: 2 }, [0, 0])).toBe(doc);
    expect(moveHandle(scene(), { kind: 'agent-goal', index: 0 }, [0, 0]).agents).toBeUndefined();
  });

  it('moves a polygon by its vertex mean, keeping its shape', () => {
    const doc = addObstacle(scene(), { shape: 'polygon', points: [[0, 0], [2, 0], [1, 2]] });
    const moved = moveHandle(doc, { kind: 'obstacle', index: 2 }, [11, 10]);
    const p = moved.obstacles![2]!;
    expect(p.shape === 'polygon' && p.points).toEqual([[10, 9.333], [12, 9.333], [11, 11.333]]);
  });

  it('adds obstacles in the generator sizes and deletes them', () => {
    const doc = addObstacle(scene(), makeObstacle('box', 'large', [1, 1], 30));
    expect(doc.obstacles).toHaveLength(3);
    expect(doc.obstacles![2]).toEqual({ shape: 'box', center: [1, 1], size: BOX_SIZES.large, rotation_deg: 30 });
    expect(sizeClassOf(makeObstacle('cylinder', 'small', [0, 0]))).toBe('small');
    expect(deleteObstacle(doc, 0).obstacles!.map((o) => o.shape)).toEqual(['box', 'box']);
  });

  it('rotates boxes within [0, 360) and leaves cylinders alone', () => {
    const doc = scene();
    expect(rotateObstacle(doc, 1, -50).obstacles![1]).toMatchObject({ rotation_deg: 345 });
    expect(rotateObstacle(doc, 0, 15)).toBe(doc);
    fc.assert(
      fc.property(fc.double({ min: -1e4, max: 1e4, noNaN: true }), (d) => {
        const r = (rotateObstacle(doc, 1, d).obstacles![1] as { rotation_deg: number }).rotation_deg;
        expect(r).toBeGreaterThanOrEqual(0);
        expect(r).toBeLessThanOrEqual(360);
      }),
    );
  });

  it('resizes and reshapes by size class', () => {
    const doc = scene();
    expect(resizeObstacle(doc, 0, 'large').obstacles![0]).toMatchObject({ radius: CYLINDER_RADII.large });
    expect(resizeObstacle(doc, 1, 'small').obstacles![1]).toMatchObject({ size: BOX_SIZES.small });
    const asBox = setObstacleShape(resizeObstacle(doc, 0, 'small'), 0, 'box');
    expect(asBox.obstacles![0]).toEqual({ shape: 'box', center: (doc.obstacles![0] as { center: [number, number] }).center, size: BOX_SIZES.small, rotation_deg: 0 });
  });
});
