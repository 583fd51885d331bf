import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import {
  LinkError,
  MAX_LINK_CHARS,
  MAX_SCENE_JSON_BYTES,
  base64urlToBytes,
  bytesToBase64url,
  decodeScene,
  deflateRaw,
  encodeScene,
  sceneValueOfHash,
  withSceneFragment,
} from '../../web/share/link-codec';
import { DEFAULT_SCENE, type ObstacleDoc, type SceneDoc } from '../../web/share/scene-doc';

const coord = fc.double({ min: -1e4, max: 1e4, noNaN: true, noDefaultInfinity: true });
const positive = fc.double({ min: 0.01, max: 50, noNaN: true, noDefaultInfinity: true });
const point = fc.tuple(coord, coord);
const obstacle: fc.Arbitrary<ObstacleDoc> = fc.oneof(
  fc.record({ shape: fc.constant('box' as const), center: point, size: fc.tuple(positive, positive), rotation_deg: coord }),
  fc.record({ shape: fc.constant('cylinder' as const), center: point, radius: positive }),
  fc.record({ shape: fc.constant('polygon' as const), points: fc.array(point, { minLength: 3, maxLength: 8 }) }),
);
const sceneDoc: fc.Arbitrary<SceneDoc> = fc.record(
  {
    version: fc.constant(1 as const),
    seed: fc.nat(),
    agent: fc.record({ position: point, heading_deg: coord }, { requiredKeys: ['position'] }),
    goal: point,
    obstacles: fc.array(obstacle, { maxLength: 40 }),
    agents: fc.array(fc.record({ position: point, goal: point, heading_deg: coord }), { maxLength: 5 }),
  },
  { requiredKeys: ['version', 'agent', 'goal'] },
);

async function errorOf(p: Promise<unknown>): Promise<unknown> {
  try {
    await p;
  } catch (e) {
    return e;
  }
  return undefined;
}

describe('share-link codec', () => {
  it('round-trips random scene documents', async () => {
    await fc.assert(
      fc.asyncProperty(sceneDoc, async (doc) => {
        const value = await encodeScene(doc);
        expect(value).toMatch(/^[A-Za-z0-9_-]+$/);
        // Compared with the document's own JSON reading: JSON has no -0, so -0 comes back as 0.
        expect(await decodeScene(value)).toEqual(JSON.parse(JSON.stringify(doc)));
      }),
      { numRuns: 150 },
    );
  });

  it('round-trips arbitrary bytes through base64url without padding', () => {
    fc.assert(
      fc.property(fc.uint8Array({ maxLength: 300 }), (bytes) => {
        const text = bytesToBase64url(bytes);
        expect(text).not.toMatch(/[=+/]/);
        expect(base64urlToBytes(text)).toEqual(bytes);
      }),
    );
  });

  it('gives a LinkError (never another kind of throw) for truncated or garbled links', async () => {
    const good = await encodeScene(DEFAULT_SCENE);
    await fc.assert(
      fc.asyncProperty(
        fc.oneof(
          fc.nat({ max: good.length - 1 }).map((n) => good.slice(0, n)),
          fc.tuple(fc.nat({ max: good.length - 1 }), fc.string({ minLength: 1, maxLength: 3 })).map(
            ([at, s]) => good.slice(0, at) + s + good.slice(at + 1),
          ),
          fc.string({ maxLength: 200 }),
        ),
        async (value) => {
          const e = await errorOf(decodeScene(value));
          // A garbled link may still happen to decode to a valid scene; otherwise it is a LinkError.
          if (e !== undefined) expect(e).toBeInstanceOf(LinkError);
        },
      ),
      { numRuns: 300 },
    );
  });

  it('names the stage that refused a link', async () => {
    const json = (text: string) => deflateRaw(new TextEncoder().encode(text)).then(bytesToBase64url);
    const cases: [string, string, RegExp][] = [
      ['abc$def', 'not-base64url', /not base64url.*"\$"/],
      ['abcde', 'not-base64url', /length 5 is impossible/],
      ['AAAA', 'not-deflate', /truncated or not DEFLATE/],
      [await json('{"version": 1,'), 'not-json', /does not hold JSON/],
      [await json('[1,2]'), 'invalid-scene', /scene: expected a JSON object/],
      [await json('{"version":1,"agent":{"position":[0,"x"]},"goal":[1,1]}'), 'invalid-scene', /scene\.agent\.position\[1\]/],
      [await json('{"version":1,"agent":{"position":[0,0]},"goal":[1,1],"obstacles":[{"shape":"cone"}]}'), 'invalid-scene', /obstacles\[0\]\.shape: unknown shape "cone"/],
      ['A'.repeat(MAX_LINK_CHARS + 1), 'link-too-long', /more than the 65536 accepted/],
    ];
    for (const [value, kind, message] of cases) {
      const e = await errorOf(decodeScene(value));
      expect(e, value.slice(0, 40)).toBeInstanceOf(LinkError);
      expect((e as LinkError).kind).toBe(kind);
      expect((e as LinkError).message).toMatch(message);
    }
  });

  it('stops inflating a deflate bomb at the size limit', async () => {
    // 64 MB of spaces compress to about 64 KB of DEFLATE; the link must be refused, not inflated.
    const bomb = new Uint8Array(MAX_SCENE_JSON_BYTES * 8).fill(0x20);
    const value = bytesToBase64url(await deflateRaw(bomb));
    expect(value.length).toBeLessThan(MAX_LINK_CHARS);
    const e = await errorOf(decodeScene(value));
    expect((e as LinkError).kind).toBe('json-too-large');
  });

  it('hands the JSON to the validator and reports what it throws', async () => {
    const value = await encodeScene(DEFAULT_SCENE);
    const e = await errorOf(
      decodeScene(value, () => {
        throw new Error('scene.obstacles[0].radius: -1 must be a positive number');
      }),
    );
    expect((e as LinkError).kind).toBe('invalid-scene');
    expect((e as LinkError).message).toMatch(/obstacles\[0\]\.radius/);
  });

  it('reads and writes the #scene= fragment', () => {
    expect(sceneValueOfHash('#scene=abc_-9')).toBe('abc_-9');
    expect(sceneValueOfHash('#other=1&scene=xyz')).toBe('xyz');
    expect(sceneValueOfHash('')).toBeUndefined();
    expect(withSceneFragment('http://h/p?policy=a#scene=old', 'new')).toBe('http://h/p?policy=a#scene=new');
  });
});
