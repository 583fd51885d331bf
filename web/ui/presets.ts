/**
 * Presets: the paper's sparse, semi-cluttered and cluttered environments from `public/scenes/`,
 * the crowd scenarios of `stride crowd-bench` (`CROWD_PRESETS`, in a group of their own), and
 * random layouts of each density from the core's seeded generator.
 */
import { byId } from './dom';
import { CROWD_PRESETS } from './crowd-presets';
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

/** An option for the preset file `name`, disabled when this checkout lacks the file. */
function presetOption(parent: HTMLElement, name: string, label: string): void {
  const option = document.createElement('option');
  option.value = name;
  option.textContent = label;
  parent.appendChild(option);
  fetchPreset(name).catch(() => {
    option.disabled = true;
    option.textContent = `${label} (not in public/scenes/)`;
  });
}

export function wirePresets(app: SceneHost): void {
  const select = byId<HTMLSelectElement>('preset');
  for (const name of DENSITIES) presetOption(select, name, name);
  const crowds = document.createElement('optgroup');
  crowds.label = 'crowd scenarios';
  for (const preset of CROWD_PRESETS) presetOption(crowds, preset.name, preset.label);
  select.appendChild(crowds);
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
