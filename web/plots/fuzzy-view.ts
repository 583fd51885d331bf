/**
 * What the membership plots draw, as plain data: the adapter over the core's engine
 * (`web/bridge/fuzzy-engine.ts`) fills these from the core's own numbers; the plots only draw.
 */

/** A sampled curve: `ys[i]` is the membership at `xs[i]`. */
export interface Curve {
  xs: ArrayLike<number>;
  ys: ArrayLike<number>;
}

export interface TermShape {
  name: string;
  /** The membership function sampled over the variable's range. */
  curve: Curve;
  /** Takagi-Sugeno constant terms are a value, not a curve: drawn as a spike there. */
  constant?: number;
}

export interface VariableShape {
  name: string;
  kind: 'input' | 'output';
  min: number;
  max: number;
  terms: TermShape[];
}

/** The parts of an engine that do not change from one evaluation to the next. */
export interface EngineShape {
  name: string;
  variables: VariableShape[];
}

export interface VariableFrame {
  /** The input's current value, or the output's defuzzified value (NaN: no value). */
  value: number;
  /** Per term, in the shape's order: the input's membership degree, or the output term's activation. */
  degrees: ArrayLike<number>;
  /** Outputs: the aggregated fuzzy set, sampled (absent for Takagi-Sugeno outputs). */
  aggregate?: Curve;
}

/** One evaluation: per variable, in the shape's order. */
export interface EngineFrame {
  variables: VariableFrame[];
}

/**
 * The masking weight between goal seeking and obstacle avoidance, if the engine has the layered
 * navigation's `mask` output (turn = mask * avoid_turn + (1 - mask) * goal_turn).
 */
export function maskingWeight(shape: EngineShape, frame: EngineFrame, outputName = 'mask'): number | undefined {
  const i = shape.variables.findIndex((v) => v.kind === 'output' && v.name === outputName);
  const value = i < 0 ? undefined : frame.variables[i]?.value;
  return value !== undefined && Number.isFinite(value) ? value : undefined;
}
