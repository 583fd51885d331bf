/**
 * Share links: `#scene=` + unpadded base64url of the raw-DEFLATE-compressed scene JSON.
 *
 * Decoding is defensive: the link is data from anyone. Its length is capped before anything is
 * decoded, and inflation stops as soon as the output passes a cap, so a small "deflate bomb"
 * cannot make the page allocate without bound. Every failure is a `LinkError` whose `kind` says
 * which stage refused the link and whose message says it in words.
 */
import { readSceneShape, splitEngine, withEngine, type SceneDoc } from './scene-doc';

export const FRAGMENT_KEY = 'scene';
/** Longest `#scene=` value accepted, characters (about 48 KB of compressed data). */
export const MAX_LINK_CHARS = 64 * 1024;
/** Largest scene JSON a link may inflate to, bytes (a scene at the core's limits fits). */
export const MAX_SCENE_JSON_BYTES = 512 * 1024;
/**
 * Deepest nesting of arrays and objects accepted: the core's JSON reader stops at 128 levels,
 * and a document much deeper parses here but overflows the stack when written out again
 * (`JSON.stringify`, `cloneScene`).
 */
export const MAX_SCENE_JSON_DEPTH = 128;

export type LinkErrorKind =
  | 'link-too-long'
  | 'not-base64url'
  | 'not-deflate'
  | 'json-too-large'
  | 'not-utf8'
  | 'not-json'
  | 'invalid-scene'
  | 'invalid-engine';

export class LinkError extends Error {
  override name = 'LinkError';
  constructor(
    readonly kind: LinkErrorKind,
    message: string,
  ) {
    super(message);
  }
}

/**
 * Longest FLL engine a link may carry, characters: the shipped one is about 8,000; an engine
 * this long still fits the link once compressed only if it repeats itself a lot.
 */
export const MAX_ENGINE_FLL_CHARS = 256 * 1024;

/** Checks an FLL engine for real (the core's planner), throwing an Error naming the line. */
export type EngineValidator = (fll: string) => void;

/** Checks a parsed scene for real (the core: `new World(json)`), throwing an Error naming the field. */
export type SceneValidator = (json: string) => void;

// ---- base64url ------------------------------------------------------------------------------

const BASE64URL = /^[A-Za-z0-9_-]*$/;

export function bytesToBase64url(bytes: Uint8Array): string {
  let binary = '';
  // Chunked: String.fromCharCode with a huge spread overflows the call stack.
  for (let i = 0; i < bytes.length; i += 0x8000) {
    binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  }
  return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

export function base64urlToBytes(text: string): Uint8Array {
  // A length of 4n+1 cannot come from any byte string.
  if (!BASE64URL.test(text) || text.length % 4 === 1) {
    const bad = [...text].find((c) => !/[A-Za-z0-9_-]/.test(c));
    const why = bad === undefined ? `its length ${text.length} is impossible` : `it contains ${JSON.stringify(bad)}`;
    throw new LinkError('not-base64url', `the share link is not base64url: ${why}`);
  }
  const padded = text.replace(/-/g, '+').replace(/_/g, '/') + '='.repeat((4 - (text.length % 4)) % 4);
  const binary = atob(padded);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

// ---- raw DEFLATE ----------------------------------------------------------------------------

export async function deflateRaw(bytes: Uint8Array): Promise<Uint8Array> {
  const stream = new Blob([bytes as BlobPart]).stream().pipeThrough(new CompressionStream('deflate-raw'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

/** Inflates, refusing (and cancelling the stream) as soon as the output passes `limit` bytes. */
export async function inflateRawLimited(bytes: Uint8Array, limit: number): Promise<Uint8Array> {
  const reader = new Blob([bytes as BlobPart]).stream().pipeThrough(new DecompressionStream('deflate-raw')).getReader();
  const chunks: Uint8Array[] = [];
  let total = 0;
  try {
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      total += value.byteLength;
      if (total > limit) {
        await reader.cancel().catch(() => undefined);
        throw new LinkError('json-too-large', `the share link inflates to more than ${limit} bytes, the most a scene may have`);
      }
      chunks.push(value);
    }
  } catch (e) {
    if (e instanceof LinkError) throw e;
    throw new LinkError('not-deflate', 'the share link is truncated or not DEFLATE-compressed data');
  }
  const out = new Uint8Array(total);
  let at = 0;
  for (const c of chunks) {
    out.set(c, at);
    at += c.byteLength;
  }
  return out;
}

// ---- scene <-> fragment value ---------------------------------------------------------------

/** The `#scene=` value of a scene (without the `#scene=`). */
export async function encodeScene(doc: SceneDoc): Promise<string> {
  return bytesToBase64url(await deflateRaw(new TextEncoder().encode(JSON.stringify(doc))));
}

/** The scene of a `#scene=` value; throws `LinkError` only. */
export async function decodeScene(value: string, validate?: SceneValidator): Promise<SceneDoc> {
  if (value.length > MAX_LINK_CHARS) {
    throw new LinkError('link-too-long', `the share link is ${value.length} characters long, more than the ${MAX_LINK_CHARS} accepted`);
  }
  if (value.length === 0) throw new LinkError('not-deflate', 'the share link is empty');
  const inflated = await inflateRawLimited(base64urlToBytes(value), MAX_SCENE_JSON_BYTES);
  let json: string;
  try {
    json = new TextDecoder('utf-8', { fatal: true }).decode(inflated);
  } catch {
    throw new LinkError('not-utf8', 'the share link does not hold UTF-8 text');
  }
  let parsed: unknown;
  try {
    parsed = JSON.parse(json);
  } catch (e) {
    throw new LinkError('not-json', `the share link does not hold JSON (${e instanceof Error ? e.message : String(e)})`);
  }
  // Checked on the text: the parsed value is what is too deep to walk.
  const depth = nestingDepth(json);
  if (depth > MAX_SCENE_JSON_DEPTH) {
    throw new LinkError(
      'invalid-scene',
      `the shared scene is not valid: its values are nested ${depth} levels deep, more than the ${MAX_SCENE_JSON_DEPTH} accepted`,
    );
  }
  try {
    // The core first: it is the authority, and its messages name the field.
    validate?.(json);
    return readSceneShape(parsed);
  } catch (e) {
    throw new LinkError('invalid-scene', `the shared scene is not valid: ${e instanceof Error ? e.message : String(e)}`);
  }
}

/** The deepest nesting of arrays and objects in a JSON text (brackets inside strings are not counted). */
function nestingDepth(json: string): number {
  let depth = 0;
  let deepest = 0;
  let inString = false;
  for (let i = 0; i < json.length; i++) {
    const c = json.charCodeAt(i);
    if (inString) {
      if (c === 0x5c) i++; // a backslash escapes the next character
      else if (c === 0x22) inString = false;
    } else if (c === 0x22) inString = true;
    else if (c === 0x5b || c === 0x7b) deepest = Math.max(deepest, ++depth);
    else if (c === 0x5d || c === 0x7d) depth--;
  }
  return deepest;
}

/** The `#scene=` value in a location hash (`#scene=...&other=...`), or undefined. */
export function sceneValueOfHash(hash: string): string | undefined {
  const params = new URLSearchParams(hash.startsWith('#') ? hash.slice(1) : hash);
  return params.get(FRAGMENT_KEY) ?? undefined;
}

/** `url` with its fragment replaced by `#scene=<value>`. */
export function withSceneFragment(url: string, value: string): string {
  const base = url.split('#', 1)[0] ?? url;
  return `${base}#${FRAGMENT_KEY}=${value}`;
}

// ---- scene and engine <-> fragment value ----------------------------------------------------

/** A shared link's scene, and the edited engine it carried (undefined: the shipped one). */
export interface SharedWalk {
  scene: SceneDoc;
  engine: string | undefined;
  /** Why the link's engine was refused (the scene stands, with the shipped engine). */
  engineError: LinkError | undefined;
}

/**
 * The scene and engine of a `#scene=` value: the scene as `decodeScene` reads it (throwing
 * `LinkError` only), then its `planner.engine_fll`, checked by `validateEngine`. A bad engine
 * does not refuse the link: the scene is kept, the engine left out and `engineError` says why.
 */
export async function decodeShared(value: string, validate?: SceneValidator, validateEngine?: EngineValidator): Promise<SharedWalk> {
  const { scene, engine } = splitEngine(await decodeScene(value, validate));
  if (engine === undefined) return { scene, engine: undefined, engineError: undefined };
  const refuse = (why: string): SharedWalk => ({
    scene,
    engine: undefined,
    engineError: new LinkError('invalid-engine', `the shared engine is not valid: ${why}`),
  });
  if (typeof engine !== 'string') return refuse(`scene.planner.engine_fll: expected FLL text, found ${typeof engine}`);
  if (engine.length > MAX_ENGINE_FLL_CHARS) {
    return refuse(`it is ${engine.length} characters long, more than the ${MAX_ENGINE_FLL_CHARS} accepted`);
  }
  try {
    validateEngine?.(engine);
  } catch (e) {
    return refuse(e instanceof Error ? e.message : String(e));
  }
  return { scene, engine, engineError: undefined };
}

/** What `encodeShared` wrote: the `#scene=` value, and whether the engine had to be left out. */
export interface EncodedWalk {
  value: string;
  /** The engine made the link longer than a link may be: the link holds the scene only. */
  engineLeftOut: boolean;
}

/**
 * The `#scene=` value of a scene and the engine to carry (undefined: the shipped one, which a
 * link never carries). An engine that would make the link longer than `MAX_LINK_CHARS`, or
 * inflate past `MAX_SCENE_JSON_BYTES`, is left out and `engineLeftOut` says so.
 */
export async function encodeShared(doc: SceneDoc, engine: string | undefined): Promise<EncodedWalk> {
  if (engine !== undefined) {
    const json = new TextEncoder().encode(JSON.stringify(withEngine(doc, engine)));
    if (json.byteLength <= MAX_SCENE_JSON_BYTES && engine.length <= MAX_ENGINE_FLL_CHARS) {
      const value = bytesToBase64url(await deflateRaw(json));
      if (value.length <= MAX_LINK_CHARS) return { value, engineLeftOut: false };
    }
  }
  return { value: await encodeScene(withEngine(doc, undefined)), engineLeftOut: engine !== undefined };
}
