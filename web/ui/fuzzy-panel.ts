/**
 * The fuzzy planner panel: the core's engine (`public/engines/layered_nav.fll`) drawn as
 * membership plots. Until the simulation binding reports the planner's live inputs, the inputs
 * are set with sliders here and the core evaluates the engine on them.
 */
import { byId } from './dom';
import { FuzzyEngine } from '../bridge/fuzzy-engine';
import { MembershipPlots } from '../plots/membership-plots';
import { fetchText } from '../bridge/assets';
import { messageOf } from './status';

export const ENGINE_URL = './engines/layered_nav.fll';

export async function loadEngineText(): Promise<string> {
  return fetchText(ENGINE_URL, 1024 * 1024);
}

function inputSliders(engine: FuzzyEngine, values: number[], onChange: () => void): HTMLElement[] {
  return engine.inputs.map((v, i) => {
    const label = document.createElement('label');
    label.className = 'slider';
    const name = document.createElement('span');
    name.textContent = v.name;
    const slider = document.createElement('input');
    slider.type = 'range';
    slider.min = String(v.min);
    slider.max = String(v.max);
    slider.step = String((v.max - v.min) / 200);
    slider.value = String(values[i]);
    slider.addEventListener('input', () => {
      values[i] = Number(slider.value);
      onChange();
    });
    label.append(name, slider);
    return label;
  });
}

/** The rules that fired, strongest first (the core's texts and activations). */
function showFiredRules(list: HTMLElement, engine: FuzzyEngine): void {
  const fired = engine.firedRules().slice(0, 8);
  list.replaceChildren(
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

/** Bumped by each engine shown, so that a slower load cannot draw over a newer engine. */
let shown = 0;

/** Draws the engine `fll` (the one in force after an edit) in the panel, at once. */
export function showEngineInPanel(fll: string): void {
  shown++;
  drawEngine(fll);
}

/** The engine drawn (freed when another replaces it). */
let drawn: FuzzyEngine | undefined;

function drawEngine(fll: string): void {
  const engine = new FuzzyEngine(fll);
  drawn?.dispose();
  drawn = engine;
  const plots = new MembershipPlots(byId('membership-plots'), engine.shape);
  // Start the explorer in the middle of each input's range.
  const values = engine.inputs.map((v) => (v.min + v.max) / 2);
  const rules = byId('fired-rules');
  const redraw = (): void => {
    engine.evaluate(values);
    plots.update(engine.frame());
    showFiredRules(rules, engine);
  };
  byId('engine-inputs').replaceChildren(...inputSliders(engine, values, redraw));
  byId('plots-note').textContent = `Engine ${engine.shape.name}, evaluated by the core. Inputs set by the sliders until the simulation binding reports the planner's own.`;
  redraw();
}

/** Draws `engineText` (the shipped engine unless a link carried another) once it is there. */
export function wireFuzzyPanel(engineText: Promise<string> = loadEngineText()): void {
  const note = byId('plots-note');
  const at = shown;
  engineText
    .then((fll) => {
      if (at === shown) drawEngine(fll);
    })
    .catch((e: unknown) => {
      note.textContent = `Membership plots unavailable: ${messageOf(e)}`;
    });
}
