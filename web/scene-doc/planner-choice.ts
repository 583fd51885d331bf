/**
 * The planner choice of a scene document (`planner.system`, `navigation_field`, `lookahead`,
 * `progress_choice`, `chooser`): read with the core's defaults (`scene/planner_choice.rs`:
 * absent is Stride's walk; the helpers default to on for `stride`, off for `paper`) and written
 * back with only what differs from them, so an untouched scene's link stays as it was. What a
 * choice means for the walk is the core's alone (`sim/planner_choice.rs`, the same mapping
 * `stride experiment`'s configurations use).
 */
import { cloneScene, type ChooserName, type PlannerSettingsDoc, type PlannerSystemName, type SceneDoc } from '../share/scene-doc';

export interface PlannerChoice {
  system: PlannerSystemName;
  navigation_field: boolean;
  lookahead: boolean;
  progress_choice: boolean;
  chooser: ChooserName;
}

const HELPERS = ['navigation_field', 'lookahead', 'progress_choice'] as const;

/** `system` with its own defaults: every helper for Stride's walk, none for the paper's, the policy choosing. */
export function systemDefaults(system: PlannerSystemName): PlannerChoice {
  const on = system === 'stride';
  return { system, navigation_field: on, lookahead: on, progress_choice: on, chooser: 'policy' };
}

/** The choice `doc` walks with. */
export function plannerChoiceOf(doc: SceneDoc): PlannerChoice {
  const p = doc.planner ?? {};
  const d = systemDefaults(p.system ?? 'stride');
  return {
    system: d.system,
    navigation_field: p.navigation_field ?? d.navigation_field,
    lookahead: p.lookahead ?? d.lookahead,
    progress_choice: p.progress_choice ?? d.progress_choice,
    chooser: p.chooser ?? d.chooser,
  };
}

/** `doc` walking with `choice` (its other planner settings kept); no `planner` left when nothing remains in it. */
export function withPlannerChoice(doc: SceneDoc, choice: PlannerChoice): SceneDoc {
  const next = cloneScene(doc);
  const planner: PlannerSettingsDoc = { ...next.planner };
  delete planner.system;
  delete planner.chooser;
  for (const h of HELPERS) delete planner[h];
  const d = systemDefaults(choice.system);
  if (choice.system !== 'stride') planner.system = choice.system;
  for (const h of HELPERS) if (choice[h] !== d[h]) planner[h] = choice[h];
  if (choice.chooser !== d.chooser) planner.chooser = choice.chooser;
  if (Object.keys(planner).length === 0) delete next.planner;
  else next.planner = planner;
  return next;
}

/** The choice in words (the planner panel's note). */
export function describeChoice(c: PlannerChoice): string {
  const base = c.system === 'paper' ? "The paper's system as described (obstacle distances unstretched, obstacles inflated by 0.5 m)" : "Stride's walk";
  const helpers = [
    c.navigation_field ? 'aims down the navigation field' : 'aims at the goal itself',
    c.lookahead ? 'the look-ahead overrides a choice that runs into something' : 'no safety override',
    c.progress_choice ? (c.navigation_field ? 'the progress choice after 3 s without progress' : 'the progress choice (idle: it reads the field)') : 'no progress choice',
  ];
  if (c.system === 'paper' && !c.lookahead && !c.progress_choice) helpers.push('no look-ahead at all (no arrival choice)');
  const chooser = c.chooser === 'policy' ? 'the learned policy picks the intervals' : c.chooser === 'greedy' ? 'the greedy task choice picks the intervals' : 'a random neighbour is played';
  return `${base}: ${helpers.join('; ')}; ${chooser}.`;
}
