// Many <pde-face> elements on one page (many.test.mjs): made in a grid, or
// far below it, each resolving to its first load or error event; every
// error any of them fires afterwards is kept.
import '../../../pkg/pde-face.js';
import { decodePng } from './pixels.js';

window.errors = [];

function face(attrs, parent) {
  return new Promise((resolve) => {
    const el = document.createElement('pde-face');
    for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
    el.addEventListener('load', (e) => resolve({ event: 'load', renderer: e.detail.renderer }), { once: true });
    el.addEventListener('error', (e) => {
      window.errors.push(`${e.detail.type}: ${e.detail.message}`);
      resolve({ event: 'error', type: e.detail.type, message: e.detail.message });
    });
    parent.append(el);
  });
}

/** `n` faces with `attrs` in the grid; resolves to each one's first event. */
window.crowd = (n, attrs) => Promise.all(Array.from({ length: n }, () => face(attrs, document.getElementById('grid'))));

/** One face far below the grid, out of view; resolves to its first event. */
window.below = (attrs) => face(attrs, document.getElementById('below'));

/**
 * Resolves once the face below is in view (`visible`) or out of it, as an
 * IntersectionObserver of the page's own sees it. The element's observer,
 * made before, is told in the same step, just before this one.
 */
window.seen = (visible) =>
  new Promise((resolve) => {
    const observer = new IntersectionObserver((entries) => {
      if (entries[entries.length - 1].isIntersecting === visible) {
        observer.disconnect();
        resolve(window.draws);
      }
    });
    observer.observe(document.querySelector('#below pde-face'));
  });

/** Each face in the grid now: frames drawn, and the camera's yaw. */
window.marks = () => [...document.querySelectorAll('#grid pde-face')].map((el) => ({ frames: el.frames, yaw: el.view.cameraState()[0] }));

/** Whether every face's yaw is `degrees` or more from its mark's. */
window.swayed = (marks, degrees) => window.marks().every((now, k) => Math.abs(now.yaw - marks[k].yaw) >= degrees);

/** Whether every face has drawn `n` frames or more since its mark. */
window.drewSince = (marks, n) => window.marks().every((now, k) => now.frames >= marks[k].frames + n);

/**
 * Resolves once the GPU has done all the work the faces gave it, and two
 * frames have been shown since: what a screenshot takes is then what the
 * faces last drew (on a busy machine SwiftShader runs frames behind).
 */
window.presented = async () => {
  for (const device of gpuCensus.devices) await device.queue.onSubmittedWorkDone();
  for (let i = 0; i < 2; i++) await new Promise(requestAnimationFrame);
};

/** Counts the draws of the face below (its view's draw calls from now on). */
window.countDraws = () => {
  const el = document.querySelector('#below pde-face');
  const view = el.view;
  const draw = view.draw;
  window.draws = 0;
  view.draw = function (...args) {
    window.draws++;
    return draw.apply(this, args);
  };
};

/**
 * Two screenshots of the grid (`cell` px squares, `columns` to a row), cell
 * by cell: the share of the first's pixels that are face (not the white
 * background), and the mean absolute difference (0–255) between the two.
 */
window.cellStats = async (first, second, cell, columns, count) => {
  const [a, b] = [await decodePng(first), await decodePng(second)];
  const stats = [];
  for (let k = 0; k < count; k++) {
    const [x0, y0] = [(k % columns) * cell, Math.floor(k / columns) * cell];
    let face = 0;
    let diff = 0;
    for (let y = y0; y < y0 + cell; y++) {
      for (let x = x0; x < x0 + cell; x++) {
        const i = 4 * (y * a.width + x);
        if (765 - a.data[i] - a.data[i + 1] - a.data[i + 2] > 30) face++;
        for (let c = 0; c < 3; c++) diff += Math.abs(a.data[i + c] - b.data[i + c]);
      }
    }
    stats.push({ coverage: face / (cell * cell), diff: diff / (3 * cell * cell) });
  }
  return stats;
};

/** The median ms between animation frames, over `n` frames. */
window.frameInterval = async (n) => {
  const times = [];
  let last = await new Promise(requestAnimationFrame);
  for (let i = 0; i < n; i++) {
    const now = await new Promise(requestAnimationFrame);
    times.push(now - last);
    last = now;
  }
  times.sort((a, b) => a - b);
  return times[n >> 1];
};

/**
 * The CPU's share of one frame of every face in the grid, ms: the sum over
 * the faces of each one's median draw call (`frameTime`) and median update
 * (`updateTime`: a blink's check and upload), each over its last second.
 */
window.cpuShare = () => {
  const faces = [...document.querySelectorAll('#grid pde-face')];
  const sum = (f) => faces.reduce((s, el) => s + f(el), 0);
  return { draw: sum((el) => el.frameTime), update: sum((el) => el.updateTime), path: faces[0]?.pathInUse };
};
