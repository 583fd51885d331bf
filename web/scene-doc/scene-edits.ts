/**
 * Edits of a scene document, as pure functions returning a new document (the page keeps the
 * current document, rebuilds what it shows from it, and writes it into the share link).
 */
import { cloneScene, obstacleCenter, type ObstacleDoc, type Point, type SceneDoc } from '../share/scene-doc';
import { BOX_SIZES, CYLINDER_RADII, SIZE_CLASSES, type SizeClass } from './obstacle-sizes';

/** What a pointer can pick and drag. */
export type Handle =
  | { kind: 'goal' }
  | { kind: 'start' }
  | { kind: 'obstacle'; index: number }
  /** The goal of `agents[index]` (a crowd agent besides agent 0). */
  | { kind: 'agent-goal'; index: number };

/** Coordinates in documents are rounded to millimetres so links stay short and readable. */
export function roundMm(v: number): number {
  return Math.round(v * 1000) / 1000;
}

function roundPoint(p: Point): Point {
  return [roundMm(p[0]), roundMm(p[1])];
}

export function moveHandle(doc: SceneDoc, handle: Handle, to: Point): SceneDoc {
  const next = cloneScene(doc);
  const at = roundPoint(to);
  if (handle.kind === 'goal') next.goal = at;
  else if (handle.kind === 'start') next.agent.position = at;
  else if (handle.kind === 'agent-goal') {
    const agent = next.agents?.[handle.index];
    if (!agent) return doc;
    agent.goal = at;
  } else {
    const o = next.obstacles?.[handle.index];
    if (!o) return doc;
    if (o.shape === 'polygon') {
      const [cx, cy] = obstacleCenter(o);
      o.points = o.points.map(([x, y]) => roundPoint([x - cx + at[0], y - cy + at[1]]));
    } else o.center = at;
  }
  return next;
}

export function makeObstacle(shape: 'box' | 'cylinder', size: SizeClass, at: Point, rotationDeg = 0): ObstacleDoc {
  const center = roundPoint(at);
  if (shape === 'cylinder') return { shape, center, radius: CYLINDER_RADII[size] };
  return { shape, center, size: [...BOX_SIZES[size]], rotation_deg: rotationDeg };
}

export function addObstacle(doc: SceneDoc, obstacle: ObstacleDoc): SceneDoc {
  const next = cloneScene(doc);
  next.obstacles = [...(next.obstacles ?? []), obstacle];
  return next;
}

export function deleteObstacle(doc: SceneDoc, index: number): SceneDoc {
  if (!doc.obstacles?.[index]) return doc;
  const next = cloneScene(doc);
  next.obstacles = (next.obstacles ?? []).filter((_, i) => i !== index);
  return next;
}

/** Rotates a box by `deltaDeg` (kept in [0, 360)); cylinders have nothing to rotate. */
export function rotateObstacle(doc: SceneDoc, index: number, deltaDeg: number): SceneDoc {
  const o = doc.obstacles?.[index];
  if (!o || o.shape !== 'box') return doc;
  const next = cloneScene(doc);
  const box = next.obstacles![index] as Extract<ObstacleDoc, { shape: 'box' }>;
  box.rotation_deg = roundMm((((box.rotation_deg ?? 0) + deltaDeg) % 360 + 360) % 360);
  return next;
}

/** The size class of an obstacle, or undefined if it has a size of its own. */
export function sizeClassOf(o: ObstacleDoc): SizeClass | undefined {
  if (o.shape === 'cylinder') return SIZE_CLASSES.find((s) => CYLINDER_RADII[s] === o.radius);
  if (o.shape === 'box') return SIZE_CLASSES.find((s) => BOX_SIZES[s][0] === o.size[0] && BOX_SIZES[s][1] === o.size[1]);
  return undefined;
}

export function resizeObstacle(doc: SceneDoc, index: number, size: SizeClass): SceneDoc {
  const o = doc.obstacles?.[index];
  if (!o || o.shape === 'polygon') return doc;
  const next = cloneScene(doc);
  const target = next.obstacles![index]!;
  if (target.shape === 'cylinder') target.radius = CYLINDER_RADII[size];
  else if (target.shape === 'box') target.size = [...BOX_SIZES[size]];
  return next;
}

/** Changes a box into a cylinder (or back) of the same size class and place. */
export function setObstacleShape(doc: SceneDoc, index: number, shape: 'box' | 'cylinder'): SceneDoc {
  const o = doc.obstacles?.[index];
  if (!o || o.shape === shape || o.shape === 'polygon') return doc;
  const next = cloneScene(doc);
  next.obstacles![index] = makeObstacle(shape, sizeClassOf(o) ?? 'medium', o.center, o.shape === 'box' ? (o.rotation_deg ?? 0) : 0);
  return next;
}
