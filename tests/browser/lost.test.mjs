// A lost GPU (issue 7, point 2): the device is destroyed (WebGPU) or the
// context lost (WEBGL_lose_context, WebGL2) under a face that is not
// animating, so that nothing draws to find it out. The element must say so
// (`error`, detail.type "context-lost"), keep its state, and draw the same
// face again by itself (the diagnostics give how long it took: about
// 150 ms on a quiet machine), with no exception escaping.
// Needs the package built (tools/build.py).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { ARTIFACTS, ROOT, animationFrames, session } from './harness.mjs';

const started = session();

for (const backend of ['webgpu', 'webgl2']) {
  test(`a lost GPU on ${backend}: context-lost, the same face drawn again by itself, twice over`, async (t) => {
    const page = await started.chrome.page();
    await page.addInitScript({ path: join(ROOT, 'tests/browser/pages/gpu-census.js') });
    await page.goto(`${started.server.url}/tests/browser/pages/element.html`);
    await page.waitForFunction(() => typeof window.makeFace === 'function');
    const first = await page.evaluate((b) => makeFace({ backend: b, background: '#ffffff', expression: 'smile:0.7, au2:0.5', 'camera-controls': '' }), backend);
    if (backend === 'webgpu' && first.event === 'error' && first.detail.type === 'webgl-unsupported') {
      t.skip(`WebGPU is not available in this Chromium (${first.detail.message})`);
      return;
    }
    assert.equal(first.event, 'load', JSON.stringify(first.detail));
    // A turned camera: part of the state the face must keep.
    await page.evaluate(() => {
      last.view.setCamera(18, 6, 1.15);
      last.setExpression(last.getAttribute('expression'));
    });
    await animationFrames(page);
    const element = page.locator('pde-face');
    mkdirSync(ARTIFACTS, { recursive: true });
    const before = await element.screenshot({ path: join(ARTIFACTS, `lost-${backend}-before.png`) });

    for (const round of [1, 2]) {
      const outcome = await page.evaluate(
        (b) =>
          new Promise((resolve) => {
            const events = [];
            const t0 = performance.now();
            last.addEventListener('error', (e) => events.push(`${e.detail.type}: ${e.detail.message}`));
            last.addEventListener(
              'context-restored',
              (e) => resolve({ events, ms: performance.now() - t0, reported: e.detail.ms, renderer: e.detail.renderer }),
              { once: true },
            );
            setTimeout(() => resolve({ events, ms: null }), 60000); // a ceiling, not a measure
            if (b === 'webgpu') gpuCensus.devices.at(-1).destroy();
            else gpuCensus.contexts.at(-1).getExtension('WEBGL_lose_context').loseContext();
          }),
        backend,
      );
      t.diagnostic(`round ${round}: ${JSON.stringify(outcome)}`);
      assert.equal(outcome.events.length, 1, `one error event: ${outcome.events}`);
      assert.match(outcome.events[0], /^context-lost: /);
      assert.ok(outcome.ms !== null, 'the face came back by itself (no context-restored within 60 s)');
      assert.equal(outcome.renderer, backend);
      await animationFrames(page);
      const after = await element.screenshot({ path: join(ARTIFACTS, `lost-${backend}-after-${round}.png`) });
      const diff = await page.evaluate(([a, b]) => meanDiff(a, b), [before.toString('base64'), after.toString('base64')]);
      t.diagnostic(`round ${round}: mean difference from before the loss ${diff.toFixed(3)} (0-255)`);
      assert.ok(diff < 1, `the same face, expression and camera as before (mean difference ${diff})`);
    }
    // It still works: a new expression changes the face.
    await page.evaluate(() => last.setExpression('frown'));
    await animationFrames(page);
    const frown = await element.screenshot();
    const changed = await page.evaluate(([a, b]) => meanDiff(a, b), [before.toString('base64'), frown.toString('base64')]);
    assert.ok(changed > 1, `a new expression after the restore changes the face (${changed})`);
    const census = await page.evaluate(() => ({ devices: gpuCensus.devices.length, contexts: gpuCensus.contexts.length }));
    t.diagnostic(`devices ${census.devices}, contexts ${census.contexts} (one per loss and the first)`);
    assert.deepEqual(page.problems, [], 'no exception escaped, no console error');
    await page.close();
  });
}
