/**
 * The fuzzy planner panel: the engine the simulation runs (`public/engines/layered_nav.fll`, or
 * the text last given to `setEngine`) drawn as membership plots that follow the selected agent's
 * planner decision by decision: the engine's inputs as the core fed them, each term's degree,
 * the layers' outputs and the mask as the core computed them, the aggregated sets, the blend and
 * the command, and the rules that fired. The plots are redrawn only when the agent decides
 * again (or another agent, engine or walk is shown). Paused, the sliders try other inputs on the
 * same engine ("what if"); "Back to live" returns to the agent's decision.
 */
import { byId, setText } from './dom';
import { FuzzyEngine } from '../bridge/fuzzy-engine';
import { fetchText } from '../bridge/assets';
import type { PlannerDecision, Simulation } from '../bridge/simulation';
import type { EngineFrame } from '../plots/fuzzy-view';
import { maskingWeight } from '../plots/fuzzy-view';
import { MembershipPlots } from '../plots/membership-plots';
import { messageOf, showError } from './status';

export const ENGINE_URL = './engines/layered_nav.fll';

/** Rules listed, strongest first. */
const RULES_SHOWN = 8;

export async function loadEngineText(): Promise<string> {
  return fetchText(ENGINE_URL, 1024 * 1024);
}

/** What the panel needs of the application (`App` has these members). */
export interface FuzzyHost {
  readonly session: { readonly simulation: Simulation | undefined; readonly pureRl: unknown };
  readonly clock: { readonly paused: boolean };
  /** The agent whose planner is shown. */
  readonly selectedAgent: number;
}

/** What the plots show now: a decision of one agent of one walk, on one engine. */
interface Shown {
  sim: Simulation | undefined;
  agent: number;
  decidedAt: number;
  engine: FuzzyEngine;
}

type Mode = 'live' | 'explore' | 'engine-only';

function deg(v: number): string {
  return `${v.toFixed(1)}°`;
}

export class FuzzyPanel {
  /** The one copy of the engine's text the plots are drawn from. */
  #fll = '';
  #engine: FuzzyEngine | undefined;
  #plots: MembershipPlots | undefined;
  /** The inputs the sliders hold (the live decision's, or the user's "what if"). */
  #values: number[] = [];
  #sliders: HTMLInputElement[] = [];
  #slidersEnabled: boolean | undefined;
  #exploring = false;
  #shown: Shown | undefined;
  readonly #note = byId('plots-note');
  readonly #moment = byId('planner-moment');
  readonly #back = byId<HTMLButtonElement>('back-to-live');
  readonly #inputs = byId('engine-inputs');
  readonly #plotsBox = byId('membership-plots');
  readonly #blend = byId('planner-blend');
  readonly #rules = byId('fired-rules');

  constructor(readonly host: FuzzyHost) {
    this.#back.addEventListener('click', (e) => {
      this.backToLive();
      (e.currentTarget as HTMLElement).blur();
    });
    // Labels are measured when drawn: a panel opened after it was built measures them again.
    this.#plotsBox.closest('details')?.addEventListener('toggle', () => this.#plots?.layoutLabels());
  }

  /** The FLL text the plots are drawn from. */
  get engineText(): string {
    return this.#fll;
  }

  /** True while the sliders' "what if" inputs are shown instead of the agent's decision. */
  get exploring(): boolean {
    return this.#exploring;
  }

  /** Loads the shipped engine (the simulation's default) and plots it, unless another engine was shown meanwhile. */
  async load(): Promise<void> {
    try {
      const text = await loadEngineText();
      if (this.#fll === '') this.setEngine(text);
    } catch (e) {
      this.#note.textContent = `Membership plots unavailable: ${messageOf(e)}`;
    }
  }

  /**
   * Re-plots on the engine `fllText` (call it after the simulation took the same text). A text
   * the core refuses changes nothing and says why in the error banner; returns whether taken.
   */
  setEngine(fllText: string): boolean {
    let engine: FuzzyEngine;
    try {
      engine = new FuzzyEngine(fllText);
    } catch (e) {
      showError(`That engine was refused: ${messageOf(e)}. The plots keep ${this.#engine ? `engine ${this.#engine.shape.name}` : 'no engine'}.`);
      return false;
    }
    let plots: MembershipPlots;
    try {
      plots = new MembershipPlots(this.#plotsBox, engine.shape);
    } catch (e) {
      engine.dispose();
      if (this.#engine) this.#plots = new MembershipPlots(this.#plotsBox, this.#engine.shape);
      this.#shown = undefined;
      showError(`That engine could not be plotted: ${messageOf(e)}`);
      return false;
    }
    this.#engine?.dispose();
    this.#engine = engine;
    this.#fll = fllText;
    this.#plots = plots;
    this.#values = engine.inputs.map((v) => (v.min + v.max) / 2);
    this.#buildSliders(engine);
    this.#exploring = false;
    this.#shown = undefined;
    this.update();
    return true;
  }

  /** Each frame: redraws only when the selected agent decided again (or what is shown changed). */
  update(): void {
    const engine = this.#engine;
    if (!engine) return;
    const sim = this.host.session.simulation;
    const live = sim !== undefined && !this.host.session.pureRl;
    const paused = this.host.clock.paused;
    this.#enableSliders(!live || paused);
    if (this.#exploring) {
      if (live && !paused) this.#exploring = false;
      else return;
    }
    const agent = live ? this.host.selectedAgent : 0;
    const decidedAt = live ? sim.plannerDecidedAt(agent) : NaN;
    const s = this.#shown;
    const shownSim = live ? sim : undefined;
    if (s && s.sim === shownSim && s.agent === agent && Object.is(s.decidedAt, decidedAt) && s.engine === engine) return;
    this.#shown = { sim: shownSim, agent, decidedAt, engine };
    // A panel that cannot draw says so in the banner; the walk and the rest of the page go on.
    try {
      if (live) this.#showDecision(engine, sim, agent, decidedAt);
      else this.#showEngineOnly(engine);
    } catch (e) {
      showError(`The fuzzy planner panel could not show agent ${agent}'s decision: ${messageOf(e)}`);
    }
  }

  /** Leaves "what if" for the selected agent's last decision. */
  backToLive(): void {
    this.#exploring = false;
    this.#shown = undefined;
    this.update();
  }

  /** The selected agent's decision: the core's inputs and outputs, the page's degrees and sets. */
  #showDecision(engine: FuzzyEngine, sim: Simulation, agent: number, decidedAt: number): void {
    const inputs = sim.plannerInputs(agent);
    const outputs = sim.plannerOutputs(agent);
    const decision = sim.plannerDecision(agent);
    engine.evaluate(inputs);
    const frame = engine.frame();
    const agrees = this.#takeCoreOutputs(frame, engine.inputs.length, outputs);
    this.#draw(engine, frame);
    this.#values = Array.from(inputs);
    this.#setSliders(this.#values);
    const when = Number.isFinite(decidedAt) ? `decision at t = ${decidedAt.toFixed(2)} s` : 'walking its first interval, before its first decision';
    this.#caption(`agent ${agent} · ${when}`, 'live', agent, decidedAt);
    setText(this.#blend, Number.isFinite(decidedAt) && decision ? blendOfDecision(decision) : '');
    this.#setBlendData(decision?.mask ?? NaN, decision?.turnDeg ?? NaN, decision?.speedMps ?? NaN);
    setText(
      this.#note,
      agrees
        ? `Engine ${engine.shape.name}: the inputs and outputs are the core's at the decision; the page's copy of the engine, evaluated on the same inputs, shades the degrees and the sets and lists the rules. Pause to try other inputs. Click an agent to show its planner.`
        : `The simulation's engine gives other outputs than engine ${engine.shape.name} plotted here: the values marked are the core's, the shading and the rules the plotted engine's.`,
    );
  }

  /** Puts the core's outputs into `frame`; true when the page's evaluation gave the same bits. */
  #takeCoreOutputs(frame: EngineFrame, inputCount: number, outputs: Float64Array): boolean {
    let agrees = outputs.length === frame.variables.length - inputCount;
    outputs.forEach((v, o) => {
      const f = frame.variables[inputCount + o];
      if (!f) return;
      if (!Object.is(f.value, v)) agrees = false;
      f.value = v;
    });
    return agrees;
  }

  /** No fuzzy planner walks (the point agent, or the pure-RL baseline): the sliders try the engine. */
  #showEngineOnly(engine: FuzzyEngine): void {
    const why = this.host.session.simulation
      ? 'The pure-RL baseline chooses the intervals itself, without the fuzzy planner: the sliders try the engine.'
      : 'The point agent walks straight to its goal while the character loads: the sliders try the engine.';
    this.#evaluateSliders(engine);
    this.#caption('engine only', 'engine-only', -1, NaN);
    setText(this.#note, `Engine ${engine.shape.name}. ${why}`);
  }

  /** "What if": the sliders' inputs on the engine (paused). */
  #explore(engine: FuzzyEngine): void {
    this.#exploring = true;
    this.#evaluateSliders(engine);
    const s = this.#shown;
    const from = s && s.sim && Number.isFinite(s.decidedAt) ? ` (agent ${s.agent} decided at t = ${s.decidedAt.toFixed(2)} s)` : '';
    this.#caption(`what if: your inputs${from}`, 'explore', s?.agent ?? -1, s?.decidedAt ?? NaN);
    setText(this.#note, `Engine ${engine.shape.name} on the inputs of the sliders. The walk goes on from the agent's own decision.`);
  }

  #evaluateSliders(engine: FuzzyEngine): void {
    engine.evaluate(this.#values);
    const frame = engine.frame();
    this.#draw(engine, frame);
    const mask = maskingWeight(engine.shape, frame);
    const out = (name: string): number => {
      const i = engine.shape.variables.findIndex((v) => v.kind === 'output' && v.name === name);
      return frame.variables[i]?.value ?? NaN;
    };
    const goal = out('goal_turn');
    const avoid = out('avoid_turn');
    const turn = mask === undefined ? out('turn') : mask * avoid + (1 - mask) * goal;
    setText(this.#blend, mask === undefined ? '' : `the layers' blend: ${blendText(mask, avoid, goal)}`);
    this.#setBlendData(mask ?? NaN, turn, out('speed'));
  }

  #draw(engine: FuzzyEngine, frame: EngineFrame): void {
    this.#plots?.update(frame);
    const fired = engine.firedRules().slice(0, RULES_SHOWN);
    this.#rules.replaceChildren(
      ...fired.map((r) => {
        const item = document.createElement('li');
        const degree = document.createElement('span');
        degree.className = 'activation';
        degree.textContent = r.activation.toFixed(2);
        const text = document.createElement('span');
        text.textContent = r.text.replace(/^if /, '');
        item.append(degree, text);
        return item;
      }),
    );
  }

  #caption(text: string, mode: Mode, agent: number, decidedAt: number): void {
    setText(this.#moment, text);
    this.#moment.dataset.mode = mode;
    this.#moment.dataset.agent = String(agent);
    this.#moment.dataset.decidedAt = String(decidedAt);
    this.#back.hidden = mode !== 'explore';
  }

  #setBlendData(mask: number, turn: number, speed: number): void {
    this.#blend.dataset.mask = String(mask);
    this.#blend.dataset.turn = String(turn);
    this.#blend.dataset.speed = String(speed);
  }

  #buildSliders(engine: FuzzyEngine): void {
    this.#sliders = engine.inputs.map((v, i) => {
      const slider = document.createElement('input');
      slider.type = 'range';
      slider.min = String(v.min);
      slider.max = String(v.max);
      slider.step = String((v.max - v.min) / 200);
      slider.value = String(this.#values[i]);
      slider.dataset.input = v.name;
      slider.addEventListener('input', () => {
        this.#values[i] = Number(slider.value);
        if (this.#engine === engine) this.#explore(engine);
      });
      return slider;
    });
    this.#inputs.replaceChildren(
      ...engine.inputs.map((v, i) => {
        const label = document.createElement('label');
        label.className = 'slider';
        const name = document.createElement('span');
        name.textContent = v.name;
        label.append(name, this.#sliders[i]!);
        return label;
      }),
    );
    this.#slidersEnabled = undefined;
  }

  #setSliders(values: ArrayLike<number>): void {
    this.#sliders.forEach((s, i) => {
      const v = values[i];
      if (v !== undefined && Number.isFinite(v)) s.value = String(v);
    });
  }

  /** The sliders move while the walk is paused (or when no fuzzy planner walks). */
  #enableSliders(enabled: boolean): void {
    if (enabled === this.#slidersEnabled) return;
    this.#slidersEnabled = enabled;
    for (const s of this.#sliders) {
      s.disabled = !enabled;
      s.title = enabled ? 'try another input' : 'pause to try other inputs';
    }
  }
}

function blendText(mask: number, avoid: number, goal: number): string {
  return `turn = ${mask.toFixed(2)} × avoid ${deg(avoid)} + ${(1 - mask).toFixed(2)} × goal ${deg(goal)} = ${deg(mask * avoid + (1 - mask) * goal)}`;
}

/** The decision in words: the layers' blend, then the command the agent was given. */
function blendOfDecision(d: PlannerDecision): string {
  const blend = Number.isFinite(d.mask) ? `${blendText(d.mask, d.avoidTurnDeg, d.goalTurnDeg)}; ` : '';
  const escape = d.wallFollowing ? 'the wall-following escape overrode the layers; ' : '';
  return `${blend}${escape}command: turn ${deg(d.turnDeg)}, speed ${d.speedMps.toFixed(2)} m/s (speed layer ${d.layerSpeedMps.toFixed(2)} m/s, limited to what the character can turn and stop at)`;
}

/** Builds the panel for `host` and loads the shipped engine into it. */
/** The panel, on `engineText` (a shared link's engine) or else the shipped engine. */
export function wireFuzzyPanel(host: FuzzyHost, engineText?: string): FuzzyPanel {
  const panel = new FuzzyPanel(host);
  if (engineText === undefined) void panel.load();
  else panel.setEngine(engineText);
  return panel;
}
