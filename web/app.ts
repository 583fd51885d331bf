/**
 * The page's application: one scene document, one simulation, one clock, one stage, and the
 * controls that change them. `main.ts` builds it; each piece of wiring is one small method.
 */
import { Box3, Vector3 } from 'three';
import { SimSession } from './sim/session';
import type { WalkingCharacter } from './bridge/simulation';
import type { Character } from './scene/character';
import { SimClock } from './ui/sim-clock';
import { Stage } from './scene/stage';
import { CameraRig } from './scene/camera-rig';
import { PointerEditor } from './scene/pointer-editor';
import { QualityGovernor } from './scene/quality';
import { groundToThree } from './scene/ground-plane';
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
} from './scene/scene-edits';
import type { SizeClass } from './scene/obstacle-sizes';
import { AddressBar } from './share/address-bar';
import { obstacleCenter, type SceneDoc } from './share/scene-doc';
import { HelpOverlay } from './ui/help-overlay';
import { MetricsPanel } from './ui/metrics-panel';
import { actionForKey, type Action } from './ui/shortcuts';
import { clearError, messageOf, setStatus, showError } from './ui/status';

export function byId<T extends HTMLElement = HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`the page has no #${id} element`);
  return el as T;
}

/** Rotation step of the rotate buttons and keys, degrees. */
const ROTATE_STEP_DEG = 15;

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
  /** Milliseconds of JavaScript per frame (core step + figure update + render call), smoothed. */
  jsFrameMs = 0;
  /** Called each frame after the core stepped (plots, controller panel). */
  readonly afterStep: ((app: App) => void)[] = [];
  #editor: PointerEditor;
  #last = performance.now();
  #fpsFrames = 0;
  #fpsSince = performance.now();
  #showTrail = true;
  #figure: Character | undefined;
  #metricsFrame = 0;

  constructor(initial: SceneDoc) {
    const viewport = byId('viewport');
    this.session = new SimSession(initial);
    this.stage = new Stage(viewport);
    this.rig = new CameraRig(this.stage.camera, this.stage.renderer.domElement);
    this.#editor = new PointerEditor(
      this.stage.renderer.domElement,
      this.stage.camera,
      () => this.stage.pickables(),
      {
        onPick: (h) => this.#select(h?.kind === 'obstacle' ? h.index : undefined),
        onDrag: (h, to) => this.#drag(h, to),
        onDrop: () => void this.address.flush(),
      },
      (enabled) => (this.rig.controls.enabled = enabled),
    );
    this.metrics = new MetricsPanel(byId('metrics'), 'not measured by this build of the core yet');
    this.help = new HelpOverlay(byId('help'), byId<HTMLTableElement>('help-keys'));
    this.stage.applyQuality(this.quality.current);
    this.stage.showScene(initial);
    this.#frameScene(initial);
    new ResizeObserver(() => this.stage.resize(viewport.clientWidth, viewport.clientHeight)).observe(viewport);
    this.address.schedule(initial);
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

  /** Where a marker is on screen, in client pixels (for the console and the end-to-end tests). */
  screenOf(what: 'goal' | 'start' | 'agent'): [number, number] {
    const object = what === 'goal' ? this.stage.goal : what === 'start' ? this.stage.start : this.stage.agentRoot;
    const p = object.getWorldPosition(new Vector3()).project(this.stage.camera);
    const r = this.stage.renderer.domElement.getBoundingClientRect();
    return [r.left + ((p.x + 1) / 2) * r.width, r.top + ((1 - p.y) / 2) * r.height];
  }

  /**
   * Makes `next` the scene: the core checks it (an invalid one is refused with the banner and the
   * previous scene stays), the stage shows it and the address bar carries it.
   */
  setScene(next: SceneDoc, options: { restart?: boolean; frame?: boolean } = {}): boolean {
    try {
      if (options.restart) {
        const session = new SimSession(next, this.session.character);
        this.session.dispose();
        this.session = session;
      } else {
        this.session.applyScene(next);
      }
    } catch (e) {
      showError(`That scene was refused: ${messageOf(e)}`);
      return false;
    }
    if (options.restart) this.stage.trail.clear();
    this.stage.showScene(next);
    if (options.frame) this.#frameScene(next);
    this.#updateSelectionTools();
    this.address.schedule(next);
    return true;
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
        this.stage.trail.clear();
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

  /** One animation frame: advance the clock, step the core, place the figure, render. */
  frame(now: number): void {
    const real = (now - this.#last) / 1000;
    this.#last = now;
    const t0 = performance.now();
    this.session.step(this.clock.advance(real));
    const a = this.session.agent();
    this.stage.placeAgent(a.x, a.y, a.headingDeg);
    this.#poseFigure();
    if (this.#showTrail) this.stage.trail.push(a.x, a.y);
    for (const f of this.afterStep) f(this);
    this.rig.update(this.stage.agentRoot.position);
    this.stage.render();
    this.jsFrameMs += 0.1 * (performance.now() - t0 - this.jsFrameMs);
    this.#updateStatus();
    this.#updateMetrics();
    if (this.quality.observe(real)) this.stage.applyQuality(this.quality.current);
    this.#updateFps(now);
  }

  /**
   * Walks `figure` with the full simulation from now on (the same scene, restarted): the core
   * poses it each frame. `undefined` goes back to the thin-slice point agent.
   */
  useWalkingCharacter(walking: WalkingCharacter | undefined, figure: Character | undefined): void {
    const session = new SimSession(this.doc, walking);
    this.session.dispose();
    this.session = session;
    this.#figure = walking ? figure : undefined;
    this.stage.setFigure(this.#figure?.root);
    this.stage.trail.clear();
  }

  /** The metrics panel, from the core's report of the walk (read every few frames). */
  #updateMetrics(): void {
    const sim = this.session.simulation;
    if (!sim || this.#metricsFrame++ % 10 !== 0) {
      if (!sim) this.metrics.update({ time_s: this.session.time });
      return;
    }
    const r = sim.report(0) as {
      path_length_m?: number;
      transitions?: number;
      foot_skate_mm_per_frame?: number;
    } | null;
    this.metrics.update({
      time_s: this.session.time,
      distance_m: r?.path_length_m,
      transitions: r?.transitions,
      foot_skate_mm_per_frame: r?.foot_skate_mm_per_frame,
    });
  }

  /** Sets the character's bones from the core's pose of the walking agent. */
  #poseFigure(): void {
    const sim = this.session.simulation;
    if (!sim || !this.#figure) return;
    const pose = sim.pose(0);
    this.#figure.applyRotations(pose);
    const n = pose.length - 3;
    this.#figure.applyRootPosition(pose[n]!, pose[n + 1]!, pose[n + 2]!);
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

  #updateStatus(): void {
    const t = this.session.time.toFixed(1);
    const outcome = this.session.outcome;
    if (outcome === 'reached') setStatus(`reached the goal in ${t} s`);
    else if (outcome === 'collision') setStatus(`collision at ${t} s`);
    else if (outcome === 'stuck') setStatus(`stuck at ${t} s (no progress towards the goal)`);
    else if (outcome === 'timeout') setStatus(`timed out at ${t} s`);
    else if (this.clock.paused) setStatus(`paused at ${t} s`);
    else setStatus(`running: ${t} s at ${this.clock.timeScale}×`);
  }

  #updateFps(now: number): void {
    this.#fpsFrames++;
    if (now - this.#fpsSince < 1000) return;
    const fps = (this.#fpsFrames * 1000) / (now - this.#fpsSince);
    this.#fpsFrames = 0;
    this.#fpsSince = now;
    const el = byId('fps');
    el.textContent = `${fps.toFixed(0)} fps · js ${this.jsFrameMs.toFixed(2)} ms · ${this.quality.current.name}`;
    el.dataset.fps = fps.toFixed(1);
    el.dataset.jsMs = this.jsFrameMs.toFixed(3);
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
    // Buttons give the focus back after a click, so that Space is the pause key, not "press
    // the last button again".
    const click = (id: string, f: () => void): void =>
      byId(id).addEventListener('click', (e) => {
        f();
        (e.currentTarget as HTMLElement).blur();
      });
    click('play', () => this.perform('pause'));
    click('step', () => this.perform('step'));
    click('reset', () => this.perform('reset'));
    click('follow', () => this.perform('follow'));
    click('help-button', () => this.perform('help'));
    click('delete', () => this.perform('delete'));
    click('rotate-left', () => this.perform('rotate-left'));
    click('rotate-right', () => this.perform('rotate-right'));
    click('error-close', () => clearError());
    byId<HTMLSelectElement>('speed').addEventListener('change', (e) => {
      this.clock.setTimeScale(Number((e.target as HTMLSelectElement).value));
    });
    click('add', () => {
      const shape = byId<HTMLSelectElement>('add-shape').value as 'box' | 'cylinder';
      const size = byId<HTMLSelectElement>('add-size').value as SizeClass;
      // A new obstacle goes halfway between the character and the goal, where it matters.
      const a = this.session.agent();
      const at: [number, number] = [(a.x + this.doc.goal[0]) / 2, (a.y + this.doc.goal[1]) / 2];
      if (this.setScene(addObstacle(this.doc, makeObstacle(shape, size, at)))) {
        this.#select((this.doc.obstacles?.length ?? 1) - 1);
      }
    });
    click('reshape', () => {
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
    });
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
