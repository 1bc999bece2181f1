#!/usr/bin/env node
// The update in wasm, in Node and in headless Chromium, beside the native
// figure from criterion on the same machine (benches/update.rs):
//
//   node tools/bench-wasm.mjs        (after tools/build.py)
//
// Prints medians in µs and the ratio wasm / native (the target: within 2×).
import { execFileSync } from 'node:child_process';
import { measure } from '../tests/browser/pages/bench-loops.js';
import { UNTHROTTLED, browser, serve, ROOT } from '../tests/browser/harness.mjs';

const rows = [];

console.error('bench-wasm: native (criterion, benches/update.rs)…');
// The default options (order 6), as the wasm Face has them.
const out = execFileSync('cargo', ['bench', '--quiet', '--bench', 'update', '--', '--output-format', 'bencher', 'expression (re-solve|blend) order 6'], { cwd: ROOT, encoding: 'utf8' });
const native = {};
for (const line of out.split('\n')) {
  const m = /^test expression (re-solve|blend) order 6 31x41 \.\.\. bench:\s+([\d,]+) ns\/iter/.exec(line);
  if (m) native[m[1] === 're-solve' ? 'resolve_us' : 'blend_us'] = Number(m[2].replace(/,/g, '')) / 1000;
}
// Criterion's blend is the blend and the mesh.
rows.push({ where: 'native (criterion)', resolve_us: native.resolve_us, blend_mesh_us: native.blend_us });

console.error('bench-wasm: Node (solver variant)…');
const { Face } = await import('../pkg/node.js');
rows.push({ where: `Node ${process.version} (solver)`, ...measure(Face) });

const server = await serve();
const chrome = await browser(UNTHROTTLED);
try {
  for (const backend of ['webgpu', 'webgl2']) {
    console.error(`bench-wasm: Chromium (${backend} variant)…`);
    const page = await chrome.page();
    await page.goto(`${server.url}/tests/browser/pages/bench.html?backend=${backend}`);
    const r = await page.evaluate(() => window.benchResult);
    rows.push({ where: `Chromium (${r.variant})`, ...r });
    await page.close();
  }
} finally {
  await chrome.close();
  await server.close();
}

const f = (x) => (x === undefined ? '—' : x.toFixed(1)).padStart(8);
const ratio = (x, n) => (x && n ? `${(x / n).toFixed(2)}×` : '—').padStart(7);
console.log(`${'median µs, james 31×41'.padEnd(28)}${'re-solve'.padStart(8)}${'ratio'.padStart(7)}${'blend+mesh'.padStart(11)}${'ratio'.padStart(7)}${'blend'.padStart(8)}`);
for (const r of rows) {
  console.log(`${r.where.padEnd(28)}${f(r.resolve_us)}${ratio(r.resolve_us, native.resolve_us)} ${f(r.blend_mesh_us).padStart(10)}${ratio(r.blend_mesh_us, native.blend_us)}${f(r.blend_us)}`);
}
console.log('\n(native "blend+mesh" is criterion\'s blend; in wasm, "blend" is the rig\'s check alone: the fits are blended and the mesh made when asked for; the webgpu build has no CPU mesher, hence no re-solve or mesh)');
console.log(`\na tracker's frame, ARKit's 52 weights at 0.1 (setWeights: the names looked up, the rig's check), median µs:`);
for (const r of rows.filter((r) => r.weights_us !== undefined)) console.log(`${r.where.padEnd(28)}${f(r.weights_us)}`);
console.log(`\na new face (the model read, the rig's fits and tables made), median ms:`);
for (const r of rows.filter((r) => r.load_ms !== undefined)) console.log(`${r.where.padEnd(28)}${f(r.load_ms)}`);
console.log(`\nthe CPU's share of an expression change as a view uploads it (setExpression + View.prepare), median µs:`);
for (const r of rows.filter((r) => r.gpu_change_us !== undefined)) {
  console.log(`${r.where.padEnd(28)}GPU path (the fit table) ${f(r.gpu_change_us)}   CPU path (the mesh) ${f(r.cpu_change_us)}   (paths run: ${r.gpu_path}, ${r.cpu_path})`);
}
