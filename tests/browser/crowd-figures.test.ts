/**
 * The crowd's figures, the compare mode's ghost and the path-length ratio over the real core:
 * skinned clones posed from one copy of the poses, instanced figures for the rest, and a ratio
 * of at least 1 when the walk ends at the goal.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { InstancedMesh, MeshLambertMaterial, Quaternion } from 'three';
import { loadCore } from '../../web/bridge/core';
import { PureRlPlanner, WalkingCharacter } from '../../web/bridge/simulation';
import { parseCharacter, type Character } from '../../web/scene/character';
import { CrowdFigures } from '../../web/scene/crowd-figures';
import { makeGhost } from '../../web/scene/ghost';
import { withCrowd } from '../../web/scene-doc/crowd-layout';
import { SimSession } from '../../web/sim/session';
import { DEFAULT_SCENE } from '../../web/share/scene-doc';
import { publicFile } from './public-file';

let bytes: ArrayBuffer | undefined;
let walking: WalkingCharacter | undefined;
let figure: Character | undefined;

beforeAll(async () => {
  await loadCore();
  const [glb, db, policy] = await Promise.all(['models/character.glb', 'motion/default-db.json', 'policies/default-policy.json'].map((p) => publicFile(p)));
  if (!glb || !db || !policy) return;
  bytes = await glb.arrayBuffer();
  walking = new WalkingCharacter(await db.text(), new Uint8Array(bytes), await policy.text());
  figure = await parseCharacter(bytes.slice(0), 'character.glb');
  figure.bindJoints(walking.jointNames);
}, 60_000);

const steps = (s: SimSession, seconds: number): void => {
  for (let i = 0; i < seconds * 60; i++) s.step(1 / 60);
};

describe('crowd figures', () => {
  it('poses the skinned clones from the core and places the instanced rest', (ctx) => {
    if (!walking || !figure) return ctx.skip();
    const doc = withCrowd(DEFAULT_SCENE, 11, 4);
    const session = new SimSession(doc, walking);
    steps(session, 1);
    const crowd = new CrowdFigures();
    crowd.setTemplate(figure, walking.jointNames);
    crowd.setSkinnedLimit(3);
    crowd.resize(11, doc.agents!.map((a) => a.goal));
    expect([crowd.count, crowd.skinnedCount, crowd.instancedCount]).toEqual([11, 3, 8]);
    const sim = session.simulation!;
    const poses = sim.poses(4);
    expect(poses.count).toBe(4);
    expect(poses.jointCount).toBe(walking.jointNames.length);
    const figures = crowd.group.children.find((c): c is InstancedMesh => c instanceof InstancedMesh && c.material instanceof MeshLambertMaterial && c.geometry.getAttribute('position').count > 300);
    expect(figures?.count).toBe(0);
    crowd.update(sim.agentStates(), poses);
    expect(figures?.count).toBe(8);
    // The clones have their own bones (SkeletonUtils), set from their own agent's pose.
    const clones = crowd.group.children.filter((c) => c.visible && c.type === 'Group');
    expect(clones).toHaveLength(3);
    const hips = walking.jointNames[0]!;
    const bone = (root: typeof clones[number]) => root.getObjectByName(hips)!;
    expect(bone(clones[0]!)).not.toBe(bone(clones[1]!));
    const hips1 = new Quaternion();
    poses.quaternion(1, 0, hips1);
    expect(bone(clones[0]!).quaternion.toArray()).toEqual(hips1.toArray());
    const states = sim.agentStates();
    expect(clones[1]!.position.x).toBeCloseTo(states[3 * 2]!, 6);
    expect(clones[1]!.position.z).toBeCloseTo(-states[3 * 2 + 1]!, 6);
    session.dispose();
  });

  it('makes a translucent ghost with a skeleton of its own', (ctx) => {
    if (!walking || !figure) return ctx.skip();
    const ghost = makeGhost(figure, walking.jointNames)!;
    expect(ghost.skinnedMeshes.length).toBe(figure.skinnedMeshes.length);
    expect(ghost.skinnedMeshes[0]!.skeleton).not.toBe(figure.skinnedMeshes[0]!.skeleton);
    const material = ghost.skinnedMeshes[0]!.material as { transparent: boolean; opacity: number };
    expect(material.transparent).toBe(true);
    expect(material.opacity).toBeLessThan(1);
  });
});

describe('path-length ratio', () => {
  it('is walked over shortest once the goal is reached, and a moved goal starts a new leg', (ctx) => {
    if (!walking) return ctx.skip();
    // The default scene: the character reaches its goal there (the page's first e2e test too).
    const session = new SimSession(DEFAULT_SCENE, walking);
    const walked = (): number => (session.simulation!.report(0) as { path_length_m: number }).path_length_m;
    expect(session.pathLengthRatio(walked())).toBeUndefined(); // still walking
    const shortest = session.simulation!.shortestPathLength([0, 0], [12, 3]);
    const straight = Math.hypot(12, 3);
    expect(shortest).toBeGreaterThanOrEqual(straight - 1e-9);
    expect(shortest).toBeLessThan(straight * 1.1);
    for (let t = 0; t < 60 && session.outcome === 'running'; t += 0.5) steps(session, 0.5);
    expect(session.outcome).toBe('reached');
    const ratio = session.pathLengthRatio(walked())!;
    expect(ratio).toBeGreaterThanOrEqual(1);
    expect(ratio).toBeCloseTo(walked() / shortest, 9);
    expect(session.endedAt).toBeGreaterThan(2);
    // A new goal: a new leg from where the character stands.
    session.applyScene({ ...session.doc, goal: [8, 6] });
    expect(session.endedAt).toBeUndefined();
    expect(session.pathLengthRatio(walked())).toBeUndefined();
    session.dispose();
  });

  it('refuses a pure-RL planner document that is truncated', (ctx) => {
    if (!walking) return ctx.skip();
    expect(() => new PureRlPlanner('{"format":"stride-pure-rl","version":1,"tab', walking!)).toThrow(/pure-RL planner/);
  });
});
