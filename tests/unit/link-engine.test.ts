/**
 * The edited FLL engine in a share link: carried in `planner.engine_fll` only when edited, kept
 * within the link's size limit (or left out, saying so), checked on the way in (a bad engine
 * keeps the scene and walks with the shipped engine).
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import {
  LinkError,
  MAX_ENGINE_FLL_CHARS,
  MAX_LINK_CHARS,
  decodeScene,
  decodeShared,
  encodeScene,
  encodeShared,
} from '../../web/share/link-codec';
import { DEFAULT_SCENE, splitEngine, withEngine } from '../../web/share/scene-doc';

const SHIPPED = readFileSync(new URL('../../public/engines/layered_nav.fll', import.meta.url), 'utf8');
const EDITED = SHIPPED.replace('term: run    Triangle  2.500 3.200 3.900', 'term: run    Triangle  0.500 0.900 1.300');
/** Stands in for the core's check: a broken engine's message names its line. */
const check = (fll: string): void => {
  if (!fll.includes('Engine:')) throw new Error('planner engine: line 1: expected `Engine:`');
};

describe('the engine in a share link', () => {
  it('is carried when edited and not when it is the shipped one', async () => {
    expect(EDITED).not.toBe(SHIPPED);
    const plain = await encodeShared(DEFAULT_SCENE, undefined);
    expect(plain).toEqual({ value: await encodeScene(DEFAULT_SCENE), engineLeftOut: false });
    expect((await decodeScene(plain.value)).planner).toBeUndefined();

    const edited = await encodeShared(DEFAULT_SCENE, EDITED);
    expect(edited.engineLeftOut).toBe(false);
    expect(edited.value.length).toBeLessThan(MAX_LINK_CHARS);
    expect((await decodeScene(edited.value)).planner?.engine_fll).toBe(EDITED);
    const shared = await decodeShared(edited.value, undefined, check);
    expect(shared.engine).toBe(EDITED);
    expect(shared.engineError).toBeUndefined();
    expect(shared.scene).toEqual(DEFAULT_SCENE);
    console.log(`share link: ${plain.value.length} characters, ${edited.value.length} with the edited engine`);
  });

  it('keeps the other planner settings apart from the engine', () => {
    const doc = { ...DEFAULT_SCENE, planner: { sensing_range: 8 } };
    const carried = withEngine(doc, EDITED);
    expect(carried.planner).toEqual({ sensing_range: 8, engine_fll: EDITED });
    expect(splitEngine(carried)).toEqual({ scene: doc, engine: EDITED });
    expect(withEngine(withEngine(DEFAULT_SCENE, EDITED), undefined)).toEqual(DEFAULT_SCENE);
  });

  it('leaves out an engine too large to share, and says so', async () => {
    // Random text does not compress: this engine cannot fit the link.
    let x = 0x9e3779b9;
    const noise = Array.from({ length: 80_000 }, () => {
      x ^= x << 13;
      x ^= x >>> 17;
      x ^= x << 5;
      return String.fromCharCode(33 + ((x >>> 0) % 90));
    }).join('');
    const large = `${EDITED}\n# ${noise}\n`;
    const encoded = await encodeShared(DEFAULT_SCENE, large);
    expect(encoded.engineLeftOut).toBe(true);
    expect(encoded.value.length).toBeLessThanOrEqual(MAX_LINK_CHARS);
    expect(await decodeScene(encoded.value)).toEqual(DEFAULT_SCENE);
  });

  it('refuses a bad engine with a message and keeps the scene', async () => {
    const cases: [unknown, RegExp][] = [
      ['not an engine', /the shared engine is not valid: planner engine: line 1: expected `Engine:`/],
      [42, /scene.planner.engine_fll: expected FLL text, found number/],
      [`Engine: x\n#${'a'.repeat(MAX_ENGINE_FLL_CHARS)}`, /characters long, more than the 262144 accepted/],
    ];
    for (const [engine, message] of cases) {
      const doc = { ...DEFAULT_SCENE, planner: { engine_fll: engine as string } };
      const shared = await decodeShared(await encodeScene(doc), undefined, check);
      expect(shared.scene).toEqual(DEFAULT_SCENE);
      expect(shared.engine).toBeUndefined();
      expect(shared.engineError).toBeInstanceOf(LinkError);
      expect(shared.engineError?.kind).toBe('invalid-engine');
      expect(shared.engineError?.message).toMatch(message);
    }
  });
});
