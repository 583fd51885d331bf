/**
 * Crowds in the scene document: `withCrowd(doc, n, seed)` gives the scene `n` more agents with
 * seeded random starts and goals (so a share link carries them and reproduces the same walk).
 * Pure logic over documents; the core checks the result like any scene.
 */
import { cloneScene, obstacleCenter, type AgentSpecDoc, type ObstacleDoc, type Point, type SceneDoc } from '../share/scene-doc';

/** Most agents the crowd control adds (the scene format allows more; the page's frame does not). */
export const MAX_CROWD = 200;
/** Free space kept around every start and goal: to obstacles' surfaces and to other starts, m. */
const CLEARANCE_M = 0.9;
/** Starts and goals sit in a square of at least this half side around the scene's middle, m. */
const MIN_HALF_AREA_M = 10;
/** A goal is at least this far from its start, so every agent has somewhere to go, m. */
const MIN_TRIP_M = 6;
/** Random draws per point before a smaller crowd is accepted (a very cluttered scene). */
const TRIES_PER_POINT = 400;

/** mulberry32: a tiny seeded generator (the same seed gives the same crowd everywhere). */
export function seededRandom(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A circle that holds the obstacle: centre and radius (cheap and conservative). */
function boundingCircle(o: ObstacleDoc): { c: Point; r: number } {
  if (o.shape === 'cylinder') return { c: o.center, r: o.radius };
  if (o.shape === 'box') return { c: o.center, r: Math.hypot(o.size[0], o.size[1]) / 2 };
  const c = obstacleCenter(o);
  return { c, r: Math.max(0, ...o.points.map(([x, y]) => Math.hypot(x - c[0], y - c[1]))) };
}

/** The square the crowd is spread over: the scene's start, goal and obstacles, grown to 20 m. */
function area(doc: SceneDoc): { cx: number; cy: number; half: number } {
  const xs = [doc.agent.position[0], doc.goal[0]];
  const ys = [doc.agent.position[1], doc.goal[1]];
  for (const o of doc.obstacles ?? []) {
    const [x, y] = obstacleCenter(o);
    xs.push(x);
    ys.push(y);
  }
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  return { cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, half: Math.max(MIN_HALF_AREA_M, (x1 - x0) / 2, (y1 - y0) / 2) };
}

/**
 * The scene with exactly `n` extra agents (0 removes the crowd), spread with `seed`: each start
 * and goal clear of the obstacles, the starts clear of each other and of agent 0's start, the
 * goals clear of each other. Fewer than `n` when the scene has no room for more.
 */
export function withCrowd(doc: SceneDoc, n: number, seed: number): SceneDoc {
  const next = cloneScene(doc);
  const count = Math.max(0, Math.min(MAX_CROWD, Math.floor(n)));
  if (count === 0) {
    delete next.agents;
    return next;
  }
  const random = seededRandom(seed);
  const { cx, cy, half } = area(doc);
  const circles = (doc.obstacles ?? []).map(boundingCircle);
  const free = (p: Point, taken: Point[]): boolean =>
    circles.every(({ c, r }) => Math.hypot(p[0] - c[0], p[1] - c[1]) > r + CLEARANCE_M) &&
    taken.every((q) => Math.hypot(p[0] - q[0], p[1] - q[1]) > 2 * CLEARANCE_M);
  // Grid of 1 cm: the document (and the link) stays short and exact.
  const round = (v: number): number => Math.round(v * 100) / 100;
  const draw = (taken: Point[], away?: Point): Point | undefined => {
    for (let k = 0; k < TRIES_PER_POINT; k++) {
      const p: Point = [round(cx + (2 * random() - 1) * half), round(cy + (2 * random() - 1) * half)];
      if (away && Math.hypot(p[0] - away[0], p[1] - away[1]) < MIN_TRIP_M) continue;
      if (free(p, taken)) return p;
    }
    return undefined;
  };
  const starts: Point[] = [doc.agent.position];
  const goals: Point[] = [doc.goal];
  const agents: AgentSpecDoc[] = [];
  while (agents.length < count) {
    const position = draw(starts);
    const goal = position && draw(goals, position);
    if (!position || !goal) break;
    starts.push(position);
    goals.push(goal);
    // Facing its goal: positive angles turn left (counter-clockwise), 0 is +x.
    const heading = Math.round((Math.atan2(goal[1] - position[1], goal[0] - position[0]) * 180) / Math.PI);
    agents.push({ position, heading_deg: heading, goal });
  }
  if (agents.length > 0) next.agents = agents;
  else delete next.agents;
  return next;
}
