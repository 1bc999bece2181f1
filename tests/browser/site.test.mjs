// The online demo as a static site (tools/static_site.py), served by a plain
// static server that knows nothing of the project (Python's http.server)
// from a sub-path, as a project page on a static host would be: the demo
// loads a face on each backend, the benchmark page finds three.js, and no
// request fails.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT, browser, faceLoaded } from './harness.mjs';

const SUB = '/some/project/';
const work = mkdtempSync(join(tmpdir(), 'pde-face-site-'));
let chrome, server, url;

before(async () => {
  execFileSync('python3', [join(ROOT, 'tools', 'static_site.py'), join(work, SUB)], { stdio: ['ignore', 'pipe', 'inherit'] });
  server = spawn('python3', ['-u', '-m', 'http.server', '0', '--bind', '127.0.0.1', '--directory', work], {
    stdio: ['ignore', 'pipe', 'ignore'],
  });
  // It says where it listens once it does.
  url = await new Promise((resolve, reject) => {
    let said = '';
    server.stdout.on('data', (chunk) => {
      said += chunk;
      const port = said.match(/port (\d+)/)?.[1];
      if (port) resolve(`http://127.0.0.1:${port}`);
    });
    server.once('exit', (code) => reject(new Error(`http.server exited with ${code}: ${said}`)));
  });
  chrome = await browser();
});
after(async () => {
  await chrome?.close();
  server?.kill();
  rmSync(work, { recursive: true, force: true });
});

/** A page that records every response that failed. */
async function page() {
  const p = await chrome.page();
  p.failed = [];
  p.on('response', (r) => {
    if (r.status() >= 400) p.failed.push(`${r.status()} ${r.url()}`);
  });
  p.on('requestfailed', (r) => p.failed.push(`failed ${r.url()}`));
  return p;
}

for (const backend of ['webgpu', 'webgl2']) {
  test(`the static site's demo loads a face from a sub-path on ${backend}`, async () => {
    const p = await page();
    await p.goto(`${url}${SUB}?backend=${backend}`);
    const loaded = await faceLoaded(p, '#face');
    assert.equal(loaded.renderer, backend, JSON.stringify(loaded));
    // A frame drawn, counted by the element itself.
    await p.waitForFunction(() => document.getElementById('face').frames > 0);
    await p.waitForSelector('body[data-ready]');
    assert.deepEqual(p.failed, [], 'every request of the page was served');
    assert.deepEqual(p.problems, [], 'no console errors');
    await p.close();
  });
}

test("the static site's benchmark page finds three.js beside the package", async () => {
  const p = await page();
  await p.goto(`${url}${SUB}bench/?backend=webgl2`);
  // The module bench.js imports, by the same relative path.
  const revision = await p.evaluate(() =>
    import(new URL('../node_modules/three/build/three.module.js', location.href)).then((m) => m.REVISION),
  );
  assert.match(revision, /^\d+$/);
  assert.deepEqual(p.failed, [], 'every request of the page was served');
  await p.close();
});
