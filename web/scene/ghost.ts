/**
 * The compare mode's second figure: a clone of the character (SkeletonUtils keeps its skeleton
 * its own) drawn translucent and tinted, so the two walks read apart when they overlap.
 */
import { Color, type Material, Mesh, MeshLambertMaterial } from 'three';
import { clone as cloneSkinned } from 'three/examples/jsm/utils/SkeletonUtils.js';
import { Character } from './character';

export const GHOST_COLOR = 0xff9f43;

export function makeGhost(template: Character, jointNames: readonly string[]): Character | undefined {
  const source = template.root.children[0];
  if (!source) return undefined;
  const copy = cloneSkinned(source);
  const material = new MeshLambertMaterial({ color: new Color(GHOST_COLOR), transparent: true, opacity: 0.55, depthWrite: false });
  copy.traverse((o) => {
    if (o instanceof Mesh) {
      o.material = Array.isArray(o.material) ? o.material.map(() => material) : (material as Material);
      o.castShadow = false;
    }
  });
  const ghost = new Character(copy, template.clipNames);
  ghost.bindJoints(jointNames);
  return ghost;
}
