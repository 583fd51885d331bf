/**
 * The plain data the adapter over the core's fuzzy engine (`FuzzyEngine`) gives and the
 * membership plots (`web/plots/`) draw: every number in them is the core's own.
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
