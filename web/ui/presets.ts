/**
 * Presets: the paper's sparse, semi-cluttered and cluttered environments from `public/scenes/`,
 * and random layouts of each density from the core's seeded generator.
 */
import { byId } from './dom';
import { generateScene } from '../bridge/simulation';
import { readSceneShape } from '../share/scene-doc';
import { fetchText } from '../bridge/assets';
import { messageOf, showError } from './status';
import type { SceneHost } from './scene-host';

export const DENSITIES = ['sparse', 'semi-cluttered', 'cluttered'] as const;

/** Largest preset file read, bytes. */
const MAX_PRESET_BYTES = 512 * 1024;

async function fetchPreset(name: string): Promise<unknown> {
  return JSON.parse(await fetchText(`./scenes/${name}.json`, MAX_PRESET_BYTES)) as unknown;
}

export function wirePresets(app: SceneHost): void {
  const select = byId<HTMLSelectElement>('preset');
  for (const name of DENSITIES) {
    const option = document.createElement('option');
    option.value = name;
    option.textContent = name;
    select.appendChild(option);
    // A preset missing from this checkout is listed but cannot be chosen.
    fetchPreset(name).catch(() => {
      option.disabled = true;
      option.textContent = `${name} (not in public/scenes/)`;
    });
  }
  select.addEventListener('change', async () => {
    const name = select.value;
    if (!name) return;
    try {
      app.setScene(readSceneShape(await fetchPreset(name)), { restart: true, frame: true });
    } catch (e) {
      showError(`The preset ${name} could not be loaded: ${messageOf(e)}`);
    }
    select.value = '';
  });

  // The core's seeded generator: the same density and seed give the same layout.
  byId<HTMLButtonElement>('random-go').addEventListener('click', () => {
    const density = byId<HTMLSelectElement>('random-density').value;
    const seed = Math.max(0, Math.floor(Number(byId<HTMLInputElement>('random-seed').value) || 0));
    try {
      app.setScene(readSceneShape(JSON.parse(generateScene(density, BigInt(seed)))), { restart: true, frame: true });
    } catch (e) {
      showError(`The random ${density} layout could not be made: ${messageOf(e)}`);
    }
  });
}
