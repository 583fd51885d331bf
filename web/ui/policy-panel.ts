/**
 * Policies: the default one on start, another from the file input, a drop on the page, or
 * `?policy=URL`. A bad one is refused with the banner and the previous stays active.
 * Training in the page runs the core's trainer in a Web Worker, with a progress bar and the
 * live learning curve; the result becomes the active policy and can be downloaded.
 */
import { byId, download, tableRow } from './dom';
import { LearningCurvePlot } from '../plots/learning-curve';
import { fetchText } from '../bridge/assets';
import type { PolicyState } from '../policy/policy-state';
import type { TrainMessage, TrainRequest } from '../policy/train-protocol';
import { messageOf, showError } from './status';

export const DEFAULT_POLICY_URL = './policies/default-policy.json';
export const DEFAULT_DB_URL = './motion/default-db.json';
/** Largest database read, bytes. */
const MAX_DB_BYTES = 64 * 1024 * 1024;

/**
 * Makes `json` the motion database policies are checked against and trained on (the default
 * one, or one the core built from the user's character). The active policy was for the old
 * database, so it is dropped.
 */
export function setMotionDatabase(policies: PolicyState, json: string, label: string): void {
  policies.setDatabase(json);
  syncEvaluateButton(policies);
  byId('policy-note').textContent = `motion database: ${label}; ${describeActive(policies)} (train one, or load one made for it)`;
}

/**
 * An imported character's database and the policy trained for it, together (the character
 * walks with them): the note names both. Returns whether the core took the policy.
 */
export function setImportedCharacter(policies: PolicyState, dbJson: string, dbLabel: string, policyJson: string, policyLabel: string): boolean {
  setMotionDatabase(policies, dbJson, dbLabel);
  const ok = offerPolicy(policies, policyJson, policyLabel);
  if (ok) byId('policy-note').textContent = `motion database: ${dbLabel}; ${describeActive(policies)}`;
  return ok;
}

/** Held-out command sequences for the in-page evaluation (small: it runs on the page's thread). */
const EVAL_SEQUENCES = 20;

function syncEvaluateButton(policies: PolicyState): void {
  const button = byId<HTMLButtonElement>('evaluate');
  button.disabled = policies.active === undefined;
  button.title = policies.active ? `the core runs ${EVAL_SEQUENCES} held-out command sequences` : 'needs an active policy';
}

/** The core's evaluation of the active policy against the three baselines, as a table (text only). */
function showEvaluation(json: string): void {
  const report = JSON.parse(json) as Record<string, Record<string, number>>;
  const columns = ['score', 'heading_error_deg', 'speed_error_mps', 'transition_cost'];
  byId('evaluation').replaceChildren(
    tableRow(['', 'score', 'heading °', 'speed m/s', 'cost'], true),
    ...Object.entries(report).map(([name, m]) => tableRow([name, ...columns.map((c) => (typeof m[c] === 'number' ? m[c].toFixed(3) : '—'))])),
  );
}

function describeActive(policies: PolicyState): string {
  const active = policies.active;
  return active ? `active policy: ${active.label} (${active.raw.intervals()} intervals)` : 'no policy active';
}

/** Tries a policy text; on success it becomes the active one. */
export function offerPolicy(policies: PolicyState, text: string, label: string): boolean {
  const note = byId('policy-note');
  try {
    policies.offer(text, label);
    note.textContent = describeActive(policies);
    byId('evaluation').replaceChildren();
    syncEvaluateButton(policies);
    return true;
  } catch (e) {
    const active = policies.active;
    showError(`${messageOf(e)}. ${active ? `The previous policy (${active.label}) stays active.` : 'No policy is active.'}`);
    note.textContent = describeActive(policies);
    return false;
  }
}

async function fetchPolicy(policies: PolicyState, url: string, quietIfMissing: boolean): Promise<void> {
  let text: string;
  try {
    text = await fetchText(url, MAX_DB_BYTES);
  } catch (e) {
    if (!quietIfMissing) showError(`The policy at ${url} could not be fetched: ${messageOf(e)}`);
    return;
  }
  offerPolicy(policies, text, url);
}

function wireTraining(policies: PolicyState): void {
  const train = byId<HTMLButtonElement>('train');
  const progress = byId<HTMLProgressElement>('train-progress');
  const save = byId<HTMLButtonElement>('train-download');
  const curve = new LearningCurvePlot(byId('learning-curve') as unknown as SVGSVGElement);
  curve.update([]);
  let trained: string | undefined;
  save.addEventListener('click', () => trained && download('stride-policy.json', trained));
  train.addEventListener('click', () => {
    const dbJson = policies.dbJson;
    if (dbJson === undefined) {
      showError('Training needs a motion database: public/motion/default-db.json is not loaded.');
      return;
    }
    train.disabled = true;
    save.disabled = true;
    progress.value = 0;
    const worker = new Worker(new URL('../policy/train-worker.ts', import.meta.url), { type: 'module' });
    worker.addEventListener('message', (e: MessageEvent<TrainMessage>) => {
      const m = e.data;
      if (m.type === 'progress') {
        progress.value = m.fraction;
        curve.update(m.curve);
        byId('policy-note').textContent = `training: episode ${m.episodesDone} of ${m.episodesTotal}`;
        return;
      }
      worker.terminate();
      train.disabled = false;
      if (m.type === 'error') {
        showError(`Training failed: ${m.message}`);
        return;
      }
      progress.value = 1;
      curve.update(m.curve);
      trained = m.policyJson;
      save.disabled = false;
      if (offerPolicy(policies, m.policyJson, `trained in the page (${m.seconds.toFixed(1)} s)`)) byId('policy-note').textContent = describeActive(policies);
    });
    const whole = (id: string): number => Math.max(0, Math.floor(Number(byId<HTMLInputElement>(id).value) || 0));
    // Episodes 0: the core's default (what `stride train` uses).
    const request: TrainRequest = { type: 'train', dbJson, seed: whole('train-seed'), episodes: whole('train-episodes'), algorithm: byId<HTMLSelectElement>('train-algorithm').value === 'q' ? 'q' : 'sarsa' };
    worker.postMessage(request);
  });
}

/** The policy panel over the application's `policies`. */
export function wirePolicyPanel(policies: PolicyState): void {
  const note = byId('policy-note');
  byId('evaluate').addEventListener('click', () => {
    const active = policies.active;
    if (!active) return;
    try {
      showEvaluation(active.raw.evaluate(EVAL_SEQUENCES));
    } catch (e) {
      showError(`The evaluation failed: ${messageOf(e)}`);
    }
  });
  wireTraining(policies);
  byId<HTMLInputElement>('policy-file').addEventListener('change', async (e) => {
    const input = e.target as HTMLInputElement;
    const file = input.files?.[0];
    if (file) offerPolicy(policies, await file.text(), file.name);
    input.value = '';
  });
  const fromQuery = new URLSearchParams(location.search).get('policy');
  // The database first: a policy is checked against the database it was trained on.
  void fetchText(DEFAULT_DB_URL, MAX_DB_BYTES)
    .then((text) => policies.setDatabase(text, true))
    .catch(() => undefined)
    .then(() => {
      if (fromQuery) return fetchPolicy(policies, fromQuery, false);
      if (policies.dbJson !== undefined) return fetchPolicy(policies, DEFAULT_POLICY_URL, true);
      if (policies.dbJson === undefined) note.textContent += ' No motion database (public/motion/default-db.json) in this checkout.';
      return undefined;
    });
}
