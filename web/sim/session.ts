/**
 * The simulation of the page: the current scene document and the core's simulation made from
 * it — the full one (`Simulation`: the character walking with the fuzzy planner and the learned
 * policy) once a character is ready, else the thin-slice point agent (`World`). Edits arrive as
 * new documents; goals and obstacles go to the running simulation, a moved start restarts it.
 */
import { World, type AgentState } from '../bridge/core';
import { Simulation, type SimOutcome, type WalkingCharacter } from '../bridge/simulation';
import { cloneScene, type SceneDoc } from '../share/scene-doc';

export type Outcome = SimOutcome;

export class SimSession {
  #doc: SceneDoc;
  #world: World | Simulation;
  readonly character: WalkingCharacter | undefined;
  /** Simulated time before the current World was built (edits that rebuild it keep the clock). */
  #timeOffset = 0;

  /** Throws the core's Error (naming the field) if the scene is invalid. */
  constructor(doc: SceneDoc, character?: WalkingCharacter) {
    this.character = character;
    this.#world = this.#build(doc);
    this.#doc = cloneScene(doc);
  }

  #build(doc: SceneDoc): World | Simulation {
    const json = JSON.stringify(doc);
    return this.character ? new Simulation(json, this.character) : new World(json);
  }

  /** The full simulation, when this session walks a character. */
  get simulation(): Simulation | undefined {
    return this.#world instanceof Simulation ? this.#world : undefined;
  }

  get doc(): SceneDoc {
    return this.#doc;
  }

  get time(): number {
    return this.#timeOffset + this.#world.time;
  }

  get outcome(): Outcome {
    if (this.#world instanceof Simulation) return this.#world.outcome();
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
    } else if (this.#world instanceof Simulation && JSON.stringify(prev.agent) === JSON.stringify(next.agent)) {
      this.#world.setScene(JSON.stringify(next)); // throws before anything changes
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
    const world = this.#build(doc); // throws before anything changes
    this.#world.dispose();
    this.#world = world;
  }

  dispose(): void {
    this.#world.dispose();
  }
}
