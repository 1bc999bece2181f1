// No leaks (issue 7, point 5): 1 000 <pde-face> elements made and removed
// (ten at a time, each loaded before it goes), on WebGPU and on WebGL2. The
// wasm memory, the JS heap (after a collection) and the GPU buffers and
// textures (counted by wrapping the APIs that make and free them) must come
// back to where they were. And a face moved within the page keeps its
// state; one removed and put back comes back as it was.
// Needs the package built (tools/build.py).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { ROOT, session } from './harness.mjs';

const BATCH = 10;
const MiB = 1024 * 1024;

const started = session();

async function open() {
  const page = await started.chrome.page();
  await page.addInitScript({ path: join(ROOT, 'tests/browser/pages/gpu-census.js') });
  await page.goto(`${started.server.url}/tests/browser/pages/element.html`);
  await page.waitForFunction(() => typeof window.cycle === 'function');
  return page;
}

for (const backend of ['webgpu', 'webgl2']) {
  test(`1 000 faces made and removed on ${backend}: memory and GPU resources come back`, async (t) => {
    const page = await open();
    const cdp = await page.context().newCDPSession(page);
    const measure = async () => {
      await cdp.send('HeapProfiler.collectGarbage');
      const { usedSize } = await cdp.send('Runtime.getHeapUsage');
      return { heap: usedSize, ...(await page.evaluate((b) => holdings(b), backend)), live: await page.evaluate(() => gpuCensus.live()) };
    };
    const attrs = { backend, expression: 'smile:0.5', animate: '' };
    // The shared GPU alone, before any face: what the census must come back to.
    let bare;
    try {
      bare = await measure();
    } catch (e) {
      if (backend !== 'webgpu' || !/webgpu-unsupported/.test(e.message)) throw e;
      t.skip(`WebGPU is not available in this Chromium (${e.message})`);
      return;
    }
    const cycles = async (n) => {
      const t0 = Date.now();
      const done = await page.evaluate(([rounds, batch, a]) => cycle(rounds, batch, a), [n / BATCH, BATCH, attrs]);
      const t1 = Date.now();
      assert.equal(done.event, 'done', JSON.stringify(done));
      // The GPU frees what the last faces let go of in a few polls (stage.js),
      // more on a busy machine: wait for the census to come back to the bare
      // page's, and for the stage's polls to end; a leak fails at the ceiling.
      const settled = await page
        .waitForFunction(([b, want]) => collected(b) && JSON.stringify(gpuCensus.live()) === want, [backend, JSON.stringify(bare.live)], { timeout: 120000, polling: 100 })
        .then(() => true, () => false);
      if (!settled) {
        const live = await page.evaluate(() => gpuCensus.live());
        assert.deepEqual(live, bare.live, `two minutes after ${n} faces went, the GPU still holds more than the bare page`);
      }
      t.diagnostic(`${n} faces made and removed in ${((t1 - t0) / 1000).toFixed(1)} s, all freed ${((Date.now() - t1) / 1000).toFixed(1)} s later${settled ? '' : ' (the stage still polling)'}; slowest rounds [ms, round] ${JSON.stringify(done.slowest)}`);
      return done;
    };
    // The allocator's high-water mark settles over the first couple of
    // hundred (on WebGL2, with faces that make no CPU mesh, it still grew
    // by 8.5 MB from the 100th face to the 600th, then by nothing to the 1100th).
    await cycles(200);
    const start = await measure();
    const first = await cycles(500);
    const half = await measure();
    const second = await cycles(500);
    const end = await measure();
    for (const [name, m] of Object.entries({ bare, start, half, end })) t.diagnostic(`${name}: ${JSON.stringify(m)}`);
    t.diagnostic(`a round of ${BATCH} faces made, loaded and removed: median ${first.roundMs.toFixed(0)} ms, then ${second.roundMs.toFixed(0)} ms`);
    assert.deepEqual(end.live, bare.live, 'every GPU buffer and texture the faces made was destroyed');
    assert.deepEqual([end.members, end.textures], [0, 0], 'the shared GPU holds no face and no face texture');
    // wasm memory never shrinks; a face holds about 4 MB of it, so a leaked
    // face shows at once. What it may gain is the allocator's high-water mark.
    const grown = end.wasmBytes - start.wasmBytes;
    assert.ok(grown <= 8 * MiB, `wasm memory grew ${grown} bytes over 1 000 faces`);
    assert.ok(end.heap - start.heap <= MiB, `the JS heap grew ${end.heap - start.heap} bytes`);
    assert.deepEqual(page.problems, []);
    await page.close();
  });
}

test('a face moved within the page keeps its face; one removed and put back comes back as it was', async (t) => {
  const page = await open();
  const made = await page.evaluate(() => makeFace({ backend: 'webgl2' }));
  assert.equal(made.event, 'load', JSON.stringify(made));
  const result = await page.evaluate(async () => {
    const el = last;
    const loads = [];
    el.addEventListener('load', () => loads.push(performance.now()));
    el.setExpression('surprise');
    el.view.setCamera(20, 5, 1.25);
    const face = el.face;
    document.body.prepend(el); // a move: disconnected and connected in one task
    await new Promise((resolve) => setTimeout(resolve, 50));
    const moved = { same: el.face === face, loads: loads.length };
    el.remove();
    await new Promise((resolve) => setTimeout(resolve, 50));
    const gone = { face: el.face, view: el.view };
    const back = new Promise((resolve) => el.addEventListener('load', resolve, { once: true }));
    document.body.append(el);
    await back;
    return { moved, gone, expression: el.face.expression, camera: [...el.view.cameraState()].map((v) => +v.toFixed(3)) };
  });
  t.diagnostic(JSON.stringify(result));
  assert.deepEqual(result.moved, { same: true, loads: 0 }, 'moved, it keeps its face and does not load again');
  assert.deepEqual(result.gone, { face: null, view: null }, 'removed, it lets its face and view go');
  assert.equal(result.expression, 'surprise', 'put back, it has its expression');
  assert.deepEqual(result.camera, [20, 5, 1.25], 'and its camera');
  assert.deepEqual(page.problems, []);
  await page.close();
});
