/**
 * The issue's "3 MB GLB with 7 clips" (#15), made at test time from a shared character: no such
 * file is shared, and none is committed. It is made the way real files get that large: the
 * Quaternius cyberpunk character (`Character.glb`, 0.87 MB, 22 clips) with
 *
 * - 7 of its clips, locomotion mixed with clips that are not, as an asset pack's file has them:
 *   Walk, Run, Run_Left (a strafe), Idle_Neutral, Death, Sword_Slash, Roll;
 * - its skinned mesh made denser: every triangle cut into 4 (each edge's midpoint a new vertex
 *   shared by both its triangles; position, normal and texture coordinates interpolated, the
 *   skin the two ends' joints with their weights averaged, the 4 largest kept): 30,080
 *   triangles and 22,411 vertices where the source has 7,520 and 7,778 (as a character a few
 *   times as detailed as this low-poly one);
 * - an embedded 1024 x 1024 base-colour texture (PNG, RGB) on its main material, the image a
 *   seeded pattern (colour bands, cells) with grain, so that it does not compress to almost
 *   nothing as a flat colour would;
 *
 * and only what those use written into the binary chunk (the other 15 clips' keys dropped):
 * 3,151,636 bytes, 1,614,784 of them the mesh, 1,399,712 the texture, 69,288 the clips' keys.
 * The same bytes every time (no randomness but a fixed seed); 0.4-0.8 s to make in Node.
 */
import { existsSync, readFileSync } from 'node:fs';
import { PNG } from 'pngjs';

export const CYBERPUNK = '../shared/motion-data/quaternius-cyberpunk-cc0/Character.glb';
/** The 7 clips kept, without the file's `CharacterArmature|` prefix. */
export const CLIPS_3MB = ['Walk', 'Run', 'Run_Left', 'Idle_Neutral', 'Death', 'Sword_Slash', 'Roll'];
const SUBDIVISIONS = 1;
const TEXTURE_SIDE = 1024;

type Accessor = { bufferView?: number; byteOffset?: number; componentType: number; count: number; type: string; normalized?: boolean; min?: number[]; max?: number[] };
type BufferView = { buffer: number; byteOffset?: number; byteLength: number; byteStride?: number; target?: number };
type Primitive = { attributes: Record<string, number>; indices?: number; mode?: number; material?: number; targets?: unknown[] };
type Gltf = {
  accessors: Accessor[];
  bufferViews: BufferView[];
  buffers: { byteLength: number }[];
  meshes: { name?: string; primitives: Primitive[] }[];
  skins?: { inverseBindMatrices?: number; joints: number[] }[];
  animations?: { name?: string; channels: unknown[]; samplers: { input: number; output: number; interpolation?: string }[] }[];
  images?: { bufferView?: number; mimeType?: string; name?: string }[];
  textures?: { sampler?: number; source: number }[];
  samplers?: Record<string, unknown>[];
  materials?: { name?: string; pbrMetallicRoughness?: { baseColorTexture?: { index: number }; baseColorFactor?: number[] } }[];
  extensionsUsed?: string[];
};

/** What the made file holds, for the test's log and docs/motion.md. */
export interface Glb3Mb {
  bytes: Buffer;
  clips: string[];
  vertices: number;
  triangles: number;
  sourceVertices: number;
  sourceTriangles: number;
  textureBytes: number;
  meshBytes: number;
  clipBytes: number;
}

const COMPONENTS: Record<string, number> = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 };
const FLOAT = 5126;
const UNSIGNED_SHORT = 5123;
const UNSIGNED_INT = 5125;

function readGlb(file: Buffer): { json: Gltf; bin: Buffer } {
  if (file.toString('ascii', 0, 4) !== 'glTF') throw new Error('not a GLB');
  const jsonLength = file.readUInt32LE(12);
  const json = JSON.parse(file.toString('utf8', 20, 20 + jsonLength)) as Gltf;
  const binStart = 20 + jsonLength;
  const binLength = file.readUInt32LE(binStart);
  return { json, bin: file.subarray(binStart + 8, binStart + 8 + binLength) };
}

function writeGlb(json: Gltf, bin: Buffer): Buffer {
  let text = JSON.stringify(json);
  while (Buffer.byteLength(text) % 4 !== 0) text += ' ';
  const jsonChunk = Buffer.from(text, 'utf8');
  const header = Buffer.alloc(12);
  header.write('glTF', 0, 'ascii');
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + jsonChunk.length + 8 + bin.length, 8);
  const chunk = (type: string, body: Buffer): Buffer => {
    const h = Buffer.alloc(8);
    h.writeUInt32LE(body.length, 0);
    h.write(type, 4, 'ascii');
    return Buffer.concat([h, body]);
  };
  return Buffer.concat([header, chunk('JSON', jsonChunk), chunk('BIN\0', bin)]);
}

/** An accessor's values as numbers (tightly packed views only, as the source has them). */
function readAccessor(json: Gltf, bin: Buffer, index: number): { values: number[]; width: number } {
  const a = json.accessors[index]!;
  const view = json.bufferViews[a.bufferView!]!;
  const width = COMPONENTS[a.type]!;
  const size = a.componentType === FLOAT || a.componentType === UNSIGNED_INT ? 4 : a.componentType === UNSIGNED_SHORT ? 2 : 1;
  if (view.byteStride !== undefined && view.byteStride !== width * size) throw new Error('interleaved views are not handled');
  const start = (view.byteOffset ?? 0) + (a.byteOffset ?? 0);
  const values: number[] = new Array(a.count * width);
  for (let i = 0; i < values.length; i++) {
    const at = start + i * size;
    values[i] =
      a.componentType === FLOAT ? bin.readFloatLE(at) : a.componentType === UNSIGNED_INT ? bin.readUInt32LE(at) : a.componentType === UNSIGNED_SHORT ? bin.readUInt16LE(at) : bin.readUInt8(at);
  }
  if (a.normalized) throw new Error('normalized accessors are not handled');
  return { values, width };
}

/** One primitive's vertices, each attribute a flat array, and its triangles. */
type Mesh = { attributes: Map<string, { values: number[]; width: number; componentType: number }>; indices: number[] };

/** Cuts every triangle into 4 at its edges' midpoints (a midpoint shared by the edge's two triangles). */
function subdivide(mesh: Mesh): Mesh {
  const position = mesh.attributes.get('POSITION')!;
  let count = position.values.length / 3;
  const out = new Map([...mesh.attributes].map(([k, a]) => [k, { ...a, values: a.values.slice() }]));
  const joints = out.get('JOINTS_0');
  const weights = out.get('WEIGHTS_0');
  const midpoints = new Map<number, number>();
  const midpoint = (a: number, b: number): number => {
    const key = Math.min(a, b) * 0x200000 + Math.max(a, b);
    const known = midpoints.get(key);
    if (known !== undefined) return known;
    for (const [name, attr] of out) {
      if (name === 'JOINTS_0' || name === 'WEIGHTS_0') continue;
      const w = attr.width;
      const v = Array.from({ length: w }, (_, i) => (attr.values[a * w + i]! + attr.values[b * w + i]!) / 2);
      if (name === 'NORMAL') {
        const n = Math.hypot(v[0]!, v[1]!, v[2]!) || 1;
        for (let i = 0; i < 3; i++) v[i] = v[i]! / n;
      }
      attr.values.push(...v);
    }
    if (joints && weights) {
      // The two ends' joints, each with its mean weight; the 4 largest kept, renormalised.
      const sum = new Map<number, number>();
      for (const end of [a, b]) {
        for (let i = 0; i < 4; i++) {
          const w = weights.values[end * 4 + i]!;
          if (w > 0) sum.set(joints.values[end * 4 + i]!, (sum.get(joints.values[end * 4 + i]!) ?? 0) + w / 2);
        }
      }
      const best = [...sum].sort((x, y) => y[1] - x[1] || x[0] - y[0]).slice(0, 4);
      const total = best.reduce((n, [, w]) => n + w, 0) || 1;
      for (let i = 0; i < 4; i++) {
        joints.values.push(best[i]?.[0] ?? 0);
        weights.values.push((best[i]?.[1] ?? 0) / total);
      }
    }
    midpoints.set(key, count);
    return count++;
  };
  const indices: number[] = [];
  for (let t = 0; t < mesh.indices.length; t += 3) {
    const [a, b, c] = [mesh.indices[t]!, mesh.indices[t + 1]!, mesh.indices[t + 2]!];
    const ab = midpoint(a, b);
    const bc = midpoint(b, c);
    const ca = midpoint(c, a);
    indices.push(a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca);
  }
  return { attributes: out, indices };
}

/** A deterministic texture: colour bands and cells, with grain in every pixel (as painted textures have). */
function texturePng(side: number): Buffer {
  const png = new PNG({ width: side, height: side, colorType: 2, inputColorType: 2, inputHasAlpha: false });
  const data = Buffer.alloc(side * side * 3);
  let seed = 0x9e3779b9;
  const random = (): number => {
    seed ^= seed << 13;
    seed ^= seed >>> 17;
    seed ^= seed << 5;
    return (seed >>> 0) / 0x100000000;
  };
  for (let y = 0; y < side; y++) {
    for (let x = 0; x < side; x++) {
      const cell = ((x >> 6) + (y >> 6)) % 2;
      const band = 0.5 + 0.5 * Math.sin((x + 2 * y) / 37);
      const grain = (random() - 0.5) * 7;
      const i = (y * side + x) * 3;
      data[i] = Math.max(0, Math.min(255, 150 + 60 * band + 25 * cell + grain));
      data[i + 1] = Math.max(0, Math.min(255, 140 + 40 * band - 20 * cell + grain));
      data[i + 2] = Math.max(0, Math.min(255, 130 + 50 * (1 - band) + grain));
    }
  }
  png.data = data;
  return PNG.sync.write(png, { colorType: 2, inputColorType: 2, inputHasAlpha: false });
}

/** The 3 MB GLB with 7 clips (see the header), or undefined when the shared character is absent. */
export function makeGlb3Mb(source = CYBERPUNK): Glb3Mb | undefined {
  if (!existsSync(source)) return undefined;
  const { json, bin } = readGlb(readFileSync(source));
  if (json.extensionsUsed?.length) throw new Error(`${source}: extensions ${json.extensionsUsed.join(', ')} are not handled`);
  const views: Buffer[] = [];
  let offset = 0;
  const bufferViews: BufferView[] = [];
  const accessors: Accessor[] = [];
  const addView = (bytes: Buffer, target?: number): number => {
    bufferViews.push({ buffer: 0, byteOffset: offset, byteLength: bytes.length, ...(target ? { target } : {}) });
    const padded = Buffer.concat([bytes, Buffer.alloc((4 - (bytes.length % 4)) % 4)]);
    views.push(padded);
    offset += padded.length;
    return bufferViews.length - 1;
  };
  // An accessor of the source copied as it is.
  const copied = new Map<number, number>();
  const copy = (index: number): number => {
    const known = copied.get(index);
    if (known !== undefined) return known;
    const a = json.accessors[index]!;
    const view = json.bufferViews[a.bufferView!]!;
    const start = (view.byteOffset ?? 0) + (a.byteOffset ?? 0);
    const bytes = bin.subarray(start, start + view.byteLength - (a.byteOffset ?? 0));
    const { byteOffset: _, ...rest } = a;
    accessors.push({ ...rest, bufferView: addView(Buffer.from(bytes), view.target) });
    copied.set(index, accessors.length - 1);
    return accessors.length - 1;
  };
  const addAccessor = (values: number[], width: number, componentType: number, target: number, bounds = false): number => {
    const size = componentType === UNSIGNED_SHORT ? 2 : 4;
    const bytes = Buffer.alloc(values.length * size);
    values.forEach((v, i) => {
      if (componentType === FLOAT) bytes.writeFloatLE(v, i * 4);
      else if (componentType === UNSIGNED_INT) bytes.writeUInt32LE(v, i * 4);
      else bytes.writeUInt16LE(v, i * 2);
    });
    const type = Object.keys(COMPONENTS).find((k) => COMPONENTS[k] === width)!;
    const accessor: Accessor = { bufferView: addView(bytes, target), componentType, count: values.length / width, type };
    if (bounds) {
      const min = new Array<number>(width).fill(Infinity);
      const max = new Array<number>(width).fill(-Infinity);
      values.forEach((v, i) => {
        min[i % width] = Math.min(min[i % width]!, v);
        max[i % width] = Math.max(max[i % width]!, v);
      });
      accessor.min = min.map(Math.fround);
      accessor.max = max.map(Math.fround);
    }
    accessors.push(accessor);
    return accessors.length - 1;
  };

  // The mesh, made denser.
  let sourceVertices = 0;
  let sourceTriangles = 0;
  let vertices = 0;
  let triangles = 0;
  for (const mesh of json.meshes) {
    for (const p of mesh.primitives) {
      if ((p.mode ?? 4) !== 4 || p.indices === undefined || p.targets) throw new Error(`${source}: only indexed triangles without morph targets are handled`);
      let m: Mesh = {
        attributes: new Map(
          Object.entries(p.attributes).map(([name, index]) => {
            const { values, width } = readAccessor(json, bin, index);
            return [name, { values, width, componentType: json.accessors[index]!.componentType }];
          }),
        ),
        indices: readAccessor(json, bin, p.indices).values,
      };
      sourceVertices += m.attributes.get('POSITION')!.values.length / 3;
      sourceTriangles += m.indices.length / 3;
      for (let i = 0; i < SUBDIVISIONS; i++) m = subdivide(m);
      const count = m.attributes.get('POSITION')!.values.length / 3;
      vertices += count;
      triangles += m.indices.length / 3;
      p.attributes = Object.fromEntries(
        [...m.attributes].map(([name, a]) => [name, addAccessor(a.values, a.width, name === 'JOINTS_0' ? UNSIGNED_SHORT : FLOAT, 34962, name === 'POSITION')]),
      );
      p.indices = addAccessor(m.indices, 1, count > 0xffff ? UNSIGNED_INT : UNSIGNED_SHORT, 34963);
    }
  }
  const meshBytes = offset;
  for (const skin of json.skins ?? []) if (skin.inverseBindMatrices !== undefined) skin.inverseBindMatrices = copy(skin.inverseBindMatrices);

  // The 7 clips.
  const prefix = /^CharacterArmature\|/;
  const kept = (json.animations ?? []).filter((a) => CLIPS_3MB.includes((a.name ?? '').replace(prefix, '')));
  if (kept.length !== CLIPS_3MB.length) throw new Error(`${source}: found ${kept.length} of the clips ${CLIPS_3MB.join(', ')}`);
  const clipsStart = offset;
  for (const a of kept) for (const s of a.samplers) [s.input, s.output] = [copy(s.input), copy(s.output)];
  json.animations = kept;
  const clipBytes = offset - clipsStart;

  // The texture, on the main material.
  const image = texturePng(TEXTURE_SIDE);
  json.images = [{ bufferView: addView(image), mimeType: 'image/png', name: 'Character_BaseColor' }];
  json.samplers = [{ magFilter: 9729, minFilter: 9987, wrapS: 10497, wrapT: 10497 }];
  json.textures = [{ sampler: 0, source: 0 }];
  const main = json.materials?.[0];
  if (main) main.pbrMetallicRoughness = { ...main.pbrMetallicRoughness, baseColorTexture: { index: 0 }, baseColorFactor: [1, 1, 1, 1] };

  json.accessors = accessors;
  json.bufferViews = bufferViews;
  const data = Buffer.concat(views);
  json.buffers = [{ byteLength: data.length }];
  return {
    bytes: writeGlb(json, data),
    clips: kept.map((a) => a.name ?? ''),
    vertices,
    triangles,
    sourceVertices,
    sourceTriangles,
    textureBytes: image.length,
    meshBytes,
    clipBytes,
  };
}
