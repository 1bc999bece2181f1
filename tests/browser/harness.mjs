// Shared by the browser tests: a static server on 127.0.0.1 for the
// repository (the built package is in pkg/), headless Chromium (Debian's,
// driven by playwright-core) with the flags that give both WebGPU and WebGL2,
// and the classes a .d.ts declares (read with TypeScript's parser).
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before } from 'node:test';
import { chromium } from 'playwright-core';
import ts from 'typescript';
import { DEMO_MOUNTS, ROOT, serve } from '../../tools/serve.mjs';

export { DEMO_MOUNTS, ROOT, serve };
/** Where the browser tests keep their screenshots, to look at. */
export const ARTIFACTS = join(ROOT, 'target', 'browser-artifacts');

/** The flags of ../../shared/notes/toolchain.md: WebGPU on SwiftShader's Vulkan, WebGL2 on SwiftShader. */
export const CHROMIUM_FLAGS = [
  '--no-sandbox', '--no-first-run', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--disable-quic', '--enable-unsafe-webgpu', '--enable-features=Vulkan',
  '--use-vulkan=swiftshader', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
];

/** Frames past the 16.7 ms rAF cap, for timing (an animating page then spins). */
export const UNTHROTTLED = ['--disable-gpu-vsync', '--disable-frame-rate-limit'];

export const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';

/** Headless Chromium with a fresh profile; `close()` removes the profile. */
export async function browser(extraFlags = []) {
  const profile = mkdtempSync(join(tmpdir(), 'pde-face-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    args: [...CHROMIUM_FLAGS, ...extraFlags],
    viewport: { width: 800, height: 600 },
  });
  return {
    context,
    async page() {
      const page = await context.newPage();
      page.problems = [];
      page.on('console', (m) => {
        if (m.type() === 'error') page.problems.push(`console error: ${m.text()}`);
      });
      page.on('pageerror', (e) => page.problems.push(`uncaught: ${e.message}`));
      return page;
    },
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/**
 * The static server and a browser for one test file: started before its
 * tests, closed after them. Read `.server` and `.chrome` in the tests.
 */
export function session(flags = []) {
  const started = {};
  before(async () => {
    started.server = await serve();
    started.chrome = await browser(flags);
  });
  after(async () => {
    await started.chrome?.close();
    await started.server?.close();
  });
  return started;
}

/**
 * Waits for the page's `<pde-face>` (the first that `selector` finds) to
 * load or fail: `{ renderer }`, or `{ error: "type: message" }`.
 */
export function faceLoaded(page, selector = 'pde-face') {
  return page.evaluate(
    (sel) =>
      new Promise((resolve) => {
        const el = document.querySelector(sel);
        if (el.loaded) resolve({ renderer: el.renderer });
        el.addEventListener('load', (e) => resolve({ renderer: e.detail.renderer }));
        el.addEventListener('error', (e) => resolve({ error: `${e.detail.type}: ${e.detail.message}` }));
      }),
    selector,
  );
}

/**
 * Resolves after `n` animation frames of the page. An element's tick is
 * itself an animation frame, asked for when something changes: two frames
 * after a change, its draw has run, however slow the machine (a wait on
 * frames, not on the clock).
 */
export function animationFrames(page, n = 2) {
  return page.evaluate(async (k) => {
    for (let i = 0; i < k; i++) await new Promise(requestAnimationFrame);
  }, n);
}

/** The public members of each class a .d.ts declares, as "name" or "static name" (through TypeScript's parser). */
export function declared(file) {
  const source = ts.createSourceFile(file, readFileSync(file, 'utf8'), ts.ScriptTarget.ES2022, true);
  const classes = {};
  const bases = {};
  const visit = (node) => {
    if (ts.isClassDeclaration(node) && node.name) {
      classes[node.name.text] = new Map();
      const base = node.heritageClauses?.find((h) => h.token === ts.SyntaxKind.ExtendsKeyword)?.types[0];
      if (base) bases[node.name.text] = base.expression.getText(source);
      for (const m of node.members) {
        const kinds = (m.modifiers ?? []).map((x) => x.kind);
        if (!m.name || kinds.includes(ts.SyntaxKind.PrivateKeyword)) continue;
        const name = `${kinds.includes(ts.SyntaxKind.StaticKeyword) ? 'static ' : ''}${m.name.getText(source)}`;
        classes[node.name.text].set(name, { optional: !!m.questionToken });
      }
    }
    ts.forEachChild(node, visit);
  };
  visit(source);
  // A class has its base's members too (declared in the same file).
  const all = (name) => new Map([...(classes[bases[name]] ? all(bases[name]) : []), ...classes[name]]);
  return Object.fromEntries(Object.keys(classes).map((name) => [name, all(name)]));
}
