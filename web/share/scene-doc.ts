/** The scene JSON document v1 (`docs/schemas/stride-scene.schema.json`), as TypeScript types. */
export type Point = [number, number];

export type ObstacleDoc =
  | { shape: 'box'; center: Point; size: Point; rotation_deg?: number }
  | { shape: 'cylinder'; center: Point; radius: number };

export interface SceneDoc {
  version: 1;
  seed?: number;
  agent: { position: Point; heading_deg?: number };
  goal: Point;
  obstacles?: ObstacleDoc[];
}

/** The scene the page opens with when no link or preset says otherwise. */
export const DEFAULT_SCENE: SceneDoc = {
  version: 1,
  seed: 5,
  agent: { position: [0, 0], heading_deg: 0 },
  goal: [12, 3],
  obstacles: [
    { shape: 'cylinder', center: [5, 0.5], radius: 0.6 },
    { shape: 'box', center: [8.5, 2], size: [1, 2.5], rotation_deg: 35 },
  ],
};
