/**
 * Fuzz run of the share-link decoder (`decodeScene`): 10,000 links made from structure-aware
 * mutations of the shipped scenes (public/scenes/*.json) must each decode to a scene or be
 * refused with a `LinkError` naming its stage, each within 1 s. One seed also carries an edited
 * FLL engine (`planner.engine_fll`), whose text is mutated line-wise too (lines cut, dropped,
 * repeated, numbers made huge or NaN, junk): `decodeShared` must then give the scene with the
 * engine, or the scene with an `invalid-engine` LinkError from the core's own planner check.
 *
 * A case edits the scene's value tree (numbers made huge, negative, NaN-as-string or 1e308,
 * arrays emptied or made huge, values nested 10,000 deep, wrong types, keys dropped or added),
 * deflates the JSON and base64url-encodes it, then may edit the raw layers too: the DEFLATE bytes
 * (flipped bits, truncation, junk appended) or the link text (characters replaced, cut to an
 * impossible length, stretched past the length cap). fast-check draws the cases from a seed
 * (`PROPTEST_RNG_SEED` when set, as scripts/test.sh sets it in CI) and prints it with the
 * shrunk case when one fails. The links are deflated with node:zlib (synchronous, so that
 * 10,000 cases take a few seconds); the decoder inflates them with the page's
 * `DecompressionStream`.
 */
import { readFileSync } from 'node:fs';
import { deflateRawSync } from 'node:zlib';
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { LinkError, MAX_LINK_CHARS, MAX_SCENE_JSON_DEPTH, bytesToBase64url, decodeScene, decodeShared } from '../../web/share/link-codec';
import { checkPlannerEngine, initSync } from '../../web/wasm-pkg/stride_wasm.js';

// The core (built by scripts/build-wasm.sh) checks the engines, as in the page.
initSync({ module: readFileSync(new URL('../../web/wasm-pkg/stride_wasm_bg.wasm', import.meta.url)) });

const KINDS = ['link-too-long', 'not-base64url', 'not-deflate', 'json-too-large', 'not-utf8', 'not-json', 'invalid-scene'];
const SHIPPED_FLL = readFileSync(new URL('../../public/engines/layered_nav.fll', import.meta.url), 'utf8');
const EDITED_FLL = SHIPPED_FLL.replace('term: run    Triangle  2.500 3.200 3.900', 'term: run    Triangle  0.500 0.900 1.300');
const SCENES = ['sparse', 'semi-cluttered', 'cluttered'].map(
  (name) => JSON.parse(readFileSync(new URL(`../../public/scenes/${name}.json`, import.meta.url), 'utf8')) as Record<string, unknown>,
);
/**
 * The shipped scenes, the cluttered one with a planner choice (the `planner` field's system,
 * helpers and chooser), and the first again with an edited engine (the last seed).
 */
const SEEDS = [
  ...SCENES,
  { ...SCENES[2]!, planner: { system: 'paper', navigation_field: true, lookahead: false, progress_choice: true, chooser: 'greedy' } },
  { ...SCENES[0]!, planner: { engine_fll: EDITED_FLL } },
];
const ENGINE_SEED = SEEDS.length - 1;
const CASES = Number(process.env.STRIDE_FUZZ_CASES ?? 10_000);
const CASE_LIMIT_MS = 1000;
const DEEP = 10_000;

type Json = null | boolean | number | string | Json[] | { [k: string]: Json };

/** What an edit puts in place of a value. */
const REPLACEMENTS: (() => Json)[] = [
  () => 1e308,
  () => -1e308,
  () => -1,
  () => 0,
  () => 1.5,
  () => 4294967296,
  () => Number.MAX_SAFE_INTEGER + 2,
  () => 5e-324,
  () => 'NaN',
  () => 'Infinity',
  () => '-Infinity',
  () => '',
  () => null,
  () => true,
  () => [],
  () => ({}),
  () => 'é'.repeat(100_000),
  () => '\u0000"\\',
];

/** Marks a value to be written nested DEEP levels deep (a tree that deep is built as text). */
const NESTED_ARRAYS = '\u0002nested-arrays';
const NESTED_OBJECTS = '\u0002nested-objects';

function clone(v: unknown): Json {
  return JSON.parse(JSON.stringify(v)) as Json;
}

function toText(v: Json): string {
  return JSON.stringify(v).replace(/"\\u0002nested-(arrays|objects)"/g, (_, kind: string) =>
    kind === 'arrays' ? '['.repeat(DEEP) + '1' + ']'.repeat(DEEP) : '{"a":'.repeat(DEEP) + '1' + '}'.repeat(DEEP),
  );
}

/** One edit of the tree: `path` picks the node (each number an index among the children). */
function edit(root: Json, path: number[], kind: number, pick: number): { root: Json; what: string } {
  const steps: string[] = [];
  let parent: Json[] | { [k: string]: Json } | undefined;
  let key: string | number | undefined;
  let node = root;
  for (const p of path) {
    if (Array.isArray(node) && node.length > 0) {
      const i = p % node.length;
      [parent, key, node] = [node, i, node[i]!];
      steps.push(`[${i}]`);
    } else if (node !== null && typeof node === 'object' && !Array.isArray(node) && Object.keys(node).length > 0) {
      const keys = Object.keys(node);
      const k = keys[p % keys.length]!;
      [parent, key, node] = [node, k, node[k]!];
      steps.push(`.${k}`);
    } else break;
  }
  const at = `$${steps.join('')}`;
  const put = (v: Json): void => {
    if (parent === undefined) root = v;
    else if (Array.isArray(parent)) parent[key as number] = v;
    else parent[key as string] = v;
  };
  switch (kind % 7) {
    case 0: {
      put(REPLACEMENTS[pick % REPLACEMENTS.length]!());
      return { root, what: `${at}: replaced (${pick % REPLACEMENTS.length})` };
    }
    case 1:
      put(pick % 2 === 0 ? NESTED_ARRAYS : NESTED_OBJECTS);
      return { root, what: `${at}: nested ${DEEP} deep` };
    case 2:
      if (Array.isArray(node) && node.length > 0) {
        const len = [1_000, 10_000, 60_000][pick % 3]!;
        // Many elements, not megabytes: a big or deeply nested element becomes a number.
        const first = node[0]!;
        const big = JSON.stringify(first).length > 64 || (typeof first === 'string' && first.startsWith('\u0002'));
        const composite = typeof first === 'object' && first !== null;
        const element = big || (composite && len > 10_000) ? 0 : first;
        // A copy each: a later edit of one element must not change them all.
        put(Array.from({ length: len }, () => (composite && element !== 0 ? clone(element) : element)));
        return { root, what: `${at}: array grown to ${len}` };
      }
      put([]);
      return { root, what: `${at}: emptied` };
    case 3:
      if (node !== null && typeof node === 'object' && !Array.isArray(node)) {
        const keys = Object.keys(node);
        if (keys.length > 0) {
          const k = keys[pick % keys.length]!;
          delete node[k];
          return { root, what: `${at}: key ${k} dropped` };
        }
      }
      if (parent !== undefined && !Array.isArray(parent)) delete parent[key as string];
      return { root, what: `${at}: dropped` };
    case 4:
      if (node !== null && typeof node === 'object' && !Array.isArray(node)) {
        node[['unexpected', '__proto__', 'shape', 'version'][pick % 4]!] = 1;
        return { root, what: `${at}: a key added` };
      }
      put(typeof node === 'number' ? String(node) : 7);
      return { root, what: `${at}: type changed` };
    case 5:
      if (typeof node === 'number') {
        put(node * [-1, 1e300, 1e-300, 2][pick % 4]!);
        return { root, what: `${at}: number scaled` };
      }
      put(typeof node === 'string' ? 3 : 'x');
      return { root, what: `${at}: wrong type` };
    default:
      if (Array.isArray(node) && node.length > 0) {
        node.splice(pick % node.length, 1);
        return { root, what: `${at}: element dropped` };
      }
      put(['box', 'cylinder', 'polygon', 'cone', 1][pick % 5] as Json);
      return { root, what: `${at}: replaced by a shape name` };
  }
}

/** What a line-wise edit of an engine puts in: numbers, names and junk the FLL reader must refuse or take. */
const FLL_WORDS = ['1e308', '-1e308', 'NaN', 'nan', 'inf', '-0', '1e999', '', 'Engine:', 'term:', 'rule: if', 'Centroid 0', 'Centroid 1000000000', '\u0000', 'é'.repeat(50), '#'];

/** A line-wise edit of an engine's FLL text. */
function editFll(fll: string, kind: number, at: number, pick: number): { fll: string; what: string } {
  const lines = fll.split('\n');
  const i = at % lines.length;
  const word = FLL_WORDS[pick % FLL_WORDS.length]!;
  switch (kind % 7) {
    case 0:
      return { fll: lines.slice(0, i).join('\n'), what: `engine cut after line ${i}` };
    case 1:
      lines.splice(i, 1);
      return { fll: lines.join('\n'), what: `engine line ${i + 1} dropped` };
    case 2: {
      const n = [2, 100, 2_000][pick % 3]!;
      lines.splice(i, 0, ...Array.from({ length: n }, () => lines[i]!));
      return { fll: lines.join('\n'), what: `engine line ${i + 1} repeated ${n} times` };
    }
    case 3: {
      const words = lines[i]!.split(/(\s+)/);
      const w = (pick >> 4) % Math.max(1, words.length);
      words[w] = word;
      lines[i] = words.join('');
      return { fll: lines.join('\n'), what: `engine line ${i + 1} word ${w} -> ${JSON.stringify(word)}` };
    }
    case 4:
      lines[i] = lines[i]!.replace(/-?\d+\.\d+/g, word);
      return { fll: lines.join('\n'), what: `engine line ${i + 1} numbers -> ${JSON.stringify(word)}` };
    case 5: {
      const c = fll.length === 0 ? 0 : (at * 7919) % fll.length;
      return { fll: fll.slice(0, c) + word + fll.slice(c + 1), what: `engine character ${c} -> ${JSON.stringify(word)}` };
    }
    default:
      return { fll: lines.map((l) => l.replace(/\b(goal_angle|obstacle_distance|speed|mask)\b/g, `$1${pick % 3}`)).join('\n'), what: 'engine variables renamed' };
  }
}

/** A raw edit of the DEFLATE bytes or of the link text. */
function raw(link: string, bytes: Uint8Array, kind: number, at: number, value: number): { link: string; what: string } {
  switch (kind % 6) {
    case 0: {
      const b = bytes.slice();
      if (b.length > 0) b[at % b.length]! ^= 1 << (value % 8);
      return { link: bytesToBase64url(b), what: `DEFLATE bit flipped at ${at % Math.max(1, b.length)}` };
    }
    case 1:
      return { link: bytesToBase64url(bytes.slice(0, at % Math.max(1, bytes.length))), what: 'DEFLATE truncated' };
    case 2: {
      const junk = new Uint8Array(1 + (value % 16)).fill(value & 0xff);
      return { link: bytesToBase64url(new Uint8Array([...bytes, ...junk])), what: 'junk after the DEFLATE stream' };
    }
    case 3: {
      const c = 'A_-=+/.%~ é\n'[value % 12]!;
      const i = at % Math.max(1, link.length);
      return { link: link.slice(0, i) + c + link.slice(i + 1), what: `link character ${i} -> ${JSON.stringify(c)}` };
    }
    case 4: {
      const n = at % Math.max(1, link.length);
      return { link: link.slice(0, n - (n % 4) + 1), what: 'link cut to a length of 4n+1' };
    }
    default:
      return { link: link + 'A'.repeat(MAX_LINK_CHARS), what: 'link stretched past the length cap' };
  }
}

const editArb = fc.record({
  path: fc.array(fc.nat(), { maxLength: 6 }),
  kind: fc.nat(),
  pick: fc.nat(),
});
const caseArb = fc.record({
  seed: fc.nat({ max: SEEDS.length - 1 }),
  edits: fc.array(editArb, { minLength: 0, maxLength: 3 }),
  raw: fc.option(fc.record({ kind: fc.nat(), at: fc.nat(), value: fc.nat() }), { freq: 4 }),
  fll: fc.array(fc.record({ kind: fc.nat(), at: fc.nat(), pick: fc.nat() }), { maxLength: 3 }),
});

describe('share-link decoder fuzz', () => {
  it(`decodes ${CASES} mutated links to a scene (and its engine) or a LinkError, each within 1 s`, async () => {
    const seed = process.env.PROPTEST_RNG_SEED === undefined ? undefined : Number(process.env.PROPTEST_RNG_SEED);
    let decoded = 0;
    let engines = 0;
    let enginesRefused = 0;
    let slowest = 0;
    let decoding = 0;
    const started = performance.now();
    await fc.assert(
      fc.asyncProperty(caseArb, async (c) => {
        let root = clone(SEEDS[c.seed]);
        const what: string[] = [`seed ${c.seed}`];
        if (c.seed === ENGINE_SEED) {
          let fll = EDITED_FLL;
          for (const e of c.fll) {
            const r = editFll(fll, e.kind, e.at, e.pick);
            fll = r.fll;
            what.push(r.what);
          }
          (root as { planner: { engine_fll: string } }).planner.engine_fll = fll;
        }
        for (const e of c.edits) {
          const r = edit(root, e.path, e.kind, e.pick);
          root = r.root;
          what.push(r.what);
        }
        const bytes = new Uint8Array(deflateRawSync(Buffer.from(toText(root), 'utf8')));
        let link = bytesToBase64url(bytes);
        if (c.raw !== null) {
          const r = raw(link, bytes, c.raw.kind, c.raw.at, c.raw.value);
          link = r.link;
          what.push(r.what);
        }
        const t0 = performance.now();
        let error: unknown;
        let scene: unknown;
        let engineError: unknown;
        let engine: unknown;
        try {
          if (c.seed === ENGINE_SEED) {
            const shared = await decodeShared(link, undefined, checkPlannerEngine);
            ({ scene, engine, engineError } = shared);
          } else scene = await decodeScene(link);
        } catch (e) {
          error = e;
        }
        const ms = performance.now() - t0;
        slowest = Math.max(slowest, ms);
        decoding += ms;
        // Checked by hand, and `expect` called only to report a failure: it costs more than a case.
        const where = (): string => what.join('; ');
        if (ms >= CASE_LIMIT_MS) expect.fail(`${where()}: took ${ms.toFixed(0)} ms`);
        if (engineError !== undefined) {
          enginesRefused++;
          if (!(engineError instanceof LinkError) || engineError.kind !== 'invalid-engine' || engineError.message.length < 30) {
            expect.fail(`${where()}: a refused engine without a LinkError and a message: ${String(engineError)}`);
          }
        } else if (typeof engine === 'string') engines++;
        if (error === undefined) {
          decoded++;
          // What decodes is a plain JSON object the page can copy.
          if (JSON.stringify(JSON.parse(JSON.stringify(scene))) !== JSON.stringify(scene)) {
            expect(JSON.parse(JSON.stringify(scene)), where()).toEqual(scene);
          }
        } else if (!(error instanceof LinkError) || !KINDS.includes(error.kind) || error.message.length < 10) {
          expect.fail(`${where()}: not a LinkError with a message: ${String(error)}`);
        }
      }),
      { numRuns: CASES, seed, endOnFailure: true },
    );
    const s = ((performance.now() - started) / 1000).toFixed(2);
    console.log(
      `share links: ${CASES} cases in ${s} s, ${(decoding / 1000).toFixed(2)} s decoding (${decoded} decoded, ${engines} with an engine taken, ${enginesRefused} engines refused; slowest ${slowest.toFixed(1)} ms)`,
    );
    // Both ways out of the engine check are reached.
    expect(engines).toBeGreaterThan(0);
    expect(enginesRefused).toBeGreaterThan(0);
    // The mutations leave some links valid: the run reaches the scene reader, not only the layers.
    expect(decoded).toBeGreaterThan(CASES / 50);
  }, 120_000);

  // Found by the run: unknown members are kept for the core to refuse, so a scene whose `planner`
  // held a value nested 10,000 deep decoded (without a validator) into a document that
  // `JSON.stringify` could not write back (a stack overflow, not a LinkError).
  it('refuses a scene nested deeper than the core reads', async () => {
    const link = (depth: number): string =>
      bytesToBase64url(
        new Uint8Array(
          deflateRawSync(
            Buffer.from(
              `{"version":1,"agent":{"position":[0,0]},"goal":[1,1],"planner":{"x":${'['.repeat(depth)}${']'.repeat(depth)},"s":"[[[["}}`,
            ),
          ),
        ),
      );
    const e = await decodeScene(link(10_000)).catch((x: unknown) => x);
    expect(e).toBeInstanceOf(LinkError);
    expect((e as LinkError).kind).toBe('invalid-scene');
    expect((e as LinkError).message).toMatch(/nested 10002 levels deep, more than the 128 accepted/);
    // At the limit (the document and planner are two levels), and brackets inside strings not counted.
    const ok = await decodeScene(link(MAX_SCENE_JSON_DEPTH - 2));
    expect(JSON.parse(JSON.stringify(ok))).toEqual(ok);
  });
});
