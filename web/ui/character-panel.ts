/**
 * The character: the default `public/models/character.glb`, or one of the user's (file picker or
 * drop). The default one walks with the full simulation once its database and policy are
 * checked by the core (the point agent walks while they load); a user's character gets its
 * motion database built by the core, which the policy panel then trains and checks against.
 */
import { byId } from './dom';
import { DEFAULT_CHARACTER_URL, MAX_CHARACTER_BYTES, parseCharacter, type Character } from '../scene/character';
import { MotionDb } from '../bridge/motion-db';
import { fetchAsset, fetchText } from '../bridge/assets';
import { DEFAULT_DB_URL, DEFAULT_POLICY_URL, offerPolicy, setMotionDatabase } from './policy-panel';
import { WalkingCharacter } from '../bridge/simulation';
import { readSceneShape } from '../share/scene-doc';
import type { PolicyState } from '../policy/policy-state';
import { messageOf, showError } from './status';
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

function describe(c: Character, label: string, database: MotionDb | undefined, isDefault: boolean): string {
  const db = database ? ` Motion database: ${database.intervalCount} intervals, K = ${database.k}.` : '';
  const use = isDefault
    ? ' Checking its database and policy in the core.'
    : ' The policy panel trains and checks policies on its database; the scene walks the default character.';
  return `Character ${label}: ${c.jointCount} joints, ${c.clipNames.length} clips.${db}${use}`;
}

/**
 * The core's database for a character: the shipped one for the default character, else built by
 * the core from the file's clips (which can take a few seconds for a large file).
 */
async function databaseFor(bytes: Uint8Array, label: string, isDefault: boolean): Promise<MotionDb> {
  if (isDefault) {
    try {
      return MotionDb.fromJson(await fetchText(DEFAULT_DB_URL, 64 * 1024 * 1024), bytes);
    } catch {
      // No shipped database (or one for another build of the character): build it.
    }
  }
  return MotionDb.build(bytes, label);
}

async function useCharacter(app: CharacterHost, load: Promise<[Character, Uint8Array]>, label: string, isDefault = false): Promise<void> {
  const note = byId('controller');
  try {
    const [next, bytes] = await load;
    note.textContent = `Character ${label}: building its motion database in the core…`;
    await new Promise((r) => setTimeout(r, 0)); // let the note show before the core works
    const db = await databaseFor(bytes, label, isDefault);
    const missing = next.bindJoints(db.jointNames);
    if (missing.length > 0) throw new Error(`the database's joints ${missing.slice(0, 5).join(', ')} are not bones of ${label}`);
    app.characterState.setDatabase(db);
    // The policy panel reads the default database itself; an imported character brings its own.
    if (!isDefault) setMotionDatabase(app.policyState, db.toJson(), `${label} (${db.intervalCount} intervals, K = ${db.k})`);
    app.characterState.setFigure(next);
    note.textContent = describe(next, label, app.characterState.database, isDefault);
    if (isDefault) await walkDefaultCharacter(app, next, bytes, label);
  } catch (e) {
    const quiet = isDefault;
    if (quiet) note.textContent = `No character: ${messageOf(e)}`;
    else showError(`The character ${label} could not be used: ${messageOf(e)}`);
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

/** A file dropped on the page: a GLB is a character, a JSON a policy or a scene. */
function loadFile(file: File): Promise<[Character, Uint8Array]> {
  return file.arrayBuffer().then(async (b) => [await parseCharacter(b.slice(0), file.name), new Uint8Array(b)]);
}

async function onDrop(app: CharacterHost, file: File): Promise<void> {
  if (/\.(glb|gltf)$/i.test(file.name)) {
    await useCharacter(app, loadFile(file), file.name);
    return;
  }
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
  void useCharacter(app, defaultCharacter, 'character.glb', true);
  byId<HTMLInputElement>('character-file').addEventListener('change', async (e) => {
    const input = e.target as HTMLInputElement;
    const file = input.files?.[0];
    if (file) await useCharacter(app, loadFile(file), file.name);
    input.value = '';
  });
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    const file = e.dataTransfer?.files[0];
    if (file) void onDrop(app, file);
  });
}
