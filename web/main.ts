/**
 * Stride's page: loads the WebAssembly core, opens the scene of the link (or the default one),
 * and builds the application. Each step is one small named function.
 */
import { loadCore, World } from './bridge/core';
import { App } from './app';
import { byId } from './ui/dom';
import { decodeScene, sceneValueOfHash, type SceneValidator } from './share/link-codec';
import { DEFAULT_SCENE, type SceneDoc } from './share/scene-doc';
import { messageOf, setStatus, showError } from './ui/status';
import { wirePresets } from './ui/presets';
import { wireFuzzyPanel } from './ui/fuzzy-panel';
import { wirePolicyPanel } from './ui/policy-panel';
import { wireCharacter } from './ui/character-panel';
import { wirePlannerPanel } from './ui/planner-panel';

/** The core is the one judge of a scene: building a World from it throws an Error naming the field. */
const validateWithCore: SceneValidator = (json) => new World(json).dispose();

/** The scene of the address bar's `#scene=`, or the default one (with the banner saying why). */
async function sceneFromAddress(): Promise<SceneDoc> {
  const value = sceneValueOfHash(location.hash);
  if (value === undefined) return DEFAULT_SCENE;
  try {
    return await decodeScene(value, validateWithCore);
  } catch (e) {
    showError(`${messageOf(e)}. Showing the default scene instead.`);
    return DEFAULT_SCENE;
  }
}

/** The "Copy link" button: writes the link now and copies it. */
function wireShareButton(app: App): void {
  const note = byId('share-note');
  byId('share-link').addEventListener('click', async () => {
    const url = await app.address.flush();
    try {
      await navigator.clipboard.writeText(url);
      note.textContent = 'link copied';
    } catch {
      note.textContent = 'copy it from the address bar';
    }
    setTimeout(() => (note.textContent = ''), 2500);
  });
}

/** A link pasted into the address bar of the open page loads like a fresh one. */
function wireHashChange(app: App): void {
  window.addEventListener('hashchange', async () => {
    const value = sceneValueOfHash(location.hash);
    if (value === undefined || value === app.address.lastValue) return;
    try {
      app.setScene(await decodeScene(value, validateWithCore), { restart: true, frame: true });
    } catch (e) {
      showError(`${messageOf(e)}. The current scene stays.`);
    }
  });
}

async function start(): Promise<void> {
  await loadCore();
  const app = new App(await sceneFromAddress());
  wireShareButton(app);
  wireHashChange(app);
  wirePresets(app);
  const fuzzy = wireFuzzyPanel(app);
  app.fuzzyPanel = fuzzy;
  app.afterStep.push(() => fuzzy.update());
  wirePolicyPanel(app.policyState);
  wireCharacter(app);
  wirePlannerPanel(app);
  // Reachable from the console (and the end-to-end tests) as `stride`.
  (globalThis as { stride?: App }).stride = app;
  app.start();
  // How long the page took to become interactive, ms since navigation (the README quotes it).
  document.body.dataset.readyMs = performance.now().toFixed(0);
}

start().catch((e: unknown) => {
  showError(`Stride could not start: ${messageOf(e)}`);
  setStatus('stopped');
});
