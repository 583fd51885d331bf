/**
 * The page's application: one scene document, one simulation, one clock, one stage, and the
 * controls that change them. `main.ts` builds it; each piece of wiring is one small method.
 */
import { Box3, Group, Vector3 } from 'three';
import { SimSession } from './sim/session';
import type { PlannerMode } from './sim/planner-mode';
import { PolicyState } from './policy/policy-state';
import type { PureRlPlanner, WalkingCharacter } from './bridge/simulation';
import { PoseBuffer } from './bridge/pose-buffer';
import type { Character } from './scene/character';
import { CrowdFigures } from './scene/crowd-figures';
import { GHOST_COLOR, makeGhost } from './scene/ghost';
import { PlannerOverlays } from './scene/planner-overlays';
import { Trail } from './scene/trail';
import { SimClock } from './ui/sim-clock';
import { Stage } from './scene/stage';
import { CameraRig } from './scene/camera-rig';
import { PointerEditor } from './scene/pointer-editor';
import { SelectionRing } from './scene/selection-ring';
import { QualityGovernor } from './scene/quality';
import { groundToThree, headingToYaw } from './scene/ground-plane';
import {
  addObstacle,
  deleteObstacle,
  makeObstacle,
  moveHandle,
  resizeObstacle,
  rotateObstacle,
  setObstacleShape,
  sizeClassOf,
  type Handle,
} from './scene-doc/scene-edits';
import type { SizeClass } from './scene-doc/obstacle-sizes';
import { AddressBar } from './share/address-bar';
import { obstacleCenter, type SceneDoc } from './share/scene-doc';
import { HelpOverlay } from './ui/help-overlay';
import { MetricsPanel } from './ui/metrics-panel';
import { FrameMeter, type FrameSplit } from './ui/frame-meter';
import { crowdSummary, WalkReadouts } from './ui/walk-readouts';
import { actionForKey, type Action } from './ui/shortcuts';
import { clearError, messageOf, setStatus, showError } from './ui/status';
import { CharacterState } from './ui/character-panel';
import type { SceneOptions } from './ui/scene-host';
import { byId, onClick } from './ui/dom';
import type { FuzzyPanel } from './ui/fuzzy-panel';

/** Rotation step of the rotate buttons and keys, degrees. */
const ROTATE_STEP_DEG = 15;
/** A press picks the agent whose middle (this high, m) is nearest on screen within this, px. */
const AGENT_PICK_HEIGHT_M = 0.9;
const AGENT_PICK_PX = 40;

export class App {
  readonly clock = new SimClock();
  readonly stage: Stage;
  readonly rig: CameraRig;
  readonly address = new AddressBar();
  /** Starts without shadows: with software WebGL they cost most; it steps up when frames are fast. */
  readonly quality = new QualityGovernor(30, 2);
  readonly metrics: MetricsPanel;
  readonly help: HelpOverlay;
  session: SimSession;
  /** The pure-RL walk of the same scene in compare mode (drawn as a ghost). */
  compare: SimSession | undefined;
  readonly crowd = new CrowdFigures();
  readonly overlays = new PlannerOverlays();
  /** The ring round the agent whose planner the fuzzy panel shows. */
  readonly selection = new SelectionRing();
  /** The fuzzy planner panel (`main.ts` sets it); `fuzzyPanel.setEngine(fll)` re-plots on another engine. */
  fuzzyPanel: FuzzyPanel | undefined;
  /** Where the compare mode's ghost stands. */
  readonly ghostRoot = new Group();
  readonly ghostTrail = new Trail(4000, GHOST_COLOR);
  /** What each frame's JavaScript costs (and the `#fps` readout). */
  readonly meter = new FrameMeter();
  /** Called each frame after the core stepped (plots, controller panel). */
  readonly afterStep: (() => void)[] = [];
  /** Called when a new scene replaced the old one (preset, random layout, link, file). */
  readonly afterSceneRestart: (() => void)[] = [];
  /** The motion database policies are checked against, and the active policy. */
  readonly policyState = new PolicyState();
  /** The character loaded last and its motion database. */
  readonly characterState = new CharacterState();
  #editor: PointerEditor;
  #last = performance.now();
  #showTrail = true;
  #figure: Character | undefined;
  #ghost: Character | undefined;
  #mode: PlannerMode = 'fuzzy';
  #pureRl: PureRlPlanner | undefined;
  /** The core's poses of agent 0 and the skinned crowd, and of the ghost, read each frame. */
  #poses = new PoseBuffer();
  #ghostPose = new PoseBuffer();
  #readouts: WalkReadouts;
  #selectedAgent = 0;
  #pickAt = new Vector3();

  /** `engine`: the fuzzy planner's FLL engine to walk with (undefined: the shipped one). */
  constructor(initial: SceneDoc, engine?: string) {
    const viewport = byId('viewport');
    this.session = new SimSession(initial, undefined, undefined, engine);
    this.stage = new Stage(viewport);
    this.rig = new CameraRig(this.stage.camera, this.stage.renderer.domElement);
    this.#editor = new PointerEditor(
      this.stage.renderer.domElement,
      this.stage.camera,
      () => [...this.stage.pickables(), ...this.crowd.pickables()],
      {
        onPick: (h, x, y) => {
          this.#select(h?.kind === 'obstacle' ? h.index : undefined);
          // The character standing on its start pad is picked with the pad.
          const agent = h?.kind === 'start' ? 0 : h ? undefined : this.#agentAt(x, y);
          if (agent !== undefined) this.selectAgent(agent);
        },
        onDrag: (h, to) => this.#drag(h, to),
        onDrop: () => void this.address.flush(),
      },
      (enabled) => (this.rig.controls.enabled = enabled),
    );
    this.metrics = new MetricsPanel(byId('metrics'), 'not measured for this walk: the point agent, which walks while the character loads, has no steps or feet');
    this.#readouts = new WalkReadouts(this.metrics);
    this.help = new HelpOverlay(byId('help'), byId<HTMLTableElement>('help-keys'));
    this.applyQuality();
    this.stage.showScene(initial);
    this.stage.scene.add(this.crowd.group, this.overlays.group, this.ghostRoot, this.ghostTrail.line, this.selection.mesh);
    this.ghostRoot.visible = this.ghostTrail.line.visible = false;
    this.#frameScene(initial);
    new ResizeObserver(() => this.stage.resize(viewport.clientWidth, viewport.clientHeight)).observe(viewport);
    this.address.setEngine(engine, initial);
    this.#wireButtons();
    window.addEventListener('keydown', (e) => {
      const action = actionForKey(e);
      if (!action) return;
      e.preventDefault();
      this.perform(action);
    });
  }

  get doc(): SceneDoc {
    return this.session.doc;
  }

  /**
   * Where a marker is on screen, in client pixels (for the console and the end-to-end tests);
   * `agent-goal` is the goal marker of crowd agent `index` (`agents[index]`), `obstacle` the middle
   * of the top of obstacle `index` as drawn.
   */
  screenOf(what: 'goal' | 'start' | 'agent' | 'agent-goal' | 'obstacle' | 'walker', index = 0): [number, number] {
    const object = what === 'goal' ? this.stage.goal : what === 'start' ? this.stage.start : this.stage.agentRoot;
    const at =
      what === 'agent-goal'
        ? this.crowd.goalMarker(index)
        : what === 'obstacle'
          ? this.#obstacleTop(index)
          : what === 'walker'
            ? this.#walkerMiddle(index, new Vector3())
            : object.getWorldPosition(new Vector3());
    if (!at) return [NaN, NaN];
    return this.#toClient(at);
  }

  #toClient(at: Vector3): [number, number] {
    const p = at.project(this.stage.camera);
    const r = this.stage.renderer.domElement.getBoundingClientRect();
    return [r.left + ((p.x + 1) / 2) * r.width, r.top + ((1 - p.y) / 2) * r.height];
  }

  /** Where agent `index` of the simulation is, at the height a press picks it by. */
  #walkerMiddle(index: number, out: Vector3): Vector3 | undefined {
    const states = this.session.simulation?.agentStates();
    const x = states?.[3 * index];
    const y = states?.[3 * index + 1];
    return x === undefined || y === undefined ? undefined : groundToThree(x, y, AGENT_PICK_HEIGHT_M, out);
  }

  /** The agent nearest the client point on screen, if one is within `AGENT_PICK_PX`. */
  #agentAt(clientX: number, clientY: number): number | undefined {
    const count = this.session.simulation?.agentCount ?? 0;
    let best: number | undefined;
    let bestPx = AGENT_PICK_PX;
    for (let i = 0; i < count; i++) {
      const at = this.#walkerMiddle(i, this.#pickAt);
      if (!at) continue;
      const [x, y] = this.#toClient(at);
      const px = Math.hypot(x - clientX, y - clientY);
      if (px < bestPx) {
        best = i;
        bestPx = px;
      }
    }
    return best;
  }

  /** The agent whose planner the fuzzy panel shows (0: the character; 1..: the crowd's). */
  get selectedAgent(): number {
    return this.#selectedAgent;
  }

  /** Shows agent `index`'s planner in the fuzzy panel and rings it in the scene. */
  selectAgent(index: number): void {
    const count = this.session.simulation?.agentCount ?? 1;
    this.#selectedAgent = Number.isInteger(index) && index >= 0 && index < count ? index : 0;
    this.fuzzyPanel?.update();
  }

  #obstacleTop(index: number): Vector3 | undefined {
    const box = this.stage.obstacleBounds(index);
    return box && box.getCenter(new Vector3()).setY(box.max.y);
  }

  /**
   * Makes `next` the scene: the core checks it (an invalid one is refused with the banner and the
   * previous scene stays), the stage shows it and the address bar carries it.
   */
  setScene(next: SceneDoc, options: SceneOptions = {}): boolean {
    const startsBefore = JSON.stringify([this.doc.agent, (this.doc.agents ?? []).map((a) => a.position)]);
    try {
      if (options.restart) {
        // Both walks are built before either replaces the old one, so a refusal changes nothing.
        const session = new SimSession(next, this.session.character, this.session.pureRl, this.engine);
        let compare: SimSession | undefined;
        try {
          compare = this.compare && new SimSession(next, this.compare.character, this.compare.pureRl, this.engine);
        } catch (e) {
          session.dispose();
          throw e;
        }
        this.session.dispose();
        this.compare?.dispose();
        this.session = session;
        this.compare = compare;
      } else {
        this.session.applyScene(next);
        this.compare?.applyScene(next);
      }
    } catch (e) {
      showError(`That scene was refused: ${messageOf(e)}`);
      return false;
    }
    const restarted = JSON.stringify([next.agent, (next.agents ?? []).map((a) => a.position)]) !== startsBefore;
    if (options.restart || restarted) this.#clearTrails();
    this.#syncCrowd();
    this.stage.showScene(next);
    if (options.frame) this.#frameScene(next);
    this.#updateSelectionTools();
    this.address.schedule(next);
    if (options.restart) for (const f of this.afterSceneRestart) f();
    return true;
  }

  /** The fuzzy planner's FLL engine in force (undefined: the shipped one). */
  get engine(): string | undefined {
    return this.session.engine;
  }

  /**
   * Makes `fll` the fuzzy planner's engine (undefined: the shipped one): every walk steers with
   * it from its next decision on, without restarting; restarts, crowds and scene changes keep
   * it, and the share link carries it. Throws the core's Error (the line of a fault, or the
   * variables it lacks) and the engine in force stays.
   */
  setEngine(fll: string | undefined): void {
    const before = this.engine;
    this.session.setEngine(fll); // throws before anything changes
    try {
      this.compare?.setEngine(fll);
    } catch (e) {
      this.session.setEngine(before);
      throw e;
    }
    this.address.setEngine(fll, this.doc);
  }

  perform(action: Action): void {
    switch (action) {
      case 'pause':
        this.clock.togglePause();
        break;
      case 'step':
        this.clock.stepOnce();
        break;
      case 'faster':
        this.clock.faster();
        break;
      case 'slower':
        this.clock.slower();
        break;
      case 'reset':
        this.session.reset();
        this.compare?.reset();
        this.#clearTrails();
        break;
      case 'follow':
        byId('follow').setAttribute('aria-pressed', String(this.rig.toggleFollow()));
        break;
      case 'help':
        this.help.toggle();
        break;
      case 'delete':
        if (this.stage.selected !== undefined) {
          const index = this.stage.selected;
          this.stage.select(undefined);
          this.setScene(deleteObstacle(this.doc, index));
        }
        break;
      case 'rotate-left':
      case 'rotate-right':
        if (this.stage.selected !== undefined) {
          const sign = action === 'rotate-left' ? 1 : -1; // positive angles turn left (counter-clockwise)
          this.setScene(rotateObstacle(this.doc, this.stage.selected, sign * ROTATE_STEP_DEG));
        }
        break;
    }
    this.#syncPlaybackControls();
  }

  /** One animation frame: step the core, pose the figures, render (then the frame's readouts). */
  frame(now: number): void {
    const real = (now - this.#last) / 1000;
    this.#last = now;
    const t0 = performance.now();
    const dt = this.#step(real);
    const t1 = performance.now();
    this.#pose();
    const t2 = performance.now();
    this.stage.render();
    this.meter.record(t0, t1, t2, performance.now(), dt);
    this.#afterFrame(now, real);
  }

  /** Advances the clock by `real` seconds of wall time and the walks by what it gives; returns that, s. */
  #step(real: number): number {
    const dt = this.clock.advance(real);
    this.session.step(dt);
    this.compare?.step(dt);
    return dt;
  }

  /**
   * Everything drawn from the core's state after a step: agent 0 and its figure, the crowd, the
   * ghost, the overlays and trail; then the panels that follow the walk, and the camera.
   */
  #pose(): void {
    // Every agent's [x, y, heading] in one copy (agent 0 first), when the full simulation runs.
    const states = this.session.simulation?.agentStates();
    const a = states ? { x: states[0]!, y: states[1]!, headingDeg: states[2]! } : this.session.agent();
    this.stage.placeAgent(a.x, a.y, a.headingDeg);
    this.#poseFigures(states);
    this.#placeGhost();
    this.selection.place(states, this.#selectedAgent);
    this.#updateOverlays([a.x, a.y, a.headingDeg]);
    if (this.#showTrail) this.stage.trail.push(a.x, a.y);
    for (const f of this.afterStep) f();
    this.rig.update(this.stage.agentRoot.position);
  }

  /** After the render call: the status line and metrics, the quality level, the frame rate. */
  #afterFrame(now: number, real: number): void {
    this.#readouts.update(this.session, this.compare, this.clock, this.crowd.count);
    if (this.quality.observe(real)) this.applyQuality();
    this.meter.tick(now, this.quality.current.name);
  }

  /** Milliseconds of JavaScript per frame, smoothed (see `meter`). */
  get jsFrameMs(): number {
    return this.meter.jsFrameMs;
  }

  /** The last frame's JavaScript, ms (the frame-cost benchmark reads it). */
  get lastJsFrameMs(): number {
    return this.meter.lastJsFrameMs;
  }

  /** The last frame's JavaScript split: core steps, figures (poses, crowd, overlays), render call, ms. */
  get lastFrameSplit(): Readonly<FrameSplit> {
    return this.meter.lastFrameSplit;
  }

  /**
   * Walks `figure` with the full simulation from now on (the same scene, restarted): the core
   * poses it each frame. `undefined` goes back to the point agent walking straight to the goal.
   */
  useWalkingCharacter(walking: WalkingCharacter | undefined, figure: Character | undefined): void {
    // A pure-RL planner belongs to one motion database: another character walks with fuzzy+RL.
    const session = new SimSession(this.doc, walking, undefined, this.engine);
    this.session.dispose();
    this.session = session;
    this.compare?.dispose();
    this.compare = undefined;
    this.#mode = 'fuzzy';
    this.#pureRl = undefined;
    this.#figure = walking ? figure : undefined;
    this.stage.setFigure(this.#figure?.root);
    this.crowd.setTemplate(this.#figure, walking?.jointNames ?? []);
    this.#ghost = this.#figure && walking ? makeGhost(this.#figure, walking.jointNames) : undefined;
    this.ghostRoot.clear();
    if (this.#ghost) this.ghostRoot.add(this.#ghost.root);
    this.#syncCrowd();
    this.#syncPlannerViews();
    this.#clearTrails();
  }

  /** Puts the quality governor's current level into effect: renderer, materials, crowd detail. */
  applyQuality(): void {
    const level = this.quality.current;
    this.stage.applyQuality(level);
    this.crowd.setSkinnedLimit(level.skinnedAgents);
  }

  get plannerMode(): PlannerMode {
    return this.#mode;
  }

  /**
   * Walks agent 0 with `mode`: fuzzy+RL, the pure-RL baseline `planner` (trained for this
   * character's database), or both on the same scene (the baseline as a translucent ghost).
   * The walk starts again. Throws (changing nothing) when the core refuses the planner.
   */
  setPlannerMode(mode: PlannerMode, planner?: PureRlPlanner): void {
    const character = this.session.character;
    if (mode !== 'fuzzy' && (!character || !planner)) {
      throw new Error('the pure-RL baseline needs the walking character and a trained planner');
    }
    const main = new SimSession(this.doc, character, mode === 'pure-rl' ? planner : undefined, this.engine);
    let compare: SimSession | undefined;
    try {
      compare = mode === 'compare' ? new SimSession(this.doc, character, planner, this.engine) : undefined;
    } catch (e) {
      main.dispose();
      throw e;
    }
    this.session.dispose();
    this.compare?.dispose();
    this.session = main;
    this.compare = compare;
    this.#mode = mode;
    this.#pureRl = mode === 'fuzzy' ? undefined : planner;
    this.#syncPlannerViews();
    this.#clearTrails();
  }

  /** The pure-RL planner in use (pure-RL and compare modes). */
  get pureRlPlanner(): PureRlPlanner | undefined {
    return this.#pureRl;
  }

  #syncPlannerViews(): void {
    const comparing = this.compare !== undefined;
    this.ghostRoot.visible = comparing && this.#ghost !== undefined;
    this.ghostTrail.line.visible = comparing && this.#showTrail;
    this.#readouts.setWalks(this.session, this.compare);
  }

  #clearTrails(): void {
    this.stage.trail.clear();
    this.ghostTrail.clear();
  }

  /** The crowd shown: every agent of the simulation besides agent 0 (none for the point agent). */
  #syncCrowd(): void {
    const agents = this.session.simulation ? (this.doc.agents ?? []) : [];
    this.crowd.resize(agents.length, agents.map((a) => a.goal));
    if (this.#selectedAgent > agents.length) this.#selectedAgent = 0;
  }

  /** The crowd's outcomes in words: `crowd of 12: 7 walking, 4 reached, 1 collision`. */
  crowdSummary(): string {
    return crowdSummary(this.session);
  }

  /**
   * Sets the bones of agent 0's character and of the crowd's skinned characters from the
   * core's poses (one copy for all of them), and places the crowd.
   */
  #poseFigures(states: Float64Array | undefined): void {
    const sim = this.session.simulation;
    if (!sim || !states) return;
    const crowd = this.crowd.count > 0;
    const skinned = crowd ? this.crowd.skinnedCount : 0;
    const wanted = this.#figure || skinned > 0 ? 1 + skinned : 0;
    const poses = wanted > 0 ? sim.poses(wanted, this.#poses) : undefined;
    if (this.#figure && poses) this.#figure.applyPose(poses, 0);
    if (crowd) this.crowd.update(states, poses);
  }

  /** The compare mode's pure-RL walk: the ghost figure posed by its own simulation. */
  #placeGhost(): void {
    const sim = this.compare?.simulation;
    if (!sim) return;
    const a = sim.agent(0);
    groundToThree(a.x, a.y, 0, this.ghostRoot.position);
    this.ghostRoot.rotation.y = headingToYaw(a.headingDeg);
    if (this.#showTrail) this.ghostTrail.push(a.x, a.y);
    if (this.#ghost) this.#ghost.applyPose(sim.pose(0, this.#ghostPose), 0);
  }

  /** Agent 0's perception and command, read from the core only when an overlay is on. */
  #updateOverlays(agent: [number, number, number]): void {
    const sim = this.session.simulation;
    if (!sim || !this.overlays.anyVisible) return;
    this.overlays.update({
      agent,
      points: this.overlays.rays.visible ? sim.perceivedPoints(0) : [],
      avoided: this.overlays.box.visible ? sim.perceivedObstacle(0) : [],
      command: this.overlays.arrow.visible && !this.session.pureRl ? sim.command(0) : [],
      aim: this.overlays.aim.visible && !this.session.pureRl ? sim.plannerAim(0) : [],
    });
  }

  start(): void {
    const loop = (now: number): void => {
      try {
        this.frame(now);
      } catch (e) {
        showError(`The simulation stopped: ${messageOf(e)}`);
        setStatus('stopped');
        return;
      }
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  #drag(handle: Handle, to: [number, number]): void {
    // Moving the start restarts the walk from there: the trail of the old walk goes.
    if (handle.kind === 'start') this.stage.trail.clear();
    this.setScene(moveHandle(this.doc, handle, to));
  }

  #select(index: number | undefined): void {
    this.stage.select(index);
    this.#updateSelectionTools();
  }

  #updateSelectionTools(): void {
    const index = this.stage.selected;
    const o = index === undefined ? undefined : this.doc.obstacles?.[index];
    const text = byId('selection-text');
    for (const id of ['rotate-left', 'rotate-right', 'resize', 'reshape', 'delete']) {
      (byId(id) as HTMLButtonElement).disabled = o === undefined;
    }
    if (!o) {
      text.textContent = 'nothing selected';
      return;
    }
    (byId('rotate-left') as HTMLButtonElement).disabled = o.shape !== 'box';
    (byId('rotate-right') as HTMLButtonElement).disabled = o.shape !== 'box';
    const size = sizeClassOf(o);
    if (size) byId<HTMLSelectElement>('resize').value = size;
    const [x, y] = obstacleCenter(o);
    text.textContent = `${size ?? ''} ${o.shape} #${index} at (${x.toFixed(1)}, ${y.toFixed(1)})`;
  }

  #syncPlaybackControls(): void {
    byId('play').textContent = this.clock.paused ? 'play' : 'pause';
    byId<HTMLSelectElement>('speed').value = String(this.clock.timeScale);
  }

  #wireButtons(): void {
    // Buttons give the focus back after a click (`onClick`), so that Space stays the pause key.
    onClick('play', () => this.perform('pause'));
    onClick('step', () => this.perform('step'));
    onClick('reset', () => this.perform('reset'));
    onClick('follow', () => this.perform('follow'));
    onClick('help-button', () => this.perform('help'));
    onClick('delete', () => this.perform('delete'));
    onClick('rotate-left', () => this.perform('rotate-left'));
    onClick('rotate-right', () => this.perform('rotate-right'));
    onClick('error-close', () => clearError());
    byId<HTMLSelectElement>('speed').addEventListener('change', (e) => {
      this.clock.setTimeScale(Number((e.target as HTMLSelectElement).value));
    });
    onClick('add', () => {
      const shape = byId<HTMLSelectElement>('add-shape').value as 'box' | 'cylinder';
      const size = byId<HTMLSelectElement>('add-size').value as SizeClass;
      // A new obstacle goes halfway between the character and the goal, where it matters.
      const a = this.session.agent();
      const at: [number, number] = [(a.x + this.doc.goal[0]) / 2, (a.y + this.doc.goal[1]) / 2];
      if (this.setScene(addObstacle(this.doc, makeObstacle(shape, size, at)))) {
        this.#select((this.doc.obstacles?.length ?? 1) - 1);
      }
    });
    onClick('reshape', () => {
      const index = this.stage.selected;
      const o = index === undefined ? undefined : this.doc.obstacles?.[index];
      if (index === undefined || !o || o.shape === 'polygon') return;
      this.setScene(setObstacleShape(this.doc, index, o.shape === 'box' ? 'cylinder' : 'box'));
    });
    byId<HTMLSelectElement>('resize').addEventListener('change', (e) => {
      if (this.stage.selected === undefined) return;
      this.setScene(resizeObstacle(this.doc, this.stage.selected, (e.target as HTMLSelectElement).value as SizeClass));
    });
    byId<HTMLInputElement>('overlay-bbox').addEventListener('change', (e) => {
      this.stage.setBoundingBoxesVisible((e.target as HTMLInputElement).checked);
    });
    byId<HTMLInputElement>('overlay-trail').addEventListener('change', (e) => {
      this.#showTrail = (e.target as HTMLInputElement).checked;
      this.stage.trail.line.visible = this.#showTrail;
      this.ghostTrail.line.visible = this.#showTrail && this.compare !== undefined;
    });
    for (const [id, key] of [
      ['overlay-perception', 'rays'],
      ['overlay-avoided', 'box'],
      ['overlay-command', 'command'],
      ['overlay-aim', 'aim'],
    ] as const) {
      byId<HTMLInputElement>(id).addEventListener('change', (e) => {
        const box = e.target as HTMLInputElement;
        this.overlays.setVisible({ [key]: box.checked });
        box.blur(); // so that Space pauses rather than toggling the box again
      });
    }
    this.#updateSelectionTools();
  }

  /** Points the camera so the start, the goal and every obstacle are in view. */
  #frameScene(doc: SceneDoc): void {
    const box = new Box3();
    box.expandByPoint(groundToThree(doc.agent.position[0], doc.agent.position[1]));
    box.expandByPoint(groundToThree(doc.goal[0], doc.goal[1]));
    for (const o of doc.obstacles ?? []) {
      const [x, y] = obstacleCenter(o);
      box.expandByPoint(groundToThree(x, y));
    }
    const center = box.getCenter(new Vector3());
    this.rig.frame(center, box.getSize(new Vector3()).length() / 2);
  }
}
