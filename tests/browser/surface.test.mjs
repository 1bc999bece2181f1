// The surface evaluated in the vertex shader (the `path="gpu"` default)
// against the CPU mesh (`path="cpu"`), drawn by one element in headless
// Chromium on WebGPU and on WebGL2: the same states, the same pixels
// within a stated tolerance. On WebGPU, whose build has no CPU mesher, the
// CPU mesh is the solver build's, handed over by the element. Needs the
// package built (tools/build.py).
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { ARTIFACTS, session } from './harness.mjs';

const started = session();

// Mean |Δ| per channel (0–255) below this, and at most this share of
// pixels with a channel off by more than 16: the two paths differ by f32
// rounding only (natively, on lavapipe: 0.0001 and none).
const MEAN = 0.25;
const OFF = 0.002;

const STATES = [
  { order: '6', expression: '' },
  { order: '6', expression: 'smile:0.8, eyes-closed', overlay: 'patches wireframe' },
  { order: '4', expression: 'mouth-open' },
];

for (const backend of ['webgpu', 'webgl2']) {
  describe(`the GPU path on ${backend}`, () => {
    test('draws what the CPU mesh draws, overlays included', async (t) => {
      const page = await started.chrome.page();
      await page.goto(`${started.server.url}/tests/browser/pages/element.html`);
      await page.waitForFunction(() => typeof window.makeFace === 'function');
      const first = await page.evaluate((b) => makeFace({ backend: b, background: '#ffffff' }, 256), backend);
      if (backend === 'webgpu' && first.event === 'error' && first.detail.type === 'webgl-unsupported') {
        t.skip(`WebGPU is not available in this Chromium (${first.detail.message}); the WebGL2 test covers the path`);
        return;
      }
      assert.equal(first.event, 'load', `the element failed: ${JSON.stringify(first.detail)}`);
      assert.equal(first.detail.renderer, backend);
      assert.equal(await page.evaluate(() => last.pathInUse), 'gpu', 'the GPU path is the default');
      mkdirSync(ARTIFACTS, { recursive: true });
      for (const state of STATES) {
        const result = await page.evaluate(async ({ order, expression, overlay }) => {
          last.setAttribute('order', order);
          last.setAttribute('overlay', overlay ?? '');
          last.setExpression(expression);
          const drawn = {};
          for (const path of ['gpu', 'cpu']) {
            last.setAttribute('path', path);
            // On WebGPU the first "cpu" waits for the solver build, which
            // meshes for that build: until then the path drawn stays.
            while (last.pathInUse !== path) await new Promise((r) => requestAnimationFrame(r));
            drawn[path] = { img: await grab(), path: last.pathInUse };
          }
          const [a, b] = [drawn.gpu.img.data, drawn.cpu.img.data];
          let sum = 0;
          let off = 0;
          let face = 0;
          for (let i = 0; i < a.length; i += 4) {
            const d = [0, 1, 2].map((c) => Math.abs(a[i + c] - b[i + c]));
            sum += d[0] + d[1] + d[2];
            off += d.some((x) => x > 16) ? 1 : 0;
            face += b[i] + b[i + 1] + b[i + 2] < 3 * 250 ? 1 : 0;
          }
          const n = a.length / 4;
          const png = async (img) => {
            const canvas = new OffscreenCanvas(img.width, img.height);
            canvas.getContext('2d').putImageData(new ImageData(img.data, img.width, img.height), 0, 0);
            const bytes = new Uint8Array(await (await canvas.convertToBlob()).arrayBuffer());
            return btoa(String.fromCharCode(...bytes));
          };
          return {
            paths: [drawn.gpu.path, drawn.cpu.path],
            mean: sum / (3 * n),
            off: off / n,
            face: face / n,
            gpu: await png(drawn.gpu.img),
          };
        }, state);
        const name = `surface-${backend}-${state.order}-${state.expression || 'neutral'}`.replace(/[:, .]+/g, '_');
        writeFileSync(`${ARTIFACTS}/${name}.png`, Buffer.from(result.gpu, 'base64'));
        t.diagnostic(`${name}: mean difference ${result.mean.toFixed(4)}, ${(100 * result.off).toFixed(3)} % of pixels off by > 16 (face covers ${(100 * result.face).toFixed(1)} %)`);
        assert.deepEqual(result.paths, ['gpu', 'cpu'], 'each frame was drawn on the path asked for');
        assert.ok(result.face > 0.2, `the face covers only ${result.face} of the frame`);
        assert.ok(result.mean < MEAN && result.off < OFF, `${name}: mean ${result.mean}, ${100 * result.off} % off`);
      }
      // A bad path is an error event, and the path stays.
      const bad = await page.evaluate(
        () =>
          new Promise((resolve) => {
            last.addEventListener('error', (e) => resolve({ type: e.detail.type, message: e.detail.message, path: last.pathInUse }), { once: true });
            last.setAttribute('path', 'quantum');
          }),
      );
      assert.equal(bad.type, 'attribute');
      assert.match(bad.message, /quantum/);
      assert.equal(bad.path, 'cpu');
      assert.deepEqual(page.problems, []);
    });
  });
}
