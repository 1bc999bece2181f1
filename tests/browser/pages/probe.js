// Helpers the browser tests call with page.evaluate: make an element and
// wait for its first event, and measure its pixels.
import { loadBackend } from '../../../pkg/pde-face.js';
import { stageFor } from '../../../pkg/stage.js';
import { decodePng } from './pixels.js';

/** Appends a <pde-face> with `attrs`; resolves to its first load or error event. */
window.makeFace = (attrs, size = 320) =>
  new Promise((resolve) => {
    const el = document.createElement('pde-face');
    for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
    el.style.width = el.style.height = `${size}px`;
    el.addEventListener('load', (e) => resolve({ event: 'load', detail: { renderer: e.detail.renderer, adapter: e.detail.adapter } }), { once: true });
    el.addEventListener('error', (e) => resolve({ event: 'error', detail: { type: e.detail.type, message: e.detail.message } }), { once: true });
    document.body.append(el);
    window.last = el;
  });

/** The element's current frame as RGBA (via toBlob, the element's own API). */
window.grab = async (el = window.last) => {
  const bitmap = await createImageBitmap(await el.toBlob());
  const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
  const ctx = canvas.getContext('2d');
  ctx.drawImage(bitmap, 0, 0);
  return { width: bitmap.width, height: bitmap.height, data: ctx.getImageData(0, 0, bitmap.width, bitmap.height).data };
};

/** Which pixels are face: not the white background. */
function mask({ width, height, data }) {
  const m = new Uint8Array(width * height);
  for (let i = 0; i < width * height; i++) {
    const d = Math.abs(255 - data[4 * i]) + Math.abs(255 - data[4 * i + 1]) + Math.abs(255 - data[4 * i + 2]);
    m[i] = d > 30 ? 1 : 0;
  }
  return m;
}

/** Coverage, the box of the face, and how well its silhouette mirrors left to right (IoU). */
window.shape = async () => {
  const img = await grab();
  const { width, height } = img;
  const m = mask(img);
  let n = 0, x0 = width, x1 = 0, y0 = height, y1 = 0, both = 0, either = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      if (m[y * width + x]) {
        n++;
        x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      }
    }
  }
  const cx = (x0 + x1) / 2;
  for (let y = y0; y <= y1; y++) {
    for (let x = x0; x <= x1; x++) {
      const mx = Math.round(2 * cx - x);
      if (mx < 0 || mx >= width) continue;
      const a = m[y * width + x], b = m[y * width + mx];
      both += a & b; either += a | b;
    }
  }
  return { coverage: n / (width * height), box: [x0, y0, x1, y1], mirrorIoU: either ? both / either : 0 };
};

/** Mean absolute difference (0–255) of two frames over a box given in fractions of the face's box. */
window.regionDiff = (a, b, box, [fx0, fy0, fx1, fy1]) => {
  const [x0, y0, x1, y1] = box;
  const w = x1 - x0, h = y1 - y0;
  let sum = 0, n = 0;
  for (let y = Math.round(y0 + fy0 * h); y < Math.round(y0 + fy1 * h); y++) {
    for (let x = Math.round(x0 + fx0 * w); x < Math.round(x0 + fx1 * w); x++) {
      const i = 4 * (y * a.width + x);
      for (let c = 0; c < 3; c++) sum += Math.abs(a.data[i + c] - b.data[i + c]);
      n += 3;
    }
  }
  return sum / n;
};

/**
 * Medians over `frames` animation frames of one expression update plus one
 * draw, and of the interval between frames. With `finished`, each frame is
 * also waited for: the canvas read back through a 1 × 1 2D canvas, which
 * waits for the GPU. Without it the draws only queue work, and a GPU slower
 * than the page (SwiftShader here, with rAF unthrottled) falls behind until
 * the queue is full; from then on each draw waits for it.
 */
window.timeFrames = async (frames = 60, { finished = false } = {}) => {
  const el = window.last;
  const canvas = el.shadowRoot.querySelector('canvas');
  const probe = new OffscreenCanvas(1, 1).getContext('2d', { willReadFrequently: true });
  const work = [], gaps = [];
  let prev = performance.now();
  for (let k = 0; k < frames; k++) {
    await new Promise((r) => requestAnimationFrame(r));
    const t0 = performance.now();
    gaps.push(t0 - prev);
    prev = t0;
    el.face.setExpression(k % 2 ? 'smile:0.8' : 'frown:0.5, au2:0.4');
    el.view.draw(el.face);
    if (finished) {
      probe.drawImage(canvas, 0, 0, 1, 1);
      probe.getImageData(0, 0, 1, 1);
    }
    work.push(performance.now() - t0);
  }
  const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];
  return { update_and_draw_ms: median(work), frame_ms: median(gaps.slice(1)) };
};

/** Mean absolute difference (0–255) of two same-sized PNG screenshots, given as base64. */
window.meanDiff = async (first, second) => {
  const [a, b] = [(await decodePng(first)).data, (await decodePng(second)).data];
  let sum = 0;
  for (let i = 0; i < a.length; i += 4) sum += Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]);
  return sum / (0.75 * a.length);
};

/**
 * `rounds` times: makes `batch` faces with `attrs`, waits for them all to
 * load, removes them and lets them go. Resolves to the first failure, if
 * any, and the median ms of a round.
 */
window.cycle = async (rounds, batch, attrs) => {
  const times = [];
  for (let i = 0; i < rounds; i++) {
    const t0 = performance.now();
    const made = await Promise.all(Array.from({ length: batch }, () => makeFace(attrs, 160)));
    const failed = made.find((m) => m.event !== 'load');
    if (failed) return { round: i, ...failed };
    for (const el of document.querySelectorAll('pde-face')) el.remove();
    // An element lets its face go a task after it leaves the page.
    await new Promise((resolve) => setTimeout(resolve, 0));
    times.push(performance.now() - t0);
  }
  const slowest = times.map((ms, round) => [Math.round(ms), round]).sort((a, b) => b[0] - a[0]).slice(0, 8);
  times.sort((a, b) => a - b);
  return { event: 'done', roundMs: times[times.length >> 1], slowest };
};

/** What a page of faces holds: the wasm instance's memory for `backend`, the faces on its shared GPU and their textures there. */
window.holdings = async (backend) => {
  const loaded = await loadBackend(backend);
  const stage = stageFor(loaded);
  (window.stages ??= {})[backend] = stage;
  return { wasmBytes: loaded.memory.buffer.byteLength, members: stage.size, textures: (await stage.gpu()).textureCount };
};

/** Whether the shared GPU of `backend` (once `holdings` has seen it) has freed all that its faces let go of. */
window.collected = (backend) => !window.stages[backend].collecting;
