/**
 * The fuzzy engine of the core (`RawEngine`, typed by the generated bindings), seen through the
 * plots' plain data types (`fuzzy-shape.ts`).
 * Every number comes from the core: term curves are sampled with the core's membership
 * functions, degrees, aggregates and outputs are the core's after `process()`.
 */
import { RawEngine } from '../wasm-pkg/stride_wasm.js';
import type { EngineFrame, EngineShape, TermShape, VariableShape } from './fuzzy-shape';

/** Samples per term curve drawn. */
const CURVE_SAMPLES = 121;

/** The x of each of `curve`'s samples, as the core spaces them (ends included). */
function samplePoints(min: number, max: number, n: number): Float64Array {
  const xs = new Float64Array(n);
  for (let k = 0; k < n; k++) xs[k] = n === 1 ? min : min + ((max - min) * k) / (n - 1);
  return xs;
}

/** A sampled curve that is the same everywhere (fuzzylite's Constant term returns its value). */
function flatValue(ys: ArrayLike<number>): number | undefined {
  if (ys.length === 0) return undefined;
  const y0 = ys[0]!;
  for (let k = 1; k < ys.length; k++) if (ys[k] !== y0) return undefined;
  return y0;
}

/** A rule and how strongly it fired in the last evaluation. */
export interface RuleActivation {
  text: string;
  activation: number;
}

export class FuzzyEngine {
  readonly shape: EngineShape;
  readonly ruleTexts: string[];
  #inputs: Float64Array = new Float64Array(0);
  #raw: RawEngine | undefined;

  /** Parses an FLL engine with the core; throws the core's Error naming the line. */
  constructor(fll: string) {
    const raw = new RawEngine(fll);
    this.#raw = raw;
    const variables: VariableShape[] = [];
    for (let i = 0; i < raw.inputCount(); i++) {
      const [min = 0, max = 1] = Array.from(raw.inputRange(i));
      const xs = samplePoints(min, max, CURVE_SAMPLES);
      const terms: TermShape[] = raw.inputTermNames(i).map((name, t) => ({
        name,
        curve: { xs, ys: raw.inputTermCurve(i, t, CURVE_SAMPLES) },
      }));
      variables.push({ name: raw.inputName(i), kind: 'input', min, max, terms });
    }
    // Evaluated once so that an output's kind shows: Takagi-Sugeno outputs have no aggregate.
    raw.setInputs(new Float64Array(raw.inputCount()).fill(NaN));
    raw.process();
    for (let o = 0; o < raw.outputCount(); o++) {
      const [min = 0, max = 1] = Array.from(raw.outputRange(o));
      const xs = samplePoints(min, max, CURVE_SAMPLES);
      const takagiSugeno = raw.outputSamplePoints(o).length === 0;
      const terms: TermShape[] = raw.outputTermNames(o).map((name, t) => {
        const ys = raw.outputTermCurve(o, t, CURVE_SAMPLES);
        const constant = takagiSugeno ? flatValue(ys) : undefined;
        return constant !== undefined ? { name, constant, curve: { xs: [], ys: [] } } : { name, curve: { xs, ys } };
      });
      variables.push({ name: raw.outputName(o), kind: 'output', min, max, terms });
    }
    this.shape = { name: raw.name(), variables };
    this.ruleTexts = raw.ruleTexts();
  }

  #live(): RawEngine {
    if (!this.#raw) throw new Error('FuzzyEngine used after dispose()');
    return this.#raw;
  }

  get inputs(): VariableShape[] {
    return this.shape.variables.filter((v) => v.kind === 'input');
  }

  /** Sets the inputs (in FLL order) and runs the core's inference. */
  evaluate(inputs: ArrayLike<number>): void {
    const raw = this.#live();
    this.#inputs = Float64Array.from({ length: raw.inputCount() }, (_, i) => inputs[i] ?? NaN);
    raw.setInputs(this.#inputs);
    raw.process();
  }

  /** The rules of the last evaluation, strongest first, those that fired at all. */
  firedRules(): RuleActivation[] {
    const activations = this.#live().ruleActivations();
    return this.ruleTexts
      .map((text, i) => ({ text, activation: activations[i] ?? 0 }))
      .filter((r) => r.activation > 0)
      .sort((a, b) => b.activation - a.activation);
  }

  /** What the last evaluation gave, for the plots. */
  frame(): EngineFrame {
    const raw = this.#live();
    const variables: EngineFrame['variables'] = [];
    // The input values are the ones set (the binding has no getter; the plot clamps to the range
    // as the engine's lock-range does).
    for (let i = 0; i < raw.inputCount(); i++) variables.push({ value: this.#inputs[i] ?? NaN, degrees: raw.inputTermDegrees(i) });
    for (let o = 0; o < raw.outputCount(); o++) {
      const ys = raw.outputAggregateSamples(o);
      const xs = raw.outputSamplePoints(o);
      variables.push({
        value: raw.output(o),
        // Per-term output activations are not exposed: the aggregate (Mamdani) and the fired
        // rules show them instead.
        degrees: [],
        ...(ys.length > 0 && xs.length === ys.length ? { aggregate: { xs, ys } } : {}),
      });
    }
    return { variables };
  }

  dispose(): void {
    this.#raw?.free();
    this.#raw = undefined;
  }
}
