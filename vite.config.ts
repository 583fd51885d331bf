/// <reference types="vitest/config" />
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { defineConfig, type Plugin } from 'vite';
import { playwright } from '@vitest/browser-playwright';

/** Flags for Debian's Chromium as root in a container with no GPU and a closed network. */
export const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-dev-shm-usage',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
];
/**
 * The opt-in WebAssembly fuzzy benchmark (`npm run bench:fuzzy-wasm`) reads its engine from the
 * reference data beside the project; an ordinary run leaves it empty.
 */
const NAV_BENCH = '../shared/fuzzy-reference/nav_bench.fll';
const NAV_BENCH_FLL =
  process.env.VITE_STRIDE_FUZZY_BENCH === '1' && existsSync(NAV_BENCH) ? readFileSync(NAV_BENCH, 'utf8') : '';

/**
 * The shared characters beside the project (absolute, for the browser tests to fetch through the
 * dev server's `/@fs/`), or '' where they are absent (the tests that need them skip).
 */
const SHARED_MOTION = existsSync('../shared/motion-data') ? resolve('../shared/motion-data') : '';

export const CHROMIUM_PATH = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';

/**
 * The built page allows only its own scripts and WebAssembly (no inline script, no eval).
 * Added at build time only: the dev server injects its own client for hot reload.
 */
function contentSecurityPolicy(): Plugin {
  const policy = [
    "default-src 'self'",
    "script-src 'self' 'wasm-unsafe-eval'",
    "worker-src 'self' blob:",
    "style-src 'self' 'unsafe-inline'",
    "img-src 'self' data: blob:",
    "connect-src 'self' blob: data:",
    "object-src 'none'",
    "base-uri 'none'",
  ].join('; ');
  return {
    name: 'stride-csp',
    apply: 'build',
    transformIndexHtml: () => [
      { tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: policy }, injectTo: 'head-prepend' },
    ],
  };
}

export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  plugins: [contentSecurityPolicy()],
  build: {
    outDir: '../dist',
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 800,
  },
  server: { host: '127.0.0.1', port: 5173, fs: { allow: ['..'] } },
  preview: { host: '127.0.0.1', port: 4173 },
  test: {
    root: '.',
    projects: [
      {
        extends: true,
        test: { name: 'unit', include: ['tests/unit/**/*.test.ts'], environment: 'node' },
      },
      {
        extends: true,
        define: { __STRIDE_NAV_BENCH_FLL__: JSON.stringify(NAV_BENCH_FLL), __STRIDE_SHARED_MOTION__: JSON.stringify(SHARED_MOTION) },
        test: {
          name: 'browser',
          include: ['tests/browser/**/*.test.ts'],
          browser: {
            enabled: true,
            headless: true,
            screenshotFailures: false,
            provider: playwright({ launchOptions: { executablePath: CHROMIUM_PATH, args: CHROMIUM_ARGS } }),
            instances: [{ browser: 'chromium' }],
          },
        },
      },
      {
        extends: true,
        test: {
          name: 'e2e',
          include: ['tests/e2e/**/*.test.ts'],
          environment: 'node',
          globalSetup: ['tests/e2e/serve-built-page.ts'],
          testTimeout: 60_000,
          hookTimeout: 60_000,
          fileParallelism: false,
        },
      },
    ],
  },
});
