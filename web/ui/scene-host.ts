/**
 * What the panels need of the application, as interfaces: `App` (app.ts) has these members, and
 * ui/ does not import it (the application sits above its panels and hands itself to them).
 */
import type { SceneDoc } from '../share/scene-doc';

export interface SceneOptions {
  /** A new walk from the scene's starts (a preset, a random layout, a link, a file). */
  restart?: boolean;
  /** Points the camera at the new scene. */
  frame?: boolean;
}

/** The application's scene document and the one way to replace it. */
export interface SceneHost {
  readonly doc: SceneDoc;
  /** Makes `next` the scene; false (with the banner) when the core refuses it. */
  setScene(next: SceneDoc, options?: SceneOptions): boolean;
}
