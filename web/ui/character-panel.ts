/**
 * The character: the default `public/models/character.glb`, or one of the user's (file picker or
 * drop). It is shown once the core can pose it (the motion database binding); until then the
 * thin-slice figure walks, and the panel says why.
 */
import type { App } from '../app';
import { byId } from '../app';
import { hasBinding, unavailable } from '../bridge/optional';
import { fetchCharacter, parseCharacter, type Character } from '../scene/character';
import { offerPolicy } from './policy-panel';
import { readSceneShape } from '../share/scene-doc';
import { messageOf, showError } from './status';

let character: Character | undefined;

export function loadedCharacter(): Character | undefined {
  return character;
}

function describe(c: Character, label: string): string {
  const posed = hasBinding('RawMotionDb') ? '' : ` Not shown yet: ${unavailable('RawMotionDb')}.`;
  return `Character ${label}: ${c.jointCount} joints, clips ${c.clipNames.join(', ') || 'none'}.${posed}`;
}

async function useCharacter(app: App, load: Promise<Character>, label: string, quiet = false): Promise<void> {
  const note = byId('controller');
  try {
    const next = await load;
    character = next;
    note.textContent = describe(next, label);
    if (hasBinding('RawMotionDb')) app.stage.setFigure(next.root);
  } catch (e) {
    if (quiet) note.textContent = `No character: ${messageOf(e)}`;
    else showError(`The character ${label} could not be used: ${messageOf(e)}`);
  }
}

/** A file dropped on the page: a GLB is a character, a JSON a policy or a scene. */
async function onDrop(app: App, file: File): Promise<void> {
  if (/\.(glb|gltf)$/i.test(file.name)) {
    await useCharacter(app, file.arrayBuffer().then((b) => parseCharacter(b, file.name)), file.name);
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
  offerPolicy(text, file.name);
}

export function wireCharacter(app: App): void {
  void useCharacter(app, fetchCharacter(), 'character.glb', true);
  byId<HTMLInputElement>('character-file').addEventListener('change', async (e) => {
    const input = e.target as HTMLInputElement;
    const file = input.files?.[0];
    if (file) await useCharacter(app, file.arrayBuffer().then((b) => parseCharacter(b, file.name)), file.name);
    input.value = '';
  });
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    const file = e.dataTransfer?.files[0];
    if (file) void onDrop(app, file);
  });
}
