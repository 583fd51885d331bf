/**
 * What the membership plots draw, as plain data: the adapter over the core's engine
 * (`web/bridge/fuzzy-engine.ts`) fills these (their types are `web/bridge/fuzzy-shape.ts`) from
 * the core's own numbers; the plots only draw.
 */
import type { EngineFrame, EngineShape } from '../bridge/fuzzy-shape';

export type { Curve, EngineFrame, EngineShape, TermShape, VariableFrame, VariableShape } from '../bridge/fuzzy-shape';

/**
 * The masking weight between goal seeking and obstacle avoidance, if the engine has the layered
 * navigation's `mask` output (turn = mask * avoid_turn + (1 - mask) * goal_turn).
 */
export function maskingWeight(shape: EngineShape, frame: EngineFrame, outputName = 'mask'): number | undefined {
  const i = shape.variables.findIndex((v) => v.kind === 'output' && v.name === outputName);
  const value = i < 0 ? undefined : frame.variables[i]?.value;
  return value !== undefined && Number.isFinite(value) ? value : undefined;
}
