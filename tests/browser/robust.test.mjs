// <pde-face> where real pages put it (issue 7): under a strict
// Content-Security-Policy, with hostile attribute values, and in a browser
// with no GPU API at all. Needs the package built (tools/build.py).
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { browser, serve } from './harness.mjs';

const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'";

let server, strictServer, chrome;
before(async () => {
  server = await serve();
  strictServer = await serve(undefined, { headers: { 'content-security-policy': CSP } });
  chrome = await browser();
});
after(async () => {
  await chrome?.close();
  await server?.close();
  await strictServer?.close();
});

for (const backend of ['webgpu', 'webgl2']) {
  test(`a strict page on ${backend}: no CSP violation, no request but its own files, no attribute read as HTML`, async (t) => {
    const page = await chrome.page();
    const requests = [];
    page.on('request', (r) => requests.push(new URL(r.url()).pathname));
    await page.goto(`${strictServer.url}/tests/browser/pages/strict.html`);
    await page.waitForFunction(() => typeof window.place === 'function');
    const loaded = await page.evaluate((b) => place({ backend: b, alt: 'HOSTILE', poster: '/www/poster.webp' }), backend);
    if (backend === 'webgpu' && loaded.type === 'webgl-unsupported') {
      t.skip(`WebGPU is not available in this Chromium (${loaded.message})`);
      return;
    }
    assert.deepEqual(loaded, { event: 'load', renderer: backend });
    // A bad expression full of markup: reported as text.
    const refused = await page.evaluate(
      () =>
        new Promise((resolve) => {
          last.addEventListener('error', (e) => resolve(e.detail.message), { once: true });
          last.setAttribute('expression', 'smile, <img src=x onerror="window.pwned=3">');
        }),
    );
    assert.match(refused, /unknown expression "<img src=x/);
    const state = await page.evaluate(() => ({ ...inside(), pwned: window.pwned ?? null, violations: window.violations }));
    t.diagnostic(`requests: ${requests.join(' ')}`);
    assert.deepEqual(state.violations, [], 'no Content-Security-Policy violation');
    assert.deepEqual(state.tags, ['img', 'canvas', 'div'], 'the shadow tree holds only its own three elements');
    assert.equal(state.pwned, null, 'no script from an attribute ran');
    assert.match(state.label, /^<img src=x/, 'alt is the accessible name, as text');
    const own = new Set(['/tests/browser/pages/strict.html', '/tests/browser/pages/strict.css', '/tests/browser/pages/strict.js', '/tests/browser/pages/icon.svg', '/www/poster.webp',
      '/pkg/pde-face.js', '/pkg/stage.js', '/pkg/look.js', `/pkg/wasm/${backend}/pde_face.js`, `/pkg/wasm/${backend}/pde_face_bg.wasm`, '/pkg/assets/james.jpg']);
    const others = requests.filter((p) => !own.has(p));
    assert.deepEqual(others, [], 'no request but the page, the package and the face and poster it was given');
    assert.deepEqual(page.problems, []);
    await page.close();
  });
}

test('no GPU API at all: the poster or a plain message, an error event of type webgl-unsupported, the page goes on', async () => {
  const page = await chrome.page();
  // A browser with neither WebGPU nor WebGL2.
  await page.addInitScript(() => {
    Object.defineProperty(Navigator.prototype, 'gpu', { get: () => undefined, configurable: true });
    for (const C of [HTMLCanvasElement, OffscreenCanvas]) {
      const get = C.prototype.getContext;
      C.prototype.getContext = function (type, ...rest) {
        return /webgl/i.test(type) ? null : get.call(this, type, ...rest);
      };
    }
  });
  await page.goto(`${server.url}/tests/browser/pages/strict.html`);
  await page.waitForFunction(() => typeof window.place === 'function');
  const withPoster = await page.evaluate(() => place({ poster: '/www/poster.webp' }));
  assert.equal(withPoster.type, 'webgl-unsupported', JSON.stringify(withPoster));
  const poster = await page.evaluate(() => {
    const img = last.shadowRoot.querySelector('img');
    return { src: img.getAttribute('src'), hidden: img.classList.contains('gone'), message: inside().text };
  });
  assert.deepEqual(poster, { src: '/www/poster.webp', hidden: false, message: '' }, 'the poster stays, with no message over it');
  const bare = await page.evaluate(() => place({}));
  assert.equal(bare.type, 'webgl-unsupported');
  assert.equal(await page.evaluate(() => inside().text), 'This face cannot be shown: this browser offers neither WebGPU nor WebGL2.');
  // The page's own scripts go on.
  assert.equal(await page.evaluate(() => new Promise((resolve) => setTimeout(() => resolve(document.querySelectorAll('pde-face').length), 50))), 2);
  assert.deepEqual(page.problems, [], 'nothing uncaught');
  await page.close();
});
