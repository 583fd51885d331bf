/**
 * The fuzzy engine of the core, seen through the plots' plain data types (`plots/fuzzy-view.ts`).
 * Every number comes from the core: term curves are sampled with the core's membership
 * functions, degrees, aggregates and outputs are the core's after `process()`.
 */
import type { EngineFrame, EngineShape, TermShape, VariableShape } from '../plots/fuzzy-view';
import { rawExport, unavailable } from './optional';

/** What the page expects of the `RawEngine` binding (`rust-core/wasm`). */
export interface RawEngineApi {
  free(): void;
  name(): string;
  inputCount(): number;
  outputCount(): number;
  inputName(i: number): string;
  outputName(i: number): string;
  /** `[min, max]` */
  inputRange(i: number): ArrayLike<number>;
  outputRange(i: number): ArrayLike<number>;
  inputTermNames(i: number): string[];
  outputTermNames(i: number): string[];
  inputMembership(i: number, term: number, x: number): number;
  outputMembership(o: number, term: number, x: number): number;
  setInput(i: number, value: number): void;
  process(): void;
  inputValue(i: number): number;
  output(o: number): number;
  inputTermDegrees(i: number): ArrayLike<number>;
  /** Per output term, its activation (the largest over the rules that conclude it). */
  outputTermActivations?(o: number): ArrayLike<number>;
  outputAggregateSamples(o: number): ArrayLike<number>;
  outputSamplePoints(o: number): ArrayLike<number>;
  /** Takagi-Sugeno constant term value, or NaN for a term with a curve. */
  outputTermConstant?(o: number, term: number): number;
}

type RawEngineCtor = new (fll: string) => RawEngineApi;

/** Samples per term curve drawn. */
const CURVE_SAMPLES = 121;

function sampleTerm(min: number, max: number, f: (x: number) => number): { xs: Float64Array; ys: Float64Array } {
  const xs = new Float64Array(CURVE_SAMPLES);
  const ys = new Float64Array(CURVE_SAMPLES);
  for (let k = 0; k < CURVE_SAMPLES; k++) {
    const x = min + ((max - min) * k) / (CURVE_SAMPLES - 1);
    xs[k] = x;
    const y = f(x);
    ys[k] = Number.isFinite(y) ? y : 0;
  }
  return { xs, ys };
}

export class FuzzyEngine {
  readonly shape: EngineShape;
  #raw: RawEngineApi | undefined;

  static available(): boolean {
    return rawExport('RawEngine') !== undefined;
  }

  /** Parses an FLL engine with the core; throws the core's Error naming the line. */
  constructor(fll: string) {
    const Ctor = rawExport<RawEngineCtor>('RawEngine');
    if (!Ctor) throw new Error(unavailable('RawEngine'));
    const raw = new Ctor(fll);
    this.#raw = raw;
    const variables: VariableShape[] = [];
    for (let i = 0; i < raw.inputCount(); i++) {
      const [min = 0, max = 1] = Array.from(raw.inputRange(i));
      const terms: TermShape[] = raw.inputTermNames(i).map((name, t) => ({
        name,
        curve: sampleTerm(min, max, (x) => raw.inputMembership(i, t, x)),
      }));
      variables.push({ name: raw.inputName(i), kind: 'input', min, max, terms });
    }
    for (let o = 0; o < raw.outputCount(); o++) {
      const [min = 0, max = 1] = Array.from(raw.outputRange(o));
      const terms: TermShape[] = raw.outputTermNames(o).map((name, t) => {
        const constant = raw.outputTermConstant?.(o, t);
        return constant !== undefined && Number.isFinite(constant)
          ? { name, constant, curve: { xs: [], ys: [] } }
          : { name, curve: sampleTerm(min, max, (x) => raw.outputMembership(o, t, x)) };
      });
      variables.push({ name: raw.outputName(o), kind: 'output', min, max, terms });
    }
    this.shape = { name: raw.name(), variables };
  }

  #live(): RawEngineApi {
    if (!this.#raw) throw new Error('FuzzyEngine used after dispose()');
    return this.#raw;
  }

  get inputs(): VariableShape[] {
    return this.shape.variables.filter((v) => v.kind === 'input');
  }

  /** Sets the inputs (in FLL order) and runs the core's inference. */
  evaluate(inputs: ArrayLike<number>): void {
    const raw = this.#live();
    for (let i = 0; i < raw.inputCount(); i++) raw.setInput(i, inputs[i] ?? NaN);
    raw.process();
  }

  /** What the last evaluation gave, for the plots. */
  frame(): EngineFrame {
    const raw = this.#live();
    const variables: EngineFrame['variables'] = [];
    for (let i = 0; i < raw.inputCount(); i++) variables.push({ value: raw.inputValue(i), degrees: raw.inputTermDegrees(i) });
    for (let o = 0; o < raw.outputCount(); o++) {
      const ys = raw.outputAggregateSamples(o);
      const xs = raw.outputSamplePoints(o);
      const n = raw.outputTermNames(o).length;
      variables.push({
        value: raw.output(o),
        degrees: raw.outputTermActivations?.(o) ?? new Float64Array(n),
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
