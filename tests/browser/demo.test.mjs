// The demo page as tools/demo.sh serves it (www/ at /, the package at
// /node_modules/pde-face/), on each backend: the face loads, the AU12
// slider moves the mouth only, a preset morphs (its frames differ, then
// settle) and sets the sliders, the overlays draw, bad files (picked or
// dropped) keep the face, glTF downloads, reset
// goes back to neutral, a phone-sized viewport shows face and controls, no
// console errors. Screenshots go to target/browser-artifacts/.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { ARTIFACTS, DEMO_MOUNTS, animationFrames, browser, faceLoaded, serve } from './harness.mjs';

let server, chrome;
before(async () => {
  server = await serve(DEMO_MOUNTS);
  chrome = await browser();
});
after(async () => {
  await chrome?.close();
  await server?.close();
});

/** The face's current frame as RGBA, through the element's own toBlob (run in the page). */
async function frame() {
  const bitmap = await createImageBitmap(await document.getElementById('face').toBlob());
  const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
  const ctx = canvas.getContext('2d');
  ctx.drawImage(bitmap, 0, 0);
  return { width: bitmap.width, height: bitmap.height, data: [...ctx.getImageData(0, 0, bitmap.width, bitmap.height).data] };
}

/** Mean |Δ| over RGB in a region given as fractions [x0, y0, x1, y1] of the face's box (its opaque pixels). */
function regionDiff(a, b, [x0, y0, x1, y1]) {
  let [bx0, by0, bx1, by1] = [a.width, a.height, 0, 0];
  for (let y = 0; y < a.height; y++) {
    for (let x = 0; x < a.width; x++) {
      if (a.data[4 * (y * a.width + x) + 3] > 0) [bx0, by0, bx1, by1] = [Math.min(bx0, x), Math.min(by0, y), Math.max(bx1, x), Math.max(by1, y)];
    }
  }
  const [w, h] = [bx1 - bx0, by1 - by0];
  let sum = 0, n = 0;
  for (let y = Math.floor(by0 + y0 * h); y < by0 + y1 * h; y++) {
    for (let x = Math.floor(bx0 + x0 * w); x < bx0 + x1 * w; x++) {
      const i = 4 * (y * a.width + x);
      for (let c = 0; c < 3; c++) sum += Math.abs(a.data[i + c] - b.data[i + c]);
      n += 3;
    }
  }
  return sum / n;
}

/**
 * Screenshots of a step: the whole page, and the face on its own (a
 * full-page capture resizes the viewport, which the face band's height
 * follows, so the face is shot at its size as shown).
 */
async function shoot(page, name) {
  await page.locator('#face').screenshot({ path: join(ARTIFACTS, `${name}-face.png`) });
  await page.screenshot({ path: join(ARTIFACTS, `${name}.png`), fullPage: true });
}

for (const backend of ['webgpu', 'webgl2']) {
  test(`the demo page on ${backend}`, async (t) => {
    const page = await chrome.page();
    await page.goto(`${server.url}/?backend=${backend}`);
    const loaded = await faceLoaded(page, '#face');
    if (backend === 'webgpu' && loaded.error?.startsWith('webgl-unsupported')) {
      t.skip(`WebGPU is not available in this Chromium (${loaded.error})`);
      return;
    }
    assert.equal(loaded.renderer, backend, JSON.stringify(loaded));
    mkdirSync(ARTIFACTS, { recursive: true });
    await page.waitForSelector('body[data-ready]');
    await shoot(page, `demo-${backend}`);

    // The AU12 slider moves the mouth, not the forehead; its letter follows.
    // (Idle life off first: a breath moves the whole face a little.)
    await page.evaluate(() => document.getElementById('face').removeAttribute('animate'));
    await animationFrames(page);
    const before = await page.evaluate(frame);
    await page.locator('input[data-name="au12"]').fill('0.6');
    await page.waitForFunction(() => document.getElementById('face').face.expression === 'au12:0.6');
    const after = await page.evaluate(frame);
    const mouth = regionDiff(before, after, [0.3, 0.62, 0.7, 0.85]);
    const forehead = regionDiff(before, after, [0.25, 0.05, 0.75, 0.2]);
    t.diagnostic(`AU12 at 0.6: mouth changed by ${mouth.toFixed(2)}, forehead by ${forehead.toFixed(2)} (mean |Δ| of 255)`);
    assert.ok(mouth > 2 && forehead < mouth / 5, `mouth ${mouth}, forehead ${forehead}`);
    assert.equal(await page.locator('input[data-name="au12"] + output').textContent(), 'C');
    await shoot(page, `demo-${backend}-au12`);

    // A preset morphs there: the states drawn differ while it runs, then
    // settle; and its action units show on the sliders. Watched in the
    // page, frame by frame (the element's `frames` counts the draws), not
    // by screenshots taken against the morph's clock: on a busy machine one
    // screenshot took the whole 2.5 s morph.
    await page.selectOption('#duration', '2500');
    const morph = await page.evaluate(
      () =>
        new Promise((resolve) => {
          const el = document.getElementById('face');
          const states = new Set();
          const frames = el.frames;
          const watch = () => {
            if (el.face.animating) {
              states.add(el.face.shownExpression);
              requestAnimationFrame(watch);
            } else {
              resolve({ states: states.size, frames: el.frames - frames });
            }
          };
          document.querySelector('button[data-spec="happiness"]').click();
          if (el.face.animating) watch();
          else resolve({ states: 0, frames: 0, started: false });
        }),
    );
    await animationFrames(page);
    t.diagnostic(`the morph to happiness: ${morph.states} distinct states shown over ${morph.frames} frames drawn while it ran`);
    assert.ok(morph.states >= 2 && morph.frames >= 2, `the morph shows moving frames: ${JSON.stringify(morph)}`);
    const [settled1, settled2] = [await page.locator('#face').screenshot(), await page.locator('#face').screenshot()];
    assert.ok(settled1.equals(settled2), 'after the morph the frames settle');
    await page.selectOption('#duration', '600');
    await page.waitForFunction(() => document.getElementById('expression').value === 'happiness');
    assert.equal(await page.locator('input[data-name="au6"]').inputValue(), '1');
    await shoot(page, `demo-${backend}-happiness`);
    await page.click('#neutral');
    await page.waitForFunction(() => document.getElementById('face').face.expression === '');
    assert.equal(await page.locator('input[data-name="au12"]').inputValue(), '0');

    // Typed, with a FACS letter, and Enter: applied and shown on the sliders; the page stays.
    const url = page.url();
    await page.fill('#expression', 'smile:0.5, au2:C');
    await page.press('#expression', 'Enter');
    await page.waitForFunction(() => document.getElementById('face').face.expression === 'smile:0.5, au2:0.6');
    assert.equal(await page.locator('input[data-name="au2"]').inputValue(), '0.6');
    assert.equal(await page.locator('input[data-name="au12"]').inputValue(), '0.5');
    assert.equal(page.url().split('#')[0], url.split('#')[0], 'Enter does not reload the page');
    await page.click('#neutral');
    await page.waitForFunction(() => document.getElementById('face').face.expression === '');

    // The timeline: two keyframes, scrubbed half way, blend their weights; played, it ends on the last.
    await page.locator('#key-time').fill('0');
    await page.click('#add-key');
    await page.locator('input[data-name="au12"]').fill('1');
    await page.waitForFunction(() => document.getElementById('face').face.expression === 'au12');
    await page.click('#add-key');
    assert.equal(await page.locator('#keys li').count(), 2);
    await page.locator('#scrub').fill('0.5');
    const half = await page.evaluate(() => ({ expression: document.getElementById('face').face.expression, au12: document.querySelector('input[data-name="au12"]').value }));
    assert.match(half.expression, /au12-right:0\.5\b/, JSON.stringify(half));
    assert.match(half.expression, /au12-left:0\.5\b/, JSON.stringify(half));
    assert.equal(half.au12, '0.5');
    await page.click('#play');
    await page.waitForFunction(() => document.getElementById('play').getAttribute('aria-pressed') === 'false', null, { timeout: 60_000 });
    assert.equal(await page.evaluate(() => document.getElementById('face').face.expression), 'au12');
    await page.click('#neutral');
    await page.waitForFunction(() => document.getElementById('face').face.expression === '');

    // The method's parameters re-mesh the face; a bad one says why and keeps it.
    await page.locator('#nu').fill('21');
    await page.locator('#nu').dispatchEvent('change');
    await page.waitForFunction(() => document.getElementById('face').face.vertexCount === 9 * 20 * 41 + 41);
    await page.locator('#a').fill('0');
    await page.locator('#a').dispatchEvent('change');
    assert.match(await page.locator('#status').textContent(), /a = 0 is invalid/);
    assert.equal(await page.evaluate(() => document.getElementById('face').face.vertexCount), 9 * 20 * 41 + 41);
    assert.equal(await page.locator('#a').inputValue(), '0.5', 'the controls show the face kept');
    // The eyes follow the pointer, then nothing again.
    await page.selectOption('#look-at', 'pointer');
    assert.equal(await page.evaluate(() => document.getElementById('face').getAttribute('look-at')), 'pointer');
    await page.selectOption('#look-at', '');
    assert.equal(await page.evaluate(() => document.getElementById('face').getAttribute('look-at')), '');
    // The knots: chord re-rigs the face and goes into the hash; centripetal (the default) leaves it.
    await page.selectOption('#knots', 'chord');
    await page.waitForFunction(() => document.getElementById('face').face.knots === 'chord' && /knots=chord/.test(location.hash));
    await page.selectOption('#knots', 'centripetal');
    await page.waitForFunction(() => document.getElementById('face').face.knots === 'centripetal' && !/knots=/.test(location.hash));
    // The order: 4 takes the paper's configuration (a = 1, shared knots) into the controls and the hash; 6 the default again.
    await page.selectOption('#order', '4');
    await page.waitForFunction(() => document.getElementById('face').face.order === 4);
    assert.deepEqual(
      await page.evaluate(() => [document.getElementById('face').face.a, document.getElementById('a').value, document.getElementById('tangents').disabled, document.getElementById('face').face.knots, document.getElementById('knots').value]),
      [1, '1', true, 'shared', 'shared'],
    );
    await page.waitForFunction(() => /order=4/.test(location.hash) && /[#&]a=1(&|$)/.test(location.hash) && /knots=shared/.test(location.hash));
    await page.selectOption('#order', '6');
    await page.waitForFunction(() => document.getElementById('face').face.order === 6 && !/order=|[#&]a=|knots=/.test(location.hash));
    assert.deepEqual(await page.evaluate(() => [document.getElementById('face').face.a, document.getElementById('knots').value]), [0.5, 'centripetal']);
    // Another built-in model keeps the parameters shown (nu 21), then back to james at 31.
    await page.selectOption('#model', 'mediapipe-canonical');
    await page.waitForFunction(() => document.getElementById('face').face.name === 'mediapipe-canonical');
    await page.waitForFunction(() => document.getElementById('face').face.vertexCount === 9 * 20 * 41 + 41);
    await page.selectOption('#model', 'james');
    await page.waitForFunction(() => document.getElementById('face').face.name === 'james');
    await page.locator('#nu').fill('31');
    await page.locator('#nu').dispatchEvent('change');
    await page.waitForFunction(() => document.getElementById('face').face.vertexCount === 11111);

    // A bad model file: a clear message, and the face shown stays.
    const shown = await page.evaluate(() => document.getElementById('face').face.name);
    await page.setInputFiles('#file', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from('{"format": "pde-face-model", "version": 1, "z_mirror": 0, "curves": []}') });
    await page.waitForFunction(() => /^model-load: /.test(document.getElementById('status').textContent));
    const bad = await page.evaluate(() => ({ message: document.getElementById('status').textContent, name: document.getElementById('face').face.name }));
    t.diagnostic(`a bad file says: ${bad.message}`);
    assert.equal(bad.name, shown, 'the face shown before stays');
    assert.match(bad.message, /bad\.json.*curves/);
    // The same, dropped on the face.
    await page.evaluate(() => {
      const files = new DataTransfer();
      files.items.add(new File(['{"format": "pde-face-model", "version": 7, "z_mirror": 0, "curves": []}'], 'dropped.json', { type: 'application/json' }));
      const stage = document.querySelector('.stage');
      stage.dispatchEvent(new DragEvent('dragover', { dataTransfer: files, bubbles: true, cancelable: true }));
      document.getElementById('face').dispatchEvent(new DragEvent('drop', { dataTransfer: files, bubbles: true, cancelable: true }));
    });
    // (It says "Loading dropped.json…" first.)
    await page.waitForFunction(() => /^model-load: .*dropped\.json/.test(document.getElementById('status').textContent));
    const dropped = await page.evaluate(() => ({ message: document.getElementById('status').textContent, name: document.getElementById('face').face.name }));
    t.diagnostic(`a bad dropped file says: ${dropped.message}`);
    assert.match(dropped.message, /^model-load: .*dropped\.json.*version 7/);
    assert.equal(dropped.name, shown, 'the face shown before stays');

    // The state goes into the hash, and a page opened at that hash shows it.
    await page.locator('input[data-name="au2"]').fill('0.4');
    await page.waitForFunction(() => location.hash.includes('expression=au2'));
    const hash = await page.evaluate(() => location.hash);
    const again = await chrome.page();
    await again.goto(`${server.url}/?backend=${backend}${hash.replace('expression=', 'camera=20%2C5%2C1.2&expression=')}&order=4&a=1`);
    await again.waitForSelector('body[data-ready]');
    const restored = await again.evaluate(() => {
      const el = document.getElementById('face');
      return {
        expression: el.face.expression,
        camera: [...el.view.cameraState()].map((x) => Math.round(x * 10) / 10),
        au2: document.querySelector('input[data-name="au2"]').value,
        method: [el.face.order, el.face.a, document.getElementById('order').value],
      };
    });
    assert.deepEqual(restored, { expression: 'au2:0.4', camera: [20, 5, 1.2], au2: '0.4', method: [4, 1, '4'] }, `from ${hash}`);
    assert.deepEqual(again.problems, []);
    await again.close();

    // The overlays: the generating curves (the ones AU2 moves in orange),
    // then the wireframe; a bad overlay name is reported and the face kept.
    const orange = (f) => {
      let n = 0;
      for (let i = 0; i < f.data.length; i += 4) if (f.data[i + 3] > 0 && f.data[i] > 200 && f.data[i + 1] < 170 && f.data[i + 2] < 80) n++;
      return n;
    };
    const bare = await page.evaluate(frame);
    await page.check('input[name="overlay"][value="curves"]');
    await page.waitForFunction(() => document.getElementById('face').overlay === 'curves');
    const curves = await page.evaluate(frame);
    t.diagnostic(`orange (moved-curve) pixels: ${orange(bare)} bare, ${orange(curves)} with the curves shown`);
    assert.ok(orange(bare) < 5 && orange(curves) > 50, `${orange(bare)} → ${orange(curves)}`);
    await page.check('input[name="overlay"][value="wireframe"]');
    await page.check('input[name="overlay"][value="patches"]');
    await page.waitForFunction(() => document.getElementById('face').overlay === 'curves patches wireframe');
    const wire = await page.evaluate(frame);
    assert.ok(regionDiff(curves, wire, [0.2, 0.3, 0.8, 0.6]) > 2, 'the wireframe shows');
    await shoot(page, `demo-${backend}-overlays`);
    const refused = await page.evaluate(
      () =>
        new Promise((resolve) => {
          const el = document.getElementById('face');
          el.addEventListener('error', (e) => resolve(`${e.detail.type}: ${e.detail.message}`), { once: true });
          el.overlay = 'curves grid';
        }),
    );
    assert.match(refused, /^attribute: overlay: unknown overlay "grid"/);
    for (const box of ['curves', 'patches', 'wireframe']) await page.uncheck(`input[name="overlay"][value="${box}"]`);
    await page.waitForFunction(() => document.getElementById('face').overlay === null);
    assert.ok(regionDiff(bare, await page.evaluate(frame), [0, 0, 1, 1]) < 0.5, 'no overlay: the bare face again');

    // Download glTF: a binary glTF of the mesh shown, with its texture in it.
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-glb')]);
    const glb = await (await import('node:fs/promises')).readFile(await download.path());
    assert.equal(glb.subarray(0, 4).toString(), 'glTF');
    assert.equal(glb.readUInt32LE(8), glb.length, 'the header gives the file length');
    const doc = JSON.parse(glb.subarray(20, 20 + glb.readUInt32LE(12)).toString());
    const vertices = await page.evaluate(() => document.getElementById('face').face.vertexCount);
    assert.equal(doc.accessors[0].count, vertices);
    assert.equal(doc.images?.[0]?.mimeType, 'image/jpeg', 'james.jpg embedded');
    t.diagnostic(`glTF: ${glb.length} bytes, ${doc.accessors[0].count} vertices, ${doc.accessors[3].count / 3} triangles`);

    // The readout shows medians once the face has drawn and changed (each
    // poll changes it again: the medians are over the last second), and
    // the path the surface comes from.
    await page.waitForFunction(() => {
      const face = document.getElementById('face');
      face.setExpression(face.face.expression === 'smile:0.2' ? 'smile:0.3' : 'smile:0.2');
      return /update [\d.]+ ms · frame [\d.]+ ms .* from the gpu path/.test(document.getElementById('readout').textContent);
    }, null, { polling: 200 });
    t.diagnostic(`readout: ${await page.locator('#readout').textContent()}`);

    // On a phone-sized viewport the face and the controls are both there.
    await page.setViewportSize({ width: 390, height: 844 });
    await page.evaluate(() => window.scrollTo(0, 0));
    await animationFrames(page);
    const phone = await page.evaluate(() => {
      const box = (el) => el.getBoundingClientRect();
      const f = box(document.getElementById('face'));
      return { face: [f.width, f.height], controls: box(document.getElementById('units')).width, scroll: document.documentElement.scrollWidth };
    });
    // The face is a band across the top, edge to edge, that stays while the controls scroll under it.
    assert.ok(phone.face[0] >= 389 && phone.face[1] > 300, JSON.stringify(phone));
    assert.ok(phone.scroll <= 390 && phone.controls > 300, `no sideways scrolling on a phone: ${JSON.stringify(phone)}`);
    await page.screenshot({ path: join(ARTIFACTS, `demo-${backend}-phone.png`) });
    await page.locator('input[data-name="au25"]').scrollIntoViewIfNeeded();
    const stuck = await page.evaluate(() => ({ top: document.getElementById('face').getBoundingClientRect().top, y: scrollY }));
    assert.ok(stuck.y > 1000 && Math.abs(stuck.top) < 1, `the face stays at the top: ${JSON.stringify(stuck)}`);
    await page.screenshot({ path: join(ARTIFACTS, `demo-${backend}-phone-scrolled.png`) });
    // The only console error allowed is the browser's own line for the bad file's error event (none expected).
    assert.deepEqual(page.problems, []);
    await page.close();
  });
}
