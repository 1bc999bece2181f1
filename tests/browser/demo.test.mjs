// The demo page as tools/demo.sh serves it (www/ at /, the package at
// /node_modules/pde-face/), on each backend: the face loads, a preset
// animates it, no console errors. Screenshots go to target/browser-artifacts/.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { ARTIFACTS, ROOT, browser, serve } from './harness.mjs';

let server, chrome;
before(async () => {
  server = await serve({ '/': join(ROOT, 'www'), '/node_modules/pde-face/': join(ROOT, 'pkg') });
  chrome = await browser();
});
after(async () => {
  await chrome?.close();
  await server?.close();
});

for (const backend of ['webgpu', 'webgl2']) {
  test(`the demo page on ${backend}`, async (t) => {
    const page = await chrome.page();
    await page.goto(`${server.url}/?backend=${backend}`);
    const loaded = await page.evaluate(
      () =>
        new Promise((resolve) => {
          const el = document.getElementById('face');
          if (el.loaded) resolve({ renderer: el.renderer });
          el.addEventListener('load', (e) => resolve({ renderer: e.detail.renderer }));
          el.addEventListener('error', (e) => resolve({ error: `${e.detail.type}: ${e.detail.message}` }));
        }),
    );
    if (backend === 'webgpu' && loaded.error?.startsWith('webgl-unsupported')) {
      t.skip(`WebGPU is not available in this Chromium (${loaded.error})`);
      return;
    }
    assert.equal(loaded.renderer, backend, JSON.stringify(loaded));
    mkdirSync(ARTIFACTS, { recursive: true });
    await page.screenshot({ path: join(ARTIFACTS, `demo-${backend}.png`) });
    await page.click('button[data-spec="smile"]');
    await page.waitForFunction(() => document.getElementById('expression').value === 'smile');
    await page.waitForTimeout(700);
    await page.screenshot({ path: join(ARTIFACTS, `demo-${backend}-smile.png`) });
    assert.deepEqual(page.problems, []);
    await page.close();
  });
}
