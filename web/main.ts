/**
 * Stride's page: loads the WebAssembly core, opens the scene of the link (or the default one),
 * and builds the application. Each step is one small named function.
 */
import { loadCore, World } from './bridge/core';
import { App } from './app';
import { byId } from './ui/dom';
import { decodeShared, sceneValueOfHash, type EngineValidator, type SceneValidator, type SharedWalk } from './share/link-codec';
import { checkPlannerEngine, defaultPlannerEngine } from './bridge/simulation';
import type { EngineEditor } from './ui/engine-editor';
import { DEFAULT_SCENE, type SceneDoc } from './share/scene-doc';
import { messageOf, setStatus, showError } from './ui/status';
import { wirePresets } from './ui/presets';
import { wireFuzzyPanel, type FuzzyPanel } from './ui/fuzzy-panel';
import { wirePolicyPanel } from './ui/policy-panel';
import { wireCharacter } from './ui/character-panel';
import { wirePlannerPanel } from './ui/planner-panel';
import { wireControllerPanel } from './ui/controller-panel';

/** The core is the one judge of a scene: building a World from it throws an Error naming the field. */
const validateWithCore: SceneValidator = (json) => new World(json).dispose();

/** The core is the one judge of an engine too: the planner's own check (the line, or the missing variables). */
const validateEngineWithCore: EngineValidator = (fll) => checkPlannerEngine(fll);

/** A link's engine that was refused: the banner says why, and the shipped engine walks. */
function reportEngine(shared: SharedWalk): void {
  if (shared.engineError) showError(`${shared.engineError.message}. Walking with the shipped engine instead.`);
}

/**
 * The scene and engine of the address bar's `#scene=`, or the default scene (with the banner
 * saying why); a bad engine in a good link keeps the scene and walks with the shipped engine.
 */
async function walkFromAddress(): Promise<{ scene: SceneDoc; engine: string | undefined }> {
  const value = sceneValueOfHash(location.hash);
  if (value === undefined) return { scene: DEFAULT_SCENE, engine: undefined };
  try {
    const shared = await decodeShared(value, validateWithCore, validateEngineWithCore);
    reportEngine(shared);
    return shared;
  } catch (e) {
    showError(`${messageOf(e)}. Showing the default scene instead.`);
    return { scene: DEFAULT_SCENE, engine: undefined };
  }
}

/**
 * The FLL editor: it applies to the app's walks and re-plots the membership plots. Its module
 * (and CodeMirror) loads once the page runs, in a chunk of its own.
 */
function wireEngineEditor(app: App, fuzzy: FuzzyPanel): Promise<EngineEditor> {
  const editor = import('./ui/engine-editor').then(({ EngineEditor }) => {
    const made = new EngineEditor(app, defaultPlannerEngine(), (fll) => fuzzy.setEngine(fll));
    // Reachable from the console (and the end-to-end tests).
    (globalThis as { strideEngineEditor?: EngineEditor }).strideEngineEditor = made;
    return made;
  });
  editor.catch((e: unknown) => {
    byId('engine-note').textContent = `The engine editor could not load: ${messageOf(e)}`;
  });
  const note = byId('share-note');
  app.address.onEngineLeftOut = (leftOut) => {
    if (leftOut) note.textContent = 'the edited engine is too large to share: the link holds the scene only';
    else if (note.textContent?.startsWith('the edited engine is too large')) note.textContent = '';
  };
  return editor;
}

/** The "Copy link" button: writes the link now and copies it. */
function wireShareButton(app: App): void {
  const note = byId('share-note');
  byId('share-link').addEventListener('click', async () => {
    const url = await app.address.flush();
    try {
      await navigator.clipboard.writeText(url);
      note.textContent = app.address.engineLeftOut ? 'link copied: the scene only, the edited engine is too large to share' : 'link copied';
    } catch {
      note.textContent = 'copy it from the address bar';
    }
    setTimeout(() => (note.textContent = ''), 2500);
  });
}

/** A link pasted into the address bar of the open page loads like a fresh one. */
function wireHashChange(app: App, editor: Promise<EngineEditor>, fuzzy: FuzzyPanel): void {
  window.addEventListener('hashchange', async () => {
    const value = sceneValueOfHash(location.hash);
    if (value === undefined || value === app.address.lastValue) return;
    let shared: SharedWalk;
    try {
      shared = await decodeShared(value, validateWithCore, validateEngineWithCore);
    } catch (e) {
      showError(`${messageOf(e)}. The current scene stays.`);
      return;
    }
    // The engine first, so that the restarted walk steers with it from its first decision.
    try {
      app.setEngine(shared.engine);
    } catch (e) {
      showError(`The shared engine was refused: ${messageOf(e)}. The current engine stays.`);
      return;
    }
    void editor.then((e) => e.showInForce());
    fuzzy.setEngine(shared.engine ?? defaultPlannerEngine());
    if (app.setScene(shared.scene, { restart: true, frame: true })) reportEngine(shared);
  });
}

async function start(): Promise<void> {
  await loadCore();
  const { scene, engine } = await walkFromAddress();
  const app = new App(scene, engine);
  wireShareButton(app);
  const fuzzy = wireFuzzyPanel(app, engine);
  app.fuzzyPanel = fuzzy;
  app.afterStep.push(() => fuzzy.update());
  const editor = wireEngineEditor(app, fuzzy);
  wireHashChange(app, editor, fuzzy);
  wirePresets(app);
  wirePolicyPanel(app.policyState);
  wireCharacter(app);
  wirePlannerPanel(app);
  wireControllerPanel(app);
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
