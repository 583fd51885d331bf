/**
 * The simulation of the page: the current scene document and the core's World made from it.
 * Edits arrive as new documents; the goal goes to the running world directly, other edits
 * rebuild the world (see `applyScene`).
 */
import { World, type AgentState } from '../bridge/core';
import { cloneScene, type SceneDoc } from '../share/scene-doc';

export type Outcome = 'running' | 'reached';

export class SimSession {
  #doc: SceneDoc;
  #world: World;
  /** Simulated time before the current World was built (edits that rebuild it keep the clock). */
  #timeOffset = 0;

  /** Throws the core's Error (naming the field) if the scene is invalid. */
  constructor(doc: SceneDoc) {
    this.#world = new World(JSON.stringify(doc));
    this.#doc = cloneScene(doc);
  }

  get doc(): SceneDoc {
    return this.#doc;
  }

  get time(): number {
    return this.#timeOffset + this.#world.time;
  }

  get outcome(): Outcome {
    return this.#world.reached ? 'reached' : 'running';
  }

  agent(): AgentState {
    return this.#world.agent();
  }

  step(dt: number): void {
    if (dt > 0) this.#world.step(dt);
  }

  /** Starts the walk again from the scene's start. */
  reset(): void {
    this.#replaceWorld(this.#doc);
    this.#timeOffset = 0;
  }

  /**
   * Takes an edited scene. A new goal is given to the running world. Moving the start restarts
   * the walk. Other edits (obstacles) need a new World, since the binding has no call to change
   * obstacles in place: it is built with the agent where it stands now, and the clock kept.
   * Throws the core's Error if the edited scene is invalid (the previous one stays).
   */
  applyScene(next: SceneDoc): void {
    const prev = this.#doc;
    const sameExceptGoal = JSON.stringify({ ...prev, goal: null }) === JSON.stringify({ ...next, goal: null });
    if (sameExceptGoal) {
      this.#world.setGoal(next.goal[0], next.goal[1]);
    } else if (JSON.stringify(prev.agent) !== JSON.stringify(next.agent)) {
      this.#replaceWorld(next);
      this.#timeOffset = 0;
    } else {
      const a = this.#world.agent();
      const time = this.time;
      const here = cloneScene(next);
      here.agent = { position: [a.x, a.y], heading_deg: a.headingDeg };
      this.#replaceWorld(here);
      this.#timeOffset = time;
    }
    this.#doc = cloneScene(next);
  }

  #replaceWorld(doc: SceneDoc): void {
    const world = new World(JSON.stringify(doc)); // throws before anything changes
    this.#world.dispose();
    this.#world = world;
  }

  dispose(): void {
    this.#world.dispose();
  }
}
