/**
 * The page's layers, bottom to top: each folder of web/ imports only from its own folder and
 * the folders below it, so that a lower layer never depends on a higher one (and nothing
 * depends on the application, app.ts, or the page's entry point, main.ts).
 */
import { describe, expect, it } from 'vitest';
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join, relative, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const WEB = fileURLToPath(new URL('../../web', import.meta.url));

/**
 * Bottom to top. `wasm-pkg` is the generated binding (only the bridge uses it); the bridge is
 * the typed layer over it; share/ and scene-doc/ are the scene document, its link and its edits;
 * plots/ draw plain data; policy/ and sim/ run the core's policies and walks; scene/ is the
 * three.js stage; ui/ the panels; app.ts and main.ts build the page from all of them.
 */
const LAYERS = ['wasm-pkg', 'bridge', 'share', 'scene-doc', 'plots', 'policy', 'sim', 'scene', 'ui', 'app'] as const;

function sources(dir: string): string[] {
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const path = join(dir, e.name);
    if (e.isDirectory()) return e.name === 'wasm-pkg' ? [] : sources(path);
    return /\.ts$/.test(e.name) ? [path] : [];
  });
}

/** The layer of a file of web/: its folder, or `app` for app.ts and main.ts. */
function layerOf(path: string): string {
  const parts = relative(WEB, path).split(sep);
  return parts.length === 1 ? 'app' : parts[0]!;
}

/** Every relative module a file imports, re-exports, or starts as a worker. */
function importsOf(text: string): string[] {
  const found: string[] = [];
  const patterns = [/\bfrom\s+'(\.[^']*)'/g, /\bimport\s*\(\s*'(\.[^']*)'\s*\)/g, /\bimport\s+'(\.[^']*)'/g, /new URL\(\s*'(\.[^']*)'/g];
  for (const re of patterns) for (const m of text.matchAll(re)) found.push(m[1]!);
  return found;
}

const files = sources(WEB);

describe('the layers of web/', () => {
  it('know every folder of web/', () => {
    expect(files.length).toBeGreaterThan(40);
    for (const f of files) expect(LAYERS, relative(WEB, f)).toContain(layerOf(f));
  });

  it('import only from their own layer and the layers below it', () => {
    const upward: string[] = [];
    for (const file of files) {
      const from = layerOf(file);
      for (const spec of importsOf(readFileSync(file, 'utf8'))) {
        const target = resolve(dirname(file), spec);
        const to = layerOf(target);
        const name = relative(WEB, target);
        const entry = name === 'app.ts' || name === 'app' || name === 'main.ts' || name === 'main';
        // main.ts builds the App: the only import of app.ts; nothing imports main.ts.
        const allowed = entry ? relative(WEB, file) === 'main.ts' && name.startsWith('app') : LAYERS.indexOf(to as never) <= LAYERS.indexOf(from as never);
        if (!allowed) upward.push(`${relative(WEB, file)} imports ${spec}`);
      }
    }
    expect(upward).toEqual([]);
  });

  it('keep the generated binding behind the bridge', () => {
    const direct = files.filter((f) => layerOf(f) !== 'bridge' && importsOf(readFileSync(f, 'utf8')).some((s) => s.includes('wasm-pkg')));
    expect(direct.map((f) => relative(WEB, f))).toEqual([]);
  });
});
