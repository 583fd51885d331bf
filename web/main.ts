/**
 * Stride's page: loads the WebAssembly core, builds the world from the scene, and runs one loop
 * that steps the core and renders.
 */
import { loadCore, World } from './bridge/core';
import { DEFAULT_SCENE } from './share/scene-doc';
import { Stage } from './scene/stage';
import { setStatus, showError } from './ui/status';

async function start(): Promise<void> {
  const viewport = document.getElementById('viewport');
  if (!viewport) throw new Error('the page has no #viewport element');
  await loadCore();
  const stage = new Stage(viewport);
  const scene = DEFAULT_SCENE;
  const world = new World(JSON.stringify(scene));
  stage.showScene(scene);
  new ResizeObserver(() => stage.resize(viewport.clientWidth, viewport.clientHeight)).observe(viewport);

  let last = performance.now();
  const frame = (now: number): void => {
    const dt = Math.min((now - last) / 1000, 0.1);
    last = now;
    world.step(dt);
    const a = world.agent();
    stage.placeAgent(a.x, a.y, a.headingDeg);
    setStatus(world.reached ? `reached the goal in ${world.time.toFixed(1)} s` : `running: ${world.time.toFixed(1)} s`);
    stage.render();
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}

start().catch((e: unknown) => {
  const message = e instanceof Error ? e.message : String(e);
  showError(`Stride could not start: ${message}`);
  setStatus('stopped');
});
