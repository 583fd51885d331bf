/**
 * The scene JSON document v1 (`docs/schemas/stride-scene.schema.json`), as TypeScript types.
 * The core (`new World(json)`) is the one authority on what a valid scene is; these types and
 * `readSceneShape` only make sure the page can read what it draws.
 */
export type Point = [number, number];

export type ObstacleDoc =
  | { shape: 'box'; center: Point; size: Point; rotation_deg?: number }
  | { shape: 'cylinder'; center: Point; radius: number }
  | { shape: 'polygon'; points: Point[] };

/** One more agent besides `agent`, with its own goal (crowd scenes). */
export interface AgentSpecDoc {
  position: Point;
  heading_deg?: number;
  goal: Point;
}

/** Which planner system walks: Stride's walk (absent) or the paper's system as described. */
export type PlannerSystemName = 'stride' | 'paper';
/** Who picks the interval among the neighbours: the learned policy (absent), the greedy task choice, a random one. */
export type ChooserName = 'policy' | 'greedy' | 'random';

/**
 * Optional planner settings; absent fields take the planner's defaults. `system` to `chooser`
 * are the planner choice (`scene/planner_choice.rs`): the helpers default to on for `stride`,
 * off for `paper`.
 */
export interface PlannerSettingsDoc {
  agent_radius?: number;
  sector_half_angle_deg?: number;
  sensing_range?: number;
  engine_fll?: string;
  system?: PlannerSystemName;
  navigation_field?: boolean;
  lookahead?: boolean;
  progress_choice?: boolean;
  chooser?: ChooserName;
}

export interface SceneDoc {
  version: 1;
  seed?: number;
  agent: { position: Point; heading_deg?: number };
  goal: Point;
  obstacles?: ObstacleDoc[];
  agents?: AgentSpecDoc[];
  planner?: PlannerSettingsDoc;
}

/** The scene the page opens with when no link or preset says otherwise. */
export const DEFAULT_SCENE: SceneDoc = {
  version: 1,
  seed: 5,
  agent: { position: [0, 0], heading_deg: 0 },
  goal: [12, 3],
  obstacles: [
    { shape: 'cylinder', center: [5, 2.5], radius: 0.6 },
    { shape: 'box', center: [9, 4.5], size: [1, 2.5], rotation_deg: 35 },
  ],
};

/** A deep copy (scene documents are plain JSON). */
export function cloneScene(doc: SceneDoc): SceneDoc {
  return JSON.parse(JSON.stringify(doc)) as SceneDoc;
}

/** Where an obstacle stands on the ground (a polygon's vertex mean). */
export function obstacleCenter(o: ObstacleDoc): Point {
  if (o.shape !== 'polygon') return o.center;
  let x = 0;
  let y = 0;
  for (const p of o.points) {
    x += p[0];
    y += p[1];
  }
  const n = Math.max(1, o.points.length);
  return [x / n, y / n];
}

/** Thrown by `readSceneShape`: the message names the field, as the core's do. */
export class SceneShapeError extends Error {
  override name = 'SceneShapeError';
}

function fail(place: string, what: string): never {
  throw new SceneShapeError(`${place}: ${what}`);
}

function isObject(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function readNumber(v: unknown, place: string): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) fail(place, `expected a finite number, found ${describe(v)}`);
  return v;
}

function readPoint(v: unknown, place: string): Point {
  if (!Array.isArray(v) || v.length !== 2) fail(place, `expected [x, y], found ${describe(v)}`);
  return [readNumber(v[0], `${place}[0]`), readNumber(v[1], `${place}[1]`)];
}

function describe(v: unknown): string {
  if (v === null) return 'null';
  if (Array.isArray(v)) return `an array of ${v.length}`;
  if (typeof v === 'string') return 'a string';
  return typeof v === 'object' ? 'an object' : String(v);
}

function readObstacle(v: unknown, place: string): ObstacleDoc {
  if (!isObject(v)) fail(place, `expected an object, found ${describe(v)}`);
  switch (v.shape) {
    case 'box': {
      const box: ObstacleDoc = { shape: 'box', center: readPoint(v.center, `${place}.center`), size: readPoint(v.size, `${place}.size`) };
      if (v.rotation_deg !== undefined) box.rotation_deg = readNumber(v.rotation_deg, `${place}.rotation_deg`);
      return box;
    }
    case 'cylinder':
      return { shape: 'cylinder', center: readPoint(v.center, `${place}.center`), radius: readNumber(v.radius, `${place}.radius`) };
    case 'polygon': {
      if (!Array.isArray(v.points)) fail(`${place}.points`, `expected an array, found ${describe(v.points)}`);
      return { shape: 'polygon', points: v.points.map((p, k) => readPoint(p, `${place}.points[${k}]`)) };
    }
    default:
      return fail(`${place}.shape`, `unknown shape ${JSON.stringify(String(v.shape)).slice(0, 40)} (box, cylinder, polygon)`);
  }
}

/**
 * Checks that `value` has the types of a scene document and returns it typed. Ranges (positive
 * sizes, limits) are the core's to check; unknown fields are kept so the core can refuse them.
 */
export function readSceneShape(value: unknown): SceneDoc {
  if (!isObject(value)) fail('scene', `expected a JSON object, found ${describe(value)}`);
  if (value.version !== 1) fail('scene.version', `${describe(value.version)} is not supported (expected 1)`);
  if (!isObject(value.agent)) fail('scene.agent', `expected an object, found ${describe(value.agent)}`);
  readPoint(value.agent.position, 'scene.agent.position');
  if (value.agent.heading_deg !== undefined) readNumber(value.agent.heading_deg, 'scene.agent.heading_deg');
  readPoint(value.goal, 'scene.goal');
  if (value.seed !== undefined) readNumber(value.seed, 'scene.seed');
  if (value.obstacles !== undefined) {
    if (!Array.isArray(value.obstacles)) fail('scene.obstacles', `expected an array, found ${describe(value.obstacles)}`);
    value.obstacles.forEach((o, i) => readObstacle(o, `scene.obstacles[${i}]`));
  }
  if (value.agents !== undefined) {
    if (!Array.isArray(value.agents)) fail('scene.agents', `expected an array, found ${describe(value.agents)}`);
    value.agents.forEach((a, i) => {
      if (!isObject(a)) fail(`scene.agents[${i}]`, `expected an object, found ${describe(a)}`);
      readPoint(a.position, `scene.agents[${i}].position`);
      readPoint(a.goal, `scene.agents[${i}].goal`);
      if (a.heading_deg !== undefined) readNumber(a.heading_deg, `scene.agents[${i}].heading_deg`);
    });
  }
  if (value.planner !== undefined && !isObject(value.planner)) fail('scene.planner', `expected an object, found ${describe(value.planner)}`);
  return value as unknown as SceneDoc;
}

/**
 * `doc` carrying the fuzzy planner's FLL engine `fll` in `planner.engine_fll` (what a share link
 * holds when the engine was edited), or without one when `fll` is undefined.
 */
export function withEngine(doc: SceneDoc, fll: string | undefined): SceneDoc {
  const planner: PlannerSettingsDoc = { ...doc.planner };
  delete planner.engine_fll;
  const next: SceneDoc = { ...doc };
  if (fll !== undefined) next.planner = { ...planner, engine_fll: fll };
  else if (Object.keys(planner).length > 0) next.planner = planner;
  else delete next.planner;
  return next;
}

/**
 * A scene as the page keeps it, and the engine it carried: the page holds the engine apart
 * from the scene (an edited engine steers the walk under way, an edited scene may restart it).
 */
export function splitEngine(doc: SceneDoc): { scene: SceneDoc; engine: unknown } {
  return { scene: withEngine(doc, undefined), engine: doc.planner?.engine_fll };
}
