// <pde-face> in headless Chromium, on WebGPU and on WebGL2 (each forced with
// the element's `backend` attribute). Needs the package built (tools/build.py).
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { ARTIFACTS, ROOT, UNTHROTTLED, animationFrames, browser, declared, serve } from './harness.mjs';

let server, chrome;
before(async () => {
  server = await serve();
  chrome = await browser(UNTHROTTLED);
});
after(async () => {
  await chrome?.close();
  await server?.close();
});

async function open() {
  const page = await chrome.page();
  await page.goto(`${server.url}/tests/browser/pages/element.html`);
  await page.waitForFunction(() => typeof window.makeFace === 'function');
  return page;
}

/**
 * The test page with one face on `backend`, loaded; null (the test marked
 * skipped, and why) where this Chromium has no WebGPU.
 */
async function openFace(t, backend) {
  const page = await open();
  const first = await page.evaluate((b) => makeFace({ backend: b, background: '#ffffff' }), backend);
  if (backend === 'webgpu' && first.event === 'error' && first.detail.type === 'webgl-unsupported') {
    t.skip(`WebGPU is not available in this Chromium (${first.detail.message})`);
    await page.close();
    return null;
  }
  assert.equal(first.event, 'load', JSON.stringify(first.detail));
  return page;
}

for (const backend of ['webgpu', 'webgl2']) {
  describe(`<pde-face> on ${backend}`, () => {
    test('draws the face, smiles at the mouth only, reports bad models, no console errors', async (t) => {
      const page = await open();
      const first = await page.evaluate((b) => makeFace({ backend: b, background: '#ffffff' }), backend);
      if (backend === 'webgpu' && first.event === 'error' && first.detail.type === 'webgl-unsupported') {
        // Never a silent pass: say so, and count it as skipped.
        t.skip(`WebGPU is not available in this Chromium (${first.detail.message}); the WebGL2 test covers the element`);
        return;
      }
      assert.equal(first.event, 'load', `the element failed: ${JSON.stringify(first.detail)}`);
      assert.equal(first.detail.renderer, backend, 'the element ran on the backend asked for');
      t.diagnostic(`renderer ${first.detail.renderer}, adapter "${first.detail.adapter}"`);

      const queued = await page.evaluate(() => timeFrames(30));
      t.diagnostic(`frame time on ${backend}, queued: update + draw ${queued.update_and_draw_ms.toFixed(2)} ms, rAF interval ${queued.frame_ms.toFixed(2)} ms (medians of 30)`);
      const done = await page.evaluate(() => timeFrames(30, { finished: true }));
      t.diagnostic(`frame time on ${backend}, finished (each frame read back, so waited for): ${done.update_and_draw_ms.toFixed(2)} ms, rAF interval ${done.frame_ms.toFixed(2)} ms (medians of 30; SwiftShader, no GPU)`);
      await page.evaluate(() => last.setExpression(''));
      mkdirSync(ARTIFACTS, { recursive: true });
      await page.locator('pde-face').first().screenshot({ path: `${ARTIFACTS}/element-${backend}-neutral.png` });
      const shape = await page.evaluate(() => shape());
      t.diagnostic(`coverage ${shape.coverage.toFixed(3)}, mirror IoU ${shape.mirrorIoU.toFixed(3)}, box ${shape.box}`);
      assert.ok(shape.coverage > 0.2 && shape.coverage < 0.8, `the face covers ${shape.coverage} of the canvas`);
      assert.ok(shape.mirrorIoU > 0.9, `the silhouette's halves mirror with IoU ${shape.mirrorIoU}`);

      // A smile changes the mouth, not the forehead.
      const diffs = await page.evaluate(async (box) => {
        const before = await grab();
        last.expression = 'smile';
        const smiled = await grab();
        return {
          mouth: regionDiff(before, smiled, box, [0.25, 0.62, 0.75, 0.85]),
          forehead: regionDiff(before, smiled, box, [0.25, 0.05, 0.75, 0.2]),
          expression: last.face.expression,
        };
      }, shape.box);
      await page.locator('pde-face').first().screenshot({ path: `${ARTIFACTS}/element-${backend}-smile.png` });
      t.diagnostic(`smile: mouth changed by ${diffs.mouth.toFixed(2)}, forehead by ${diffs.forehead.toFixed(2)} (mean |Δ| of 255)`);
      assert.equal(diffs.expression, 'smile');
      assert.ok(diffs.mouth > 2, `the mouth changed by only ${diffs.mouth}`);
      assert.ok(diffs.forehead < diffs.mouth / 5, `the forehead changed by ${diffs.forehead} (mouth ${diffs.mouth})`);

      // A bad expression is an error event, and the face stays as it was.
      const bad = await page.evaluate(
        () =>
          new Promise((resolve) => {
            last.addEventListener('error', (e) => resolve({ type: e.detail.type, message: e.detail.message, kept: last.face.expression }), { once: true });
            last.expression = 'smiel:2';
          }),
      );
      assert.equal(bad.type, 'expression');
      assert.match(bad.message, /smiel/);
      assert.equal(bad.kept, 'smile');

      // A tracker's weights by name (issue 32): drawn and announced as the
      // state their string is; bad ones throw and keep the face.
      const weighted = await page.evaluate(async (box) => {
        last.setExpression('');
        const before = await grab();
        const events = [];
        const listen = (e) => events.push(e.detail.expression);
        last.addEventListener('expression-change', listen);
        last.setWeights({ mouthSmileLeft: 1, mouthSmileRight: 1, jawOpen: 0 });
        const smiled = await grab();
        last.removeEventListener('expression-change', listen);
        const refused = [];
        for (const w of [{ jawOpne: 0.4 }, { jawOpen: NaN }, { jawOpen: 1.5 }, { jawOpen: '0.4' }, null, [0.4]]) {
          try {
            last.setWeights(w);
            refused.push(null);
          } catch (e) {
            refused.push(e.message);
          }
        }
        const kept = last.face.expression;
        last.setExpression('smile');
        return { events, mouth: regionDiff(before, smiled, box, [0.25, 0.62, 0.75, 0.85]), refused, kept };
      }, shape.box);
      t.diagnostic(`setWeights: the mouth changed by ${weighted.mouth.toFixed(2)}; refused: ${JSON.stringify(weighted.refused)}`);
      assert.deepEqual(weighted.events, ['mouthSmileLeft, mouthSmileRight, jawOpen:0']);
      assert.ok(weighted.mouth > 2, `the weights' smile changed the mouth by only ${weighted.mouth}`);
      const says = [/did you mean jawOpen/, /jawOpen is NaN/, /intensities run from 0 to 1/, /values\[0\] a number/, /takes an object/, /takes an object/];
      says.forEach((re, k) => assert.match(String(weighted.refused[k]), re));
      assert.equal(weighted.kept, 'mouthSmileLeft, mouthSmileRight, jawOpen:0', 'a refused weight changes nothing');

      // The CPU mesh of the state shown, and its OBJ, from the solver build
      // (the WebGPU build draws from the fit table and has no CPU mesher).
      const meshed = await page.evaluate(async () => {
        const smile = await last.mesh();
        const obj = await last.toObj();
        last.expression = '';
        const neutral = await last.mesh();
        last.expression = 'smile';
        let moved = 0;
        for (let i = 0; i < smile.positions.length; i++) moved = Math.max(moved, Math.abs(smile.positions[i] - neutral.positions[i]));
        return {
          lengths: [smile.positions.length, smile.normals.length, smile.uvs.length, smile.indices.length],
          vertices: last.face.vertexCount,
          finite: [...smile.positions, ...smile.normals].every(Number.isFinite),
          header: obj.split('\n')[0],
          // The skin's vertices: those of its object, before the eyes' and the mouth's.
          objVertices: (() => {
            const skin = obj.split('\n').slice(obj.split('\n').indexOf('o skin') + 1);
            return skin.slice(0, skin.findIndex((l) => l.startsWith('o '))).filter((l) => l.startsWith('v ')).length;
          })(),
          objects: obj.split('\n').filter((l) => l.startsWith('o ')).map((l) => l.slice(2)),
          moved,
          meshesItself: typeof last.face.positions === 'function',
        };
      });
      const v = meshed.vertices;
      assert.deepEqual(meshed.lengths.slice(0, 3), [3 * v, 3 * v, 2 * v], 'a whole mesh');
      assert.ok(meshed.lengths[3] > 0 && meshed.finite, 'with triangles, finite');
      assert.equal(meshed.objVertices, v);
      for (const part of ['right sclera', 'left iris', 'upper teeth', 'lower teeth', 'tongue', 'mouth']) {
        assert.ok(meshed.objects.includes(part), `the OBJ holds ${part} (issue 31): ${meshed.objects}`);
      }
      assert.match(meshed.header, /expression "smile"/, 'the OBJ is of the state shown');
      assert.ok(meshed.moved > 0.05, `the smile's mesh is the neutral's moved (by at most ${meshed.moved})`);
      assert.equal(meshed.meshesItself, backend === 'webgl2', 'only the WebGL2 build has a CPU mesher of its own');

      // The order: "4" is the paper's configuration (creased at the joins:
      // the shading changes across the face), "6" or none the default; a
      // bad one is an attribute error that keeps the face as it was.
      const orders = await page.evaluate(async (box) => {
        last.expression = '';
        const smooth = await grab();
        last.order = '4';
        const paper = await grab();
        const at4 = { order: last.face.order, a: last.face.a };
        const bad = await new Promise((resolve) => {
          last.addEventListener('error', (e) => resolve(`${e.detail.type}: ${e.detail.message}`), { once: true });
          last.order = 'five';
        });
        const kept = last.face.order;
        last.removeAttribute('order');
        const back = await grab();
        return {
          changed: regionDiff(smooth, paper, box, [0.1, 0.1, 0.9, 0.9]),
          back: regionDiff(smooth, back, box, [0.1, 0.1, 0.9, 0.9]),
          at4, bad, kept, order: last.face.order, a: last.face.a,
        };
      }, shape.box);
      t.diagnostic(`order 4 against 6: the face changed by ${orders.changed.toFixed(2)}; back at 6 by ${orders.back.toFixed(2)}`);
      assert.deepEqual(orders.at4, { order: 4, a: 1 }, 'order 4 is the paper\'s configuration');
      assert.match(orders.bad, /^attribute: order "five" is not 4/);
      assert.equal(orders.kept, 4, 'a bad order keeps the face');
      assert.deepEqual([orders.order, orders.a], [6, 0.5]);
      assert.ok(orders.changed > 1 && orders.back < 0.05, JSON.stringify(orders));
      await page.evaluate(() => (last.expression = 'smile'));

      // The camera: a drag turns it, a key turns it back, the wheel zooms.
      await page.evaluate(() => last.setAttribute('camera-controls', ''));
      const box = await page.locator('pde-face').first().boundingBox();
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.down();
      await page.mouse.move(box.x + box.width / 2 - 50, box.y + box.height / 2, { steps: 5 });
      await page.mouse.up();
      const dragged = await page.evaluate(() => [...last.view.cameraState()]);
      assert.ok(Math.abs(dragged[0] - 360 * Math.round(dragged[0] / 360)) > 20, `a 50 px drag turned the camera to yaw ${dragged[0]}°`);
      await page.locator('pde-face').first().focus();
      await page.keyboard.press('Home');
      await page.mouse.wheel(0, -300);
      const reset = await page.evaluate(() => [...last.view.cameraState()]);
      assert.ok(Math.abs(reset[0]) < 1e-3 && reset[2] > 1.2, `Home reset the yaw and the wheel zoomed in: ${reset}`);
      await page.keyboard.press('Home');

      // Attributes as properties; `animate` is `animated`, so that the element's
      // Web Animations method `animate()` still works (a page's fade-in).
      const props = await page.evaluate(async () => {
        last.animated = true;
        const on = last.getAttribute('animate');
        last.animated = false;
        const fade = last.animate([{ opacity: 0.5 }, { opacity: 1 }], 20);
        await fade.finished;
        last.autoRotate = true;
        const rotate = last.hasAttribute('auto-rotate');
        last.autoRotate = false;
        return { on, off: last.hasAttribute('animate'), fade: fade instanceof Animation, rotate };
      });
      assert.deepEqual(props, { on: '', off: false, fade: true, rotate: true });
      // Every member pde-face.d.ts declares for the element is there.
      const names = [...declared(join(ROOT, 'pkg', 'pde-face.d.ts')).PdeFaceElement.keys()];
      assert.deepEqual(await page.evaluate((names) => names.filter((n) => !(n in last)), names), [], 'declared, missing');

      // A bad model later: an error event, and the face shown stays.
      const swapped = await page.evaluate(
        () =>
          new Promise((resolve) => {
            const face = last.face;
            last.addEventListener('error', (e) => resolve({ type: e.detail.type, same: last.face === face, expression: last.face.expression }), { once: true });
            last.src = './not-a-model.json';
          }),
      );
      assert.deepEqual(swapped, { type: 'model-load', same: true, expression: 'smile' });

      // A morph arrives after its duration; a bad target rejects and changes nothing.
      const morph = await page.evaluate(async () => {
        const t0 = performance.now();
        await last.animateTo('frown', { duration: 300, easing: 'ease-in-out' });
        const took = performance.now() - t0;
        let rejected = '';
        try {
          await last.animateTo('nope', { duration: 300 });
        } catch (e) {
          rejected = e.message;
        }
        return { took, expression: last.face.expression, animating: last.face.animating, rejected };
      });
      // Generous above: once the draws have queued ahead of SwiftShader, frames come ~80 ms apart.
      assert.ok(morph.took >= 290 && morph.took < 20000, `the morph took ${morph.took} ms`);
      assert.deepEqual({ ...morph, took: 0 }, { took: 0, expression: 'frown', animating: false, rejected: morph.rejected });
      assert.match(morph.rejected, /nope/);

      // A model that is not one, and one that is not there.
      const invalid = await page.evaluate(() => makeFace({ src: './not-a-model.json', backend: 'auto' }, 100));
      assert.equal(invalid.event, 'error');
      assert.equal(invalid.detail.type, 'model-load', invalid.detail.message);
      const missing = await page.evaluate(() => makeFace({ src: './no-such-model.json' }, 100));
      assert.equal(missing.event, 'error');
      assert.equal(missing.detail.type, 'model-load');
      assert.match(missing.detail.message, /404/);

      // loading="lazy": nothing starts off screen; scrolled into view, it loads.
      const lazy = await page.evaluate(async (b) => {
        const spacer = document.createElement('div');
        spacer.style.height = '3000px';
        document.body.append(spacer);
        const loaded = makeFace({ backend: b, loading: 'lazy' }, 100);
        await new Promise((r) => setTimeout(r, 600));
        const before = { loaded: last.loaded, renderer: last.renderer };
        last.scrollIntoView();
        return { before, after: await loaded };
      }, backend);
      assert.deepEqual(lazy.before, { loaded: false, renderer: null }, 'off screen, a lazy element has not started');
      assert.equal(lazy.after.event, 'load', JSON.stringify(lazy.after));

      // A built-in whose curves the widget's wasm leaves out: fetched from the package.
      const other = await page.evaluate(async (b) => {
        const result = await makeFace({ backend: b, model: 'mediapipe-canonical' }, 200);
        return { ...result, name: last.face?.name, builtIn: last.face?.constructor.builtinModels() };
      }, backend);
      assert.equal(other.event, 'load', JSON.stringify(other));
      assert.equal(other.name, 'mediapipe-canonical');
      assert.ok(!other.builtIn.includes('mediapipe-canonical'), `the widget's wasm has ${other.builtIn}`);
      await page.locator('pde-face').last().screenshot({ path: `${ARTIFACTS}/element-${backend}-mediapipe.png` });

      // The only console error allowed is the browser's own line for the 404 asked for.
      const problems = page.problems.filter((p) => !/Failed to load resource.*404/.test(p));
      assert.deepEqual(problems, []);
      await page.close();
    });

    test('look-at: the eyes follow the pointer or the camera, nothing else moves, and they hold still under reduced motion', async (t) => {
      const page = await openFace(t, backend);
      if (!page) return;
      const shape = await page.evaluate(() => shape());
      // The pointer as the page sees it: a pointermove at a point of the
      // canvas (fx, fy from its top left), dispatched where the element
      // listens; each grab draws the state as it is then.
      const looks = await page.evaluate(async (box) => {
        const rect = last.shadowRoot.querySelector('canvas').getBoundingClientRect();
        const point = (fx, fy) => window.dispatchEvent(new PointerEvent('pointermove', { clientX: rect.left + fx * rect.width, clientY: rect.top + fy * rect.height }));
        // The x of the dark pixels' centroid in the eyes' band (the irises
        // and pupils; the brows lie above it), in the face box's widths.
        const irisX = (img) => {
          const [x0, y0, x1, y1] = box;
          let sum = 0, n = 0;
          for (let y = Math.round(y0 + 0.3 * (y1 - y0)); y < Math.round(y0 + 0.5 * (y1 - y0)); y++) {
            for (let x = x0; x < x1; x++) {
              const i = 4 * (y * img.width + x);
              if (0.3 * img.data[i] + 0.59 * img.data[i + 1] + 0.11 * img.data[i + 2] < 70) { sum += x; n++; }
            }
          }
          return n ? (sum / n - x0) / (x1 - x0) : NaN;
        };
        const d = (a, b, region) => regionDiff(a, b, box, region);
        const [FACE, MOUTH, FOREHEAD] = [[0, 0, 1, 1], [0.25, 0.62, 0.75, 0.85], [0.25, 0.05, 0.75, 0.2]];
        const rest = await grab();
        last.lookAt = 'pointer';
        point(0.5, 0.5);
        const centre = await grab();
        point(0, 0.5);
        const left = await grab();
        point(1, 0.5);
        const right = await grab();
        point(-3, 0.5);
        const farLeft = await grab();
        point(0.5, 0);
        const up = await grab();
        // An unknown mode is an attribute error; the pointer is still followed.
        const bad = await new Promise((resolve) => {
          last.addEventListener('error', (e) => resolve(`${e.detail.type}: ${e.detail.message}`), { once: true });
          last.lookAt = 'mouse';
        });
        point(0, 0.5);
        const stillFollowing = d(left, await grab(), FACE);
        // The camera: the eyes meet the viewer as the camera orbits; the head stays.
        last.lookAt = 'camera';
        last.view.setCamera(25, 0, 1);
        const atCamera = await grab();
        last.lookAt = '';
        const aside = await grab();
        last.view.setCamera(0, 0, 1);
        const back = await grab();
        return {
          irises: [rest, left, right, farLeft, centre].map(irisX),
          centre: d(rest, centre, FACE), turned: d(left, right, FACE), up: d(rest, up, FACE),
          mouth: d(left, right, MOUTH), forehead: d(left, right, FOREHEAD),
          held: d(left, farLeft, FACE), bad, stillFollowing,
          camera: d(atCamera, aside, FACE), cameraMouth: d(atCamera, aside, MOUTH), back: d(rest, back, FACE),
        };
      }, shape.box);
      t.diagnostic(`look-at on ${backend}: ${JSON.stringify(looks)}`);
      const [restX, leftX, rightX, farX, centreX] = looks.irises;
      assert.ok(leftX < restX - 0.005 && rightX > restX + 0.005, `the irises follow the pointer across: ${looks.irises}`);
      assert.ok(Math.abs(farX - leftX) < 0.01, `beyond the canvas they hold at their limit: ${looks.irises}`);
      assert.ok(looks.turned > 0.05 && looks.up > 0.02, `the eyes turned: ${JSON.stringify(looks)}`);
      // At the centre the eyes meet on the axis, halfway to the viewer: they converge, the irises' centroid stays.
      assert.ok(Math.abs(centreX - restX) < Math.abs(leftX - restX) / 2 && looks.centre < looks.turned / 2, `a pointer at the centre: ${looks.irises}`);
      assert.ok(looks.mouth < 0.01 && looks.forehead < 0.01, `only the eyes move, the head stays: ${JSON.stringify(looks)}`);
      assert.match(looks.bad, /^attribute: look-at "mouse" is not/);
      assert.ok(looks.stillFollowing < 0.01, 'a bad value keeps the mode it had');
      assert.ok(looks.camera > 0.02 && looks.cameraMouth < 0.01, `"camera" turns the eyes to a camera 25° aside: ${JSON.stringify(looks)}`);
      assert.ok(looks.back < 0.01, 'look-at removed, the eyes rest');
      for (const [name, fx, fy] of [['left', 0, 0.5], ['up-right', 1, 0]]) {
        await page.evaluate(([fx, fy]) => {
          last.lookAt = 'pointer';
          const rect = last.shadowRoot.querySelector('canvas').getBoundingClientRect();
          window.dispatchEvent(new PointerEvent('pointermove', { clientX: rect.left + fx * rect.width, clientY: rect.top + fy * rect.height }));
        }, [fx, fy]);
        await animationFrames(page);
        await page.locator('pde-face').first().screenshot({ path: `${ARTIFACTS}/element-${backend}-look-${name}.png` });
      }

      // Under prefers-reduced-motion the eyes hold still, at rest.
      await page.evaluate(() => {
        last.lookAt = 'pointer';
        window.reduced = new Promise((resolve) => matchMedia('(prefers-reduced-motion: reduce)').addEventListener('change', resolve, { once: true }));
      });
      await page.emulateMedia({ reducedMotion: 'reduce' });
      const reduced = await page.evaluate(async (box) => {
        await window.reduced;
        const rect = last.shadowRoot.querySelector('canvas').getBoundingClientRect();
        const point = (fx) => window.dispatchEvent(new PointerEvent('pointermove', { clientX: rect.left + fx * rect.width, clientY: rect.top + rect.height / 2 }));
        last.lookAt = '';
        const rest = await grab();
        last.lookAt = 'pointer';
        point(0);
        const left = await grab();
        point(1);
        const right = await grab();
        return { moved: regionDiff(left, right, box, [0, 0, 1, 1]), fromRest: regionDiff(rest, left, box, [0, 0, 1, 1]) };
      }, shape.box);
      assert.ok(reduced.moved < 0.01 && reduced.fromRest < 0.01, `reduced motion: ${JSON.stringify(reduced)}`);
      assert.deepEqual(page.problems, []);
      await page.close();
    });

    test('follows a devicePixelRatio change that comes with no resize (zoom, another screen)', async (t) => {
      const page = await openFace(t, backend);
      if (!page) return;
      const size = () => page.evaluate(() => {
        const canvas = last.shadowRoot.querySelector('canvas');
        return { css: last.clientWidth, canvas: [canvas.width, canvas.height], dpr: devicePixelRatio };
      });
      assert.deepEqual(await size(), { css: 320, canvas: [320, 320], dpr: 1 });
      const cdp = await page.context().newCDPSession(page);
      for (const [k, ratio] of [2, 1.5].entries()) {
        // The element's box keeps its 320 CSS px. (The viewport gains a pixel
        // too: Chromium re-evaluates media queries, as it does on a real zoom
        // or screen change, only when the emulated viewport changes as well.)
        await cdp.send('Emulation.setDeviceMetricsOverride', { width: 801 + k, height: 600, deviceScaleFactor: ratio, mobile: false });
        const px = 320 * ratio;
        await page.waitForFunction((px) => last.shadowRoot.querySelector('canvas').width === px, px, { timeout: 60_000 })
          .catch(() => {});
        assert.deepEqual(await size(), { css: 320, canvas: [px, px], dpr: ratio }, `at devicePixelRatio ${ratio}`);
        const shape = await page.evaluate(() => shape());
        assert.ok(shape.coverage > 0.2 && shape.coverage < 0.8, `at ${ratio}, the face covers ${shape.coverage} of the canvas`);
        assert.ok(shape.mirrorIoU > 0.9, `at ${ratio}, the halves mirror with IoU ${shape.mirrorIoU}`);
      }
      assert.deepEqual(page.problems, []);
      await page.close();
    });
  });
}
