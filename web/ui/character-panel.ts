/**
 * The character: the default `public/models/character.glb`, or the user's (file picker or drop,
 * several files at once). The default one walks with the full simulation once its database and
 * policy are checked by the core (the point agent walks while they load). The user's files (a
 * GLB/glTF, a GLB plus clip files of its rig, or a BVH set) become one motion database built by
 * the core, a policy trained for it in the training worker, and then the character walking in the
 * scene; the panel shows each stage and the core's summary of every clip. A refused set leaves
 * the previous character walking and says why in the banner.
 */
import { byId, tableRow } from './dom';
import { DEFAULT_CHARACTER_URL, MAX_CHARACTER_BYTES, parseCharacter, type Character } from '../scene/character';
import { boneFigure } from '../scene/bone-figure';
import { MotionDb, type BuildSummary, type SourceFileBytes, type SynthesizedKind } from '../bridge/motion-db';
import { trainPolicyInWorker } from '../policy/policy-training';
import { fetchAsset, fetchText } from '../bridge/assets';
import { DEFAULT_DB_URL, DEFAULT_POLICY_URL, offerPolicy, setImportedCharacter } from './policy-panel';
import { WalkingCharacter } from '../bridge/simulation';
import { readSceneShape } from '../share/scene-doc';
import type { PolicyState } from '../policy/policy-state';
import { clearError, messageOf, showError } from './status';
import type { SceneHost } from './scene-host';

/** The character loaded last and the core's motion database for it (one, held by the application). */
export class CharacterState {
  #figure: Character | undefined;
  #database: MotionDb | undefined;

  get figure(): Character | undefined {
    return this.#figure;
  }

  get database(): MotionDb | undefined {
    return this.#database;
  }

  /** Takes `db` as the database of the character being loaded (the previous one is freed). */
  setDatabase(db: MotionDb): void {
    this.#database?.dispose();
    this.#database = db;
  }

  setFigure(figure: Character): void {
    this.#figure = figure;
  }
}

/** What the character panel needs of the application. */
export interface CharacterHost extends SceneHost {
  readonly characterState: CharacterState;
  readonly policyState: PolicyState;
  /** Walks `figure` with the full simulation from now on (see `App.useWalkingCharacter`). */
  useWalkingCharacter(walking: WalkingCharacter, figure: Character): void;
}

/**
 * The default character's database: the shipped one, else built by the core from the file's
 * clips (no shipped database, or one for another build of the character).
 */
function defaultDatabase(bytes: Uint8Array, label: string, shipped: string | undefined): MotionDb {
  if (shipped !== undefined) {
    try {
      return MotionDb.fromJson(shipped, bytes);
    } catch {
      // Built below.
    }
  }
  return MotionDb.build(bytes, label);
}

/** The default character: its database and policy checked by the core, then walking; a failure is a quiet note. */
async function useDefaultCharacter(app: CharacterHost, load: Promise<[Character, Uint8Array]>, label: string): Promise<void> {
  const note = byId('controller');
  try {
    const [next, bytes] = await load;
    note.textContent = `Character ${label}: building its motion database in the core…`;
    const shipped = await fetchText(DEFAULT_DB_URL, 64 * 1024 * 1024).catch(() => undefined);
    await new Promise((r) => setTimeout(r, 0)); // let the note show before the core works
    const db = defaultDatabase(bytes, label, shipped);
    const missing = next.bindJoints(db.jointNames);
    if (missing.length > 0) throw new Error(`the database's joints ${missing.slice(0, 5).join(', ')} are not bones of ${label}`);
    app.characterState.setDatabase(db);
    app.characterState.setFigure(next);
    note.textContent = `Character ${label}: ${next.jointCount} joints, ${next.clipNames.length} clips. Motion database: ${db.intervalCount} intervals, K = ${db.k}. Checking its database and policy in the core.`;
    await walkDefaultCharacter(app, next, bytes, label);
  } catch (e) {
    note.textContent = `No character: ${messageOf(e)}`;
  }
}

/**
 * The default character walks with the full simulation: its shipped database and policy are
 * checked by the core (a mismatch is refused with the note, and the point agent walks on).
 */
async function walkDefaultCharacter(app: CharacterHost, figure: Character, bytes: Uint8Array, label: string): Promise<void> {
  const [dbJson, policyJson] = await Promise.all([
    fetchText(DEFAULT_DB_URL, MAX_CHARACTER_BYTES),
    fetchText(DEFAULT_POLICY_URL, MAX_CHARACTER_BYTES),
  ]);
  const walking = new WalkingCharacter(dbJson, bytes, policyJson);
  const missing = figure.bindJoints(walking.jointNames);
  if (missing.length > 0) {
    walking.dispose();
    throw new Error(`the database's joints ${missing.slice(0, 5).join(', ')} are not bones of ${label}`);
  }
  app.useWalkingCharacter(walking, figure);
  byId('controller').textContent =
    `Character ${label}: ${figure.jointCount} joints, ${figure.clipNames.length} clips, walking with the fuzzy planner and the default policy.`;
}

/**
 * Episodes the page trains an imported character's policy for (SARSA, seed 1, as `stride train`): the core's
 * default, as many as `stride train` runs, which the character table of docs/walk.md walked
 * with (20,000 walked 0.6-1.3 s sooner, docs/motion.md "In the page").
 */
export const IMPORT_TRAIN_EPISODES = 100_000;
const IMPORT_TRAIN_SEED = 1;

const CHARACTER_FILE = /\.(glb|gltf|bvh)$/i;
const MESH_FILE = /\.(glb|gltf)$/i;

/** A synthesized clip's kind in the summary's words. */
const SYNTHESIZED_WORDS: Record<SynthesizedKind, string> = {
  turn: 'turn',
  speed: 'speed variant',
  start: 'start',
  stop: 'stop',
  turn_in_place: 'turn on the spot',
};

/** The summary of a build, one row a clip: class (and travel), intervals, used or left out and why, synthesized from. */
export function renderSummary(el: HTMLElement, summary: BuildSummary): void {
  // One body a clip: its name, class and intervals, then whether it is used (or why not) beneath.
  const bodies = summary.clips.map((c) => {
    const m = c.classification;
    const s = c.synthesized;
    const kind = s
      ? s.kind === 'turn'
        ? `turn, synthesized from ${s.from} at ${s.turnRateDeg >= 0 ? '+' : ''}${s.turnRateDeg.toFixed(0)} deg/s`
        : `${SYNTHESIZED_WORDS[s.kind]}, synthesized from ${s.from}${s.idle ? ` and ${s.idle}` : ''}: ${s.what}`
      : m
        ? m.class === 'locomotion' || m.class === 'turn'
          ? `${m.class}, ${m.travel} (${m.speed.toFixed(2)} m/s, ${m.turnRate >= 0 ? '+' : ''}${m.turnRate.toFixed(0)} deg/s)`
          : m.class
        : '—';
    const use = c.intervals > 0 ? `used${c.offDirection > 0 ? ` (${c.offDirection} off-direction steps left out)` : ''}` : `left out: ${c.reason ?? 'no intervals'}`;
    const body = document.createElement('tbody');
    const why = document.createElement('tr');
    const cell = document.createElement('td');
    cell.colSpan = 3;
    cell.className = 'why';
    cell.textContent = use;
    why.appendChild(cell);
    body.append(tableRow([c.name, kind, String(c.intervals)]), why);
    body.dataset.clip = c.name;
    body.dataset.used = String(c.intervals > 0);
    if (c.synthesized) body.dataset.synthesized = c.synthesized.from;
    return body;
  });
  const used = summary.clips.filter((c) => c.intervals > 0).length;
  const synthesized = summary.clips.filter((c) => c.synthesized).length;
  const caption = document.createElement('caption');
  caption.textContent = `${summary.clips.length - synthesized} clips, ${used - synthesized} used, ${synthesized} synthesized (turns, speeds, starts, stops, turns on the spot), ${summary.clips.reduce((n, c) => n + c.intervals, 0)} intervals`;
  const head = document.createElement('thead');
  head.appendChild(tableRow(['clip', 'measured', 'intervals'], true));
  el.replaceChildren(caption, head, ...bodies);
}

/** The newest import; an older one still running gives way to it. */
let importing = 0;

/**
 * Imports `files` as one character: the core builds the motion database from the set, a policy
 * is trained for it in the worker, and the character walks. On any failure the banner shows the
 * core's message and the previous character keeps walking.
 */
export async function importCharacter(app: CharacterHost, files: readonly File[]): Promise<void> {
  const id = ++importing;
  const note = byId('character-note');
  const progress = byId<HTMLProgressElement>('character-progress');
  const before = note.textContent;
  // Mesh files first: the set's first file gives the joint order and rest pose.
  const ordered = [...files].sort((a, b) => Number(MESH_FILE.test(b.name)) - Number(MESH_FILE.test(a.name)));
  const label = ordered.map((f) => f.name).join(' + ');
  const started = performance.now();
  const stage = (name: string, text: string, fraction: number): void => {
    note.dataset.stage = name;
    note.textContent = `Character ${label}: ${text}`;
    progress.value = fraction;
  };
  const tick = (): Promise<void> => new Promise((r) => setTimeout(r, 0)); // let the note show before the core works
  // Where the time goes, step by step (`data-timings` once walking: the e2e timing logs it).
  const timings: string[] = [];
  let lap = started;
  const timed = (step: string): void => {
    const now = performance.now();
    timings.push(`${step} ${((now - lap) / 1000).toFixed(2)} s`);
    lap = now;
  };
  let db: MotionDb | undefined;
  delete note.dataset.timings;
  clearError();
  try {
    stage('importing', 'importing…', 0.02);
    const tooLarge = ordered.find((f) => f.size > MAX_CHARACTER_BYTES);
    if (tooLarge) throw new Error(`${tooLarge.name} is larger than ${MAX_CHARACTER_BYTES} bytes`);
    const sources: SourceFileBytes[] = await Promise.all(ordered.map(async (f) => ({ name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) })));
    timed('files read');
    stage('building', 'classifying its clips and building its motion database in the core…', 0.05);
    await tick();
    db = MotionDb.buildSet(sources);
    const summary = db.summary();
    timed('database built (core)');
    const mesh = sources.find((f) => MESH_FILE.test(f.name));
    const figure = mesh
      ? await parseCharacter(mesh.bytes.slice().buffer, mesh.name)
      : boneFigure({ names: db.jointNames, parents: db.jointParents(), offsets: db.jointOffsets(), rotations: db.jointRestRotations() }, db.clipNames);
    const missing = figure.bindJoints(db.jointNames);
    if (missing.length > 0) throw new Error(`the database's joints ${missing.slice(0, 5).join(', ')} are not bones of ${mesh?.name ?? label}`);
    timed(mesh ? 'mesh read (three.js)' : 'bone figure');
    if (id !== importing) {
      db.dispose(); // a newer import took over
      return;
    }
    if (summary) renderSummary(byId('character-summary'), summary);
    const dbJson = db.toJson();
    timed('summary and database JSON');
    stage('training', 'training its policy (SARSA): 0%', 0.1);
    const { policyJson, seconds } = await trainPolicyInWorker(dbJson, IMPORT_TRAIN_EPISODES, IMPORT_TRAIN_SEED, (f) => {
      if (id === importing) stage('training', `training its policy (SARSA): ${Math.round(100 * f)}%`, 0.1 + 0.85 * f);
    });
    timed(`policy trained (worker; ${seconds.toFixed(2)} s of it the episodes)`);
    if (id !== importing) {
      db.dispose(); // a newer import took over
      return;
    }
    const walking = new WalkingCharacter(dbJson, sources, policyJson);
    app.characterState.setDatabase(db);
    app.characterState.setFigure(figure);
    setImportedCharacter(app.policyState, dbJson, `${label} (${db.intervalCount} intervals, K = ${db.k})`, policyJson, `trained for ${label} (${IMPORT_TRAIN_EPISODES} episodes, ${seconds.toFixed(1)} s)`);
    app.useWalkingCharacter(walking, figure);
    timed('walking character made, scene restarted');
    const total = (performance.now() - started) / 1000;
    note.dataset.readySeconds = total.toFixed(2);
    note.dataset.timings = timings.join(', ');
    byId('controller').textContent = `Character ${label}: walking with the fuzzy planner and its policy trained in the page.`;
    stage(
      'walking',
      `${mesh ? `${figure.jointCount} joints` : `a bone figure of ${db.jointNames.length} joints`}, ${db.intervalCount} intervals, K = ${db.k}; walking with the fuzzy planner and its policy (${total.toFixed(1)} s from the files).`,
      1,
    );
  } catch (e) {
    if (db && app.characterState.database !== db) db.dispose();
    if (id !== importing) return; // a newer import took over
    note.textContent = before;
    delete note.dataset.stage;
    progress.value = 0;
    showError(`The character ${label} could not be used: ${messageOf(e)}. The previous character keeps walking.`);
  }
}

/** Files dropped on the page: GLB/glTF/BVH files are one character, a JSON a policy or a scene. */
async function onDrop(app: CharacterHost, files: readonly File[]): Promise<void> {
  const character = files.filter((f) => CHARACTER_FILE.test(f.name));
  if (character.length > 0) {
    await importCharacter(app, character);
    return;
  }
  const file = files[0];
  if (!file) return;
  const text = await file.text();
  let format: unknown;
  try {
    format = (JSON.parse(text) as { format?: unknown }).format;
  } catch {
    format = undefined;
  }
  if (format === undefined && /"agent"/.test(text)) {
    try {
      app.setScene(readSceneShape(JSON.parse(text)), { restart: true, frame: true });
    } catch (e) {
      showError(`${file.name} is not a scene: ${messageOf(e)}`);
    }
    return;
  }
  offerPolicy(app.policyState, text, file.name);
}

export function wireCharacter(app: CharacterHost): void {
  const defaultCharacter = fetchAsset(DEFAULT_CHARACTER_URL, MAX_CHARACTER_BYTES)
    .then((r) => r.arrayBuffer())
    .then(async (b): Promise<[Character, Uint8Array]> => [await parseCharacter(b.slice(0), DEFAULT_CHARACTER_URL), new Uint8Array(b)]);
  void useDefaultCharacter(app, defaultCharacter, 'character.glb');
  byId<HTMLInputElement>('character-file').addEventListener('change', async (e) => {
    const input = e.target as HTMLInputElement;
    const files = [...(input.files ?? [])];
    input.value = '';
    if (files.length > 0) await importCharacter(app, files);
  });
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    const files = [...(e.dataTransfer?.files ?? [])];
    if (files.length > 0) void onDrop(app, files);
  });
}
