// Many faces on one page (issue 7, point 1): 32 <pde-face> elements, on
// WebGPU and on WebGL2, each showing and animating its face. Browsers cap
// live WebGL contexts (Chromium at 16, losing the oldest), so the faces
// share one device, and on WebGL2 one context. A face out of view draws
// nothing. Needs the package built (tools/build.py).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { ARTIFACTS, ROOT, session } from './harness.mjs';

const FACES = 32;
const CELL = 120;
const COLUMNS = 8;
const SWAY = 6; // degrees of yaw between the two shots of the grid

const started = session();

for (const backend of ['webgpu', 'webgl2']) {
  test(`${FACES} faces on one page on ${backend}: all shown, all animating, one GPU; a face out of view draws nothing`, async (t) => {
    const page = await started.chrome.page();
    await page.setViewportSize({ width: 1024, height: 700 });
    await page.addInitScript({ path: join(ROOT, 'tests/browser/pages/gpu-census.js') });
    await page.goto(`${started.server.url}/tests/browser/pages/many.html`);
    await page.waitForFunction(() => typeof window.crowd === 'function');
    const attrs = { backend, background: '#ffffff', 'auto-rotate': '', animate: '' };
    const t0 = Date.now();
    const events = await page.evaluate(([n, a]) => crowd(n, a), [FACES, attrs]);
    if (backend === 'webgpu' && events[0].type === 'webgl-unsupported') {
      t.skip(`WebGPU is not available in this Chromium (${events[0].message})`);
      return;
    }
    t.diagnostic(`${FACES} faces loaded in ${Date.now() - t0} ms`);
    assert.deepEqual(events.filter((e) => e.event !== 'load'), [], 'every face loads');
    assert.ok(events.every((e) => e.renderer === backend));

    // Shown and moving: two shots of the grid, the second once every face
    // has swayed by SWAY degrees and drawn twice more since; each shot once
    // the GPU has caught up. (Waiting on the faces' own frames, not on the
    // clock: on a busy machine a frame of 32 faces takes SwiftShader over a
    // second, and runs frames behind.)
    // The grid as the page shows it, clipped from a full-page shot: an
    // element's screenshot first waits for it to keep still over two
    // animation frames, which 32 faces on SwiftShader can keep from coming
    // within its timeout.
    const box = await page.evaluate(() => {
      const r = document.getElementById('grid').getBoundingClientRect();
      return { x: r.left + scrollX, y: r.top + scrollY, width: r.width, height: r.height };
    });
    // A page's screenshot waits for the compositor's next frame, which a
    // busy SwiftShader with 32 faces can hold back past Playwright's 30 s
    // (a fresh clone's run: the first shot timed out on both backends, the
    // same page passing here in 5 s a frame); the bound is the waits' own.
    const shot = (options = {}) => page.screenshot({ fullPage: true, clip: box, timeout: 120000, ...options });
    await page.evaluate(() => presented());
    const first = await shot();
    const marks = await page.evaluate(() => marks());
    await page.waitForFunction(([m, sway]) => swayed(m, sway), [marks, SWAY], { timeout: 120000, polling: 100 });
    const swayedAt = await page.evaluate(() => marks());
    await page.waitForFunction((m) => drewSince(m, 2), swayedAt, { timeout: 120000, polling: 100 });
    await page.evaluate(() => presented());
    mkdirSync(ARTIFACTS, { recursive: true });
    const second = await shot({ path: join(ARTIFACTS, `many-${backend}.png`) });
    const frame = await page.evaluate(() => frameInterval(10));
    t.diagnostic(`a frame of ${FACES} faces: ${frame.toFixed(0)} ms, median of 10 (SwiftShader, no GPU)`);
    const cpu = await page.evaluate(() => cpuShare());
    t.diagnostic(`the CPU's share of a frame of ${FACES} faces (${cpu.path} path): draw calls ${cpu.draw.toFixed(1)} ms + updates ${cpu.update.toFixed(1)} ms, summed over the faces' medians`);
    const stats = await page.evaluate(
      ([a, b, cell, columns, n]) => cellStats(a, b, cell, columns, n),
      [first.toString('base64'), second.toString('base64'), CELL, COLUMNS, FACES],
    );
    const coverage = stats.map((s) => s.coverage);
    const moved = stats.map((s) => s.diff);
    t.diagnostic(`coverage min ${Math.min(...coverage).toFixed(2)} max ${Math.max(...coverage).toFixed(2)}; change over ${SWAY}° of sway min ${Math.min(...moved).toFixed(1)}`);
    coverage.forEach((c, k) => assert.ok(c > 0.2 && c < 0.9, `face ${k} covers ${c.toFixed(2)} of its box`));
    moved.forEach((d, k) => assert.ok(d > 1, `face ${k} did not move (mean change ${d.toFixed(2)})`));

    // One device (WebGPU) or one context (WebGL2) for all of them.
    const census = await page.evaluate(() => ({ devices: gpuCensus.devices.length, contexts: gpuCensus.contexts.length, lost: gpuCensus.contexts.filter((c) => c.isContextLost()).length }));
    t.diagnostic(`GPU devices ${census.devices}, WebGL contexts ${census.contexts} (${census.lost} lost)`);
    if (backend === 'webgpu') assert.equal(census.devices, 1, 'the faces share one GPU device');
    else assert.deepEqual([census.contexts, census.lost], [1, 0], 'the faces share one WebGL2 context, never lost');

    // A face far below the fold draws nothing until it is scrolled to.
    // (A frame of 33 faces takes SwiftShader a second or more: the
    // counts start when the page itself sees the face go in or out of view.)
    const below = await page.evaluate((a) => below(a), attrs);
    assert.equal(below.event, 'load');
    await page.evaluate(() => countDraws());
    await page.evaluate(() => seen(false));
    await page.waitForTimeout(2000);
    const hidden = await page.evaluate(() => window.draws);
    await page.locator('#below pde-face').scrollIntoViewIfNeeded();
    await page.evaluate(() => seen(true));
    await page.waitForFunction(() => window.draws >= 2, null, { timeout: 120000 });
    const shown = await page.evaluate(() => window.draws);
    await page.evaluate(() => window.scrollTo(0, 0));
    const away = await page.evaluate(() => seen(false));
    await page.waitForTimeout(2000);
    const later = await page.evaluate(() => window.draws);
    t.diagnostic(`the face below drew ${hidden} times in 2 s out of view, then ${shown - hidden} in view, then ${later - away} in 2 s after scrolling away`);
    assert.equal(hidden, 0, 'out of view, it draws nothing');
    assert.equal(later - away, 0, 'scrolled away, it stops again');
    assert.deepEqual(await page.evaluate(() => window.errors), []);
    assert.deepEqual(page.problems, []);
    await page.close();
  });
}
