/**
 * Planner selection (fuzzy+RL | pure-RL | compare), the fuzzy+RL walk's planner choice (the
 * paper's system as described or Stride's walk, each helper, the chooser: the scene document's
 * `planner` choice, so share links carry it) and the crowd control. The pure-RL baseline
 * is trained per density (`stride train-pure-rl`, see docs/pure-rl.md): one small pretrained
 * planner per density ships in `public/planners/`, fetched when first needed and checked by the
 * core against the walking character's database; when none fits (another character, a rebuilt
 * database) one is trained in a Web Worker. The crowd goes into the scene document, so
 * share links carry it.
 */
import { byId } from './dom';
import { fetchText } from '../bridge/assets';
import { PureRlPlanner, type WalkingCharacter } from '../bridge/simulation';
import { withCrowd, MAX_CROWD } from '../scene-doc/crowd-layout';
import type { SceneDoc } from '../share/scene-doc';
import { DENSITIES } from './presets';
import { describeChoice, plannerChoiceOf, systemDefaults, withPlannerChoice, type PlannerChoice } from '../scene-doc/planner-choice';
import type { ChooserName, PlannerSystemName } from '../share/scene-doc';
import { trainPureRlInWorker } from '../policy/pure-rl-training';
import type { PlannerMode } from '../sim/planner-mode';
import { messageOf, showError } from './status';
import type { SceneHost } from './scene-host';

export type Density = (typeof DENSITIES)[number];
/** Largest planner file read, bytes. */
const MAX_PLANNER_BYTES = 32 * 1024 * 1024;

export const plannerUrl = (density: Density): string => `./planners/pure-rl-${density}.json`;

/**
 * The density a scene looks like by its obstacle count: the generator's 8 / 16 / 28 obstacles
 * in a 20 m square; the nearest of the three.
 */
export function densityOf(doc: SceneDoc): Density {
  const n = doc.obstacles?.length ?? 0;
  if (n <= 12) return 'sparse';
  if (n <= 22) return 'semi-cluttered';
  return 'cluttered';
}

/**
 * The pure-RL planners loaded, per character and density (a planner belongs to one database),
 * and how each was made when it was not the shipped file. One per planner panel.
 */
class PureRlPlanners {
  #byCharacter = new WeakMap<WalkingCharacter, Map<Density, Promise<PureRlPlanner>>>();
  #trainedNotes = new WeakMap<PureRlPlanner, string>();

  /** How `planner` was made, when it was not the shipped file. */
  trainedNote(planner: PureRlPlanner): string | undefined {
    return this.#trainedNotes.get(planner);
  }

  /** The planner for `character` and `density`, loaded or trained once (a failure is not kept). */
  for(character: WalkingCharacter, density: Density, say: (text: string) => void): Promise<PureRlPlanner> {
    let byDensity = this.#byCharacter.get(character);
    if (!byDensity) this.#byCharacter.set(character, (byDensity = new Map()));
    let planner = byDensity.get(density);
    if (!planner) {
      planner = this.#loadOrTrain(character, density, say);
      // A failure is not kept: the next try starts again.
      planner.catch(() => byDensity.delete(density));
      byDensity.set(density, planner);
    }
    return planner;
  }

  /**
   * The shipped planner for `density` when it fits the character's database; otherwise (another
   * character, a rebuilt database, a missing file) one trained in a Web Worker with the same
   * episodes and seed as the shipped ones. `say` tells the user what is happening.
   */
  async #loadOrTrain(character: WalkingCharacter, density: Density, say: (text: string) => void): Promise<PureRlPlanner> {
    let why: string;
    try {
      return new PureRlPlanner(await fetchText(plannerUrl(density), MAX_PLANNER_BYTES), character);
    } catch (e) {
      why = messageOf(e);
    }
    say(`No shipped pure-RL planner fits this character (${why}): training one for ${density} layouts in the page…`);
    const { plannerJson, seconds } = await trainPureRlInWorker(character.databaseJson(), density);
    const planner = new PureRlPlanner(plannerJson, character);
    this.#trainedNotes.set(planner, `trained in the page in ${seconds.toFixed(1)} s`);
    return planner;
  }
}

/** What the planner panel needs of the application. */
export interface PlannerHost extends SceneHost {
  readonly session: { readonly character: WalkingCharacter | undefined };
  readonly plannerMode: PlannerMode;
  readonly pureRlPlanner: PureRlPlanner | undefined;
  /** Walks agent 0 with `mode` (see `App.setPlannerMode`); throws, changing nothing, on a refusal. */
  setPlannerMode(mode: PlannerMode, planner?: PureRlPlanner): void;
  /** Called when a new scene replaced the old one. */
  readonly afterSceneRestart: (() => void)[];
  /** Called each frame after the core stepped. */
  readonly afterStep: (() => void)[];
  readonly crowd: { readonly skinnedCount: number; readonly instancedCount: number };
}

function describe(app: PlannerHost, planners: PureRlPlanners): string {
  const p = app.pureRlPlanner;
  if (app.plannerMode === 'fuzzy' || !p) return 'fuzzy+RL: the layered fuzzy planner commands, the learned policy picks the intervals.';
  const made = planners.trainedNote(p);
  const what = `pure-RL trained on ${p.density} layouts (state of ${p.stateParameters} parameters, ${p.tableEntries} table rows${made ? `, ${made}` : ''})`;
  return app.plannerMode === 'compare' ? `Compare: fuzzy+RL (the character) and ${what} (the orange ghost) on the same scene.` : `${what}.`;
}

/**
 * The planner choice: the scene's `planner` fields, shown by the controls and changed by them.
 * A change starts the walk again (the core builds it anew with the choice's settings, the same
 * mapping as `stride experiment`'s configurations); a new scene (preset, link, file) brings its own.
 */
function wirePlannerChoice(app: PlannerHost): void {
  const system = byId<HTMLSelectElement>('planner-system');
  const chooser = byId<HTMLSelectElement>('planner-chooser');
  const field = byId<HTMLInputElement>('planner-field');
  const lookahead = byId<HTMLInputElement>('planner-lookahead');
  const progress = byId<HTMLInputElement>('planner-progress');
  const note = byId('planner-choice-note');
  const show = (c: PlannerChoice): void => {
    system.value = c.system;
    chooser.value = c.chooser;
    field.checked = c.navigation_field;
    lookahead.checked = c.lookahead;
    progress.checked = c.progress_choice;
    note.textContent = describeChoice(c);
  };
  const choose = (c: PlannerChoice): void => {
    if (!app.setScene(withPlannerChoice(app.doc, c), { restart: true })) show(plannerChoiceOf(app.doc));
    else show(c);
  };
  const fromControls = (): PlannerChoice => ({
    system: system.value as PlannerSystemName,
    navigation_field: field.checked,
    lookahead: lookahead.checked,
    progress_choice: progress.checked,
    chooser: chooser.value as ChooserName,
  });
  // Another system brings its own helpers (the chooser stays).
  system.addEventListener('change', () => choose({ ...systemDefaults(system.value as PlannerSystemName), chooser: chooser.value as ChooserName }));
  for (const control of [chooser, field, lookahead, progress]) control.addEventListener('change', () => choose(fromControls()));
  show(plannerChoiceOf(app.doc));
  app.afterSceneRestart.push(() => show(plannerChoiceOf(app.doc)));
}

export function wirePlannerPanel(app: PlannerHost): void {
  wirePlannerChoice(app);
  const mode = byId<HTMLSelectElement>('planner-mode');
  const density = byId<HTMLSelectElement>('planner-density');
  const note = byId('planner-note');
  const planners = new PureRlPlanners();
  note.textContent = describe(app, planners);
  /** Last request wins: a slow fetch for an older choice does not override a newer one. */
  let request = 0;
  let loading = false;
  const apply = async (): Promise<void> => {
    const wanted = mode.value as PlannerMode;
    const mine = ++request;
    try {
      if (wanted === 'fuzzy') {
        app.setPlannerMode('fuzzy');
      } else {
        const character = app.session.character;
        if (!character) throw new Error('the pure-RL baseline drives the character, which is still loading its database and policy');
        const d = density.value === 'auto' ? densityOf(app.doc) : (density.value as Density);
        note.textContent = `loading the pure-RL planner for ${d} layouts…`;
        loading = true;
        const planner = await planners.for(character, d, (text) => {
          if (mine === request) note.textContent = text;
        }).finally(() => (loading = false));
        if (mine !== request) return;
        app.setPlannerMode(wanted, planner);
      }
    } catch (e) {
      if (mine !== request) return;
      showError(`The pure-RL baseline could not be used: ${messageOf(e)}. Staying with ${app.plannerMode}.`);
      mode.value = app.plannerMode;
    }
    note.textContent = describe(app, planners);
  };
  mode.addEventListener('change', () => void apply());
  density.addEventListener('change', () => {
    if (app.plannerMode !== 'fuzzy') void apply();
  });
  // A new scene of another density gets the planner trained for it (with "auto").
  app.afterSceneRestart.push(() => {
    if (app.plannerMode !== 'fuzzy' && density.value === 'auto' && app.pureRlPlanner?.density !== densityOf(app.doc)) void apply();
  });
  // Another character resets the planner to fuzzy+RL (the shipped baselines fit the default one).
  app.afterStep.push(() => {
    if (!loading && mode.value !== app.plannerMode) {
      mode.value = app.plannerMode;
      note.textContent = describe(app, planners);
    }
  });

  const count = byId<HTMLInputElement>('crowd-count');
  const seed = byId<HTMLInputElement>('crowd-seed');
  const crowdNote = byId('crowd-note');
  count.max = String(MAX_CROWD);
  byId('crowd-add').addEventListener('click', (e) => {
    (e.currentTarget as HTMLElement).blur();
    const n = Math.max(0, Math.min(MAX_CROWD, Math.floor(Number(count.value) || 0)));
    const next = withCrowd(app.doc, n, Math.max(0, Math.floor(Number(seed.value) || 0)));
    if (!app.setScene(next)) return;
    const placed = next.agents?.length ?? 0;
    crowdNote.textContent =
      n === 0
        ? 'no crowd'
        : `${placed} more agents${placed < n ? ` (no room for ${n - placed} more)` : ''}: ${app.crowd.skinnedCount} skinned, ${app.crowd.instancedCount} instanced (more skinned when frames are fast).`;
  });
}
