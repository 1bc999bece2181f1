// The performance page: our update-and-draw against the same mesh driven as
// morph targets in three.js (npm `three`, a dev dependency of this page),
// at the default mesh resolution and a dense one. Prints medians and the
// ratio on the page and in `window.benchLines`, which
// `tools/bench-demo.mjs` prints from headless Chromium.
import * as THREE from '../node_modules/three/build/three.module.js';
import { controlsOf } from '../meaning.js';

const el = document.getElementById('face');
const out = document.getElementById('result');
const params = new URLSearchParams(location.search);
const backend = params.get('backend');
if (backend) el.setAttribute('backend', backend);
// ?path=cpu measures the CPU mesh's path instead of the default GPU one.
if (params.get('path')) el.setAttribute('path', params.get('path'));
await import('../node_modules/pde-face/pde-face.js');

// The two expressions the frames alternate between.
const STATES = ['smile:0.8, au2-left:0.5, blink:0.3', 'frown:0.5, au2:0.4'];
const GRIDS = [
  ['default 31 × 41', 3, 1, 31, 41],
  ['dense 91 × 121', 3, 1, 91, 121],
];
const FRAMES = 120;

const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];

// Waits until a canvas's frame is drawn, the same way for both: its
// pixels are copied into a 1 × 1 2D canvas and read, which waits for the
// GPU (WebGL queues its work and returns; WebGPU too, until its frames in
// flight run out).
const probe = new OffscreenCanvas(1, 1).getContext('2d', { willReadFrequently: true });
function finish(canvas) {
  probe.drawImage(canvas, 0, 0, 1, 1);
  probe.getImageData(0, 0, 1, 1);
}
const nextFrame = () => new Promise((r) => requestAnimationFrame(r));

/**
 * Over FRAMES animation frames (after 20 to warm up): the median ms of
 * `work(k)` itself, and the median interval between frames, which counts
 * the GPU's share too where frames are not capped (headless Chromium with
 * vsync off, as tools/bench-demo.mjs runs it).
 */
async function perFrame(work) {
  const times = [], gaps = [];
  let last = 0;
  for (let k = 0; k < FRAMES + 20; k++) {
    const now = await nextFrame();
    const t0 = performance.now();
    work(k);
    if (k >= 20) times.push(performance.now() - t0);
    if (k > 20) gaps.push(now - last);
    last = now;
  }
  return { work: median(times), frame: median(gaps) };
}

/** The mesh of `face` (a solver-build face) as three.js geometry, with one relative morph target per control in `controls`. */
function morphGeometry(face, controls) {
  face.setExpression('');
  const { positions, normals, uvs, indices } = face.mesh();
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(normals, 3));
  geometry.setAttribute('uv', new THREE.BufferAttribute(uvs, 2));
  geometry.setIndex(new THREE.BufferAttribute(indices, 1));
  geometry.morphTargetsRelative = true;
  geometry.morphAttributes.position = [];
  geometry.morphAttributes.normal = [];
  for (const control of controls) {
    face.setExpression(`${control}:1`);
    const p = face.positions();
    const n = face.normals();
    for (let i = 0; i < p.length; i++) {
      p[i] -= positions[i];
      n[i] -= normals[i];
    }
    geometry.morphAttributes.position.push(new THREE.BufferAttribute(p, 3));
    geometry.morphAttributes.normal.push(new THREE.BufferAttribute(n, 3));
  }
  face.setExpression('');
  geometry.computeBoundingSphere();
  return geometry;
}

async function run() {
  await new Promise((resolve, reject) => {
    if (el.loaded) resolve();
    el.addEventListener('load', resolve, { once: true });
    el.addEventListener('error', (e) => reject(new Error(`${e.detail.type}: ${e.detail.message}`)), { once: true });
  });
  el.removeAttribute('animate');
  const { face, view } = el;
  const Face = face.constructor;
  // The CPU mesh, for three.js's geometry (and for our CPU path where the
  // build has no CPU mesher: WebGPU's), from the solver build.
  const { loadSolver } = await import('../node_modules/pde-face/solver.js');
  const copy = new (await loadSolver()).Face();
  const adopt =
    typeof face.adoptMesh === 'function'
      ? () => {
          if (view.path !== 'cpu') return;
          copy.setExpression(face.shownExpression);
          face.adoptMesh(copy.positions(), copy.normals());
        }
      : () => {};
  const names = new Map(Face.expressionNames().map((n) => [n.name, n]));
  const weights = STATES.map((s) => controlsOf(names, s));
  const controls = [...new Set(weights.flatMap((w) => [...w.keys()]))];

  const renderer = new THREE.WebGLRenderer({ canvas: document.getElementById('three'), antialias: true });
  renderer.setPixelRatio(1);
  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 1.5), new THREE.DirectionalLight(0xffffff, 1.5));
  // Like with like: the face's own texture on both sides (ours samples it
  // per fragment, mipmapped, in sRGB), at the same 320 × 320, pixel ratio 1
  // and 4× multisampling.
  const map = await new THREE.TextureLoader().loadAsync('../node_modules/pde-face/assets/james.jpg');
  map.colorSpace = THREE.SRGBColorSpace;
  map.flipY = false; // the (U, V) domain's rows run from the image's top
  const material = new THREE.MeshStandardMaterial({ map, roughness: 0.6 });

  const lines = [
    `pde-face ${el.renderer} (the ${el.pathInUse} path) vs three.js r${THREE.REVISION} WebGL2 (${controls.length} morph targets); medians over ${FRAMES} frames, ms:`,
    'work = the update and draw calls; frame = the interval between frames; ratio = ours / three.js per frame;',
    'finished = each frame read back (1 pixel through a 2D canvas), which waits for the GPU, for both;',
    `both 320 × 320 at pixel ratio 1, ${view.samples}× multisampled (three.js: antialias), textured with james.jpg`,
  ];
  for (const [label, modes, a, nu, nv] of GRIDS) {
    face.setParameters(modes, a, nu, nv);
    copy.setParameters(modes, a, nu, nv);
    let update = [];
    const ours = await perFrame((k) => {
      const t0 = performance.now();
      face.setExpression(STATES[k % 2]);
      adopt();
      update.push(performance.now() - t0);
      view.draw(face);
    });
    update = median(update);
    // The element's canvas (in its open shadow root), for the finishing read.
    const ourCanvas = el.shadowRoot.querySelector('canvas');
    const oursFinished = await perFrame((k) => {
      face.setExpression(STATES[k % 2]);
      adopt();
      view.draw(face);
      finish(ourCanvas);
    });
    // The same with the state left as it is: the draw alone (on the GPU
    // path no evaluation pass runs, on the CPU path no mesh goes up), so
    // that the difference is what a change costs the GPU.
    face.setExpression(STATES[0]);
    adopt();
    const oursStill = await perFrame(() => {
      view.draw(face);
      finish(ourCanvas);
    });
    const geometry = morphGeometry(copy, controls);
    const mesh = new THREE.Mesh(geometry, material);
    scene.add(mesh);
    const camera = new THREE.PerspectiveCamera(30, 1, 0.1, 1000);
    const { center, radius } = geometry.boundingSphere;
    camera.position.set(center.x, center.y, center.z + radius * 4);
    camera.lookAt(center);
    const influences = weights.map((w) => controls.map((c) => w.get(c) ?? 0));
    // Queued (as the page would run) and finished (with the read that
    // waits for the GPU, the same read as for ours; it has a cost of its own).
    const queued = await perFrame((k) => {
      mesh.morphTargetInfluences.splice(0, controls.length, ...influences[k % 2]);
      renderer.render(scene, camera);
    });
    const theirs = await perFrame((k) => {
      mesh.morphTargetInfluences.splice(0, controls.length, ...influences[k % 2]);
      renderer.render(scene, camera);
      finish(renderer.domElement);
    });
    scene.remove(mesh);
    geometry.dispose();
    const f = (x) => x.toFixed(2).padStart(7);
    lines.push(
      `${label.padEnd(16)} queued:   pde-face work ${f(ours.work)} (update ${f(update)}) frame ${f(ours.frame)}` +
        `   three.js work ${f(queued.work)} frame ${f(queued.frame)}   ratio ${(ours.frame / queued.frame).toFixed(2)}×`,
      `${''.padEnd(16)} finished: pde-face work ${f(oursFinished.work)}                  frame ${f(oursFinished.frame)}` +
        `   three.js work ${f(theirs.work)} frame ${f(theirs.frame)}   ratio ${(oursFinished.frame / theirs.frame).toFixed(2)}×`,
      `${''.padEnd(16)} finished, the state unchanged (the draw alone): pde-face frame ${f(oursStill.frame)}` +
        `   ratio ${(oursStill.frame / theirs.frame).toFixed(2)}×`,
    );
  }
  face.setParameters(3, 1, 31, 41);
  map.dispose();
  copy.free();
  renderer.dispose();
  return lines;
}

try {
  window.benchLines = await run();
} catch (e) {
  window.benchLines = [`the benchmark failed: ${e.message}`];
}
out.textContent = window.benchLines.join('\n');
document.body.dataset.done = '';
