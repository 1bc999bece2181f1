// The demo page: one <pde-face>, driven as a user's page would drive it
// through the package's public API: an expression box, one slider per FACS
// action unit (grouped, with the FACS letter of its intensity and a
// left/right link for sided units), and presets that morph to the paper's
// expressions and the six emotion prototypes. The element is imported after
// the page has chosen its backend from the URL (?backend=webgpu|webgl2).
import { controlsOf } from './meaning.js';

const face = document.getElementById('face');
const input = document.getElementById('expression');
const status = document.getElementById('status');
const unitsBox = document.getElementById('units');
const backend = new URLSearchParams(location.search).get('backend');
if (backend) face.setAttribute('backend', backend);
// The state in the URL's hash: #model=…&expression=…&camera=yaw,pitch,zoom&overlay=…, and the
// method's parameters that differ from the defaults (order, tangents, knots, modes, a, nu, nv).
const shared = new URLSearchParams(location.hash.slice(1));
if (shared.get('model')) face.setAttribute('model', shared.get('model'));
if (shared.get('expression')) face.setAttribute('expression', shared.get('expression'));
if (shared.get('overlay')) face.setAttribute('overlay', shared.get('overlay'));
await import('./node_modules/pde-face/pde-face.js');

// The groups the sliders come in, by action unit number (a presentation
// choice of this page; the units themselves come from Face.actionUnits()).
const GROUPS = [
  ['Brows', [1, 2, 4]],
  ['Eyes', [5, 7, 43, 45, 46]],
  ['Nose and cheeks', [6, 9]],
  ['Mouth', [10, 12, 14, 15, 16, 17, 20, 23, 24, 25]],
  ['Jaw', [26, 27, 30]],
  ['Head', [51, 52, 53, 54, 55, 56, 57, 58]],
];
// The paper's expressions and its combinations (as expression strings).
const PAPER_PRESETS = [
  ['smile', 'paper-smile'],
  ['frown', 'paper-frown'],
  ['smile, left side', 'smile-left'],
  ['smile, right side', 'smile-right'],
  ['mouth open', 'paper-mouth-open'],
  ['brows raised', 'paper-brow-raise-left, paper-brow-raise-right'],
  ['eyes closed', 'au43'],
  ['lower lip to the left', 'lip-shift-left'],
  ['lower lip to the right', 'lip-shift-right'],
  ['brows raised + smile', 'brow-raise-smile'],
  ['brows raised + frown', 'brow-raise-frown'],
];

/** Every slider row: expression name → {range, letter}. */
const rows = new Map();
/** Per sided unit: its link checkbox and its names. */
const links = new Map();
let Face = null;
let names = new Map();
/** A control → the slider whose name means that control alone. */
const controlRow = new Map();

function letterOf(value) {
  return Face?.facsLetter(value) ?? '–';
}

function sliderRow(label, name, title) {
  const row = document.createElement('div');
  row.className = 'side';
  const caption = document.createElement('span');
  caption.textContent = label;
  const range = Object.assign(document.createElement('input'), { type: 'range', min: 0, max: 1, step: 0.05, value: 0 });
  range.dataset.name = name;
  range.setAttribute('aria-label', title);
  const letter = document.createElement('output');
  letter.textContent = '–';
  letter.setAttribute('aria-label', `${title}: FACS intensity`);
  range.addEventListener('input', () => {
    letter.textContent = letterOf(Number(range.value));
    applySliders();
  });
  row.append(caption, range, letter);
  rows.set(name, { range, letter, row });
  return row;
}

function buildUnits(units) {
  const byNumber = new Map(units.map((u) => [u.number, u]));
  for (const [title, numbers] of GROUPS) {
    const group = document.createElement('fieldset');
    const legend = document.createElement('legend');
    legend.textContent = title;
    group.append(legend);
    for (const number of numbers) {
      const unit = byNumber.get(number);
      if (!unit) continue;
      const box = document.createElement('div');
      box.className = 'unit';
      const heading = document.createElement('div');
      heading.className = 'name';
      const name = document.createElement('span');
      name.textContent = `AU${unit.number} ${unit.name}`;
      heading.append(name);
      box.append(heading);
      const full = `AU${unit.number} ${unit.name}`;
      if (unit.both) box.append(sliderRow(unit.left ? 'both' : '', unit.both, unit.left ? `${full}, both sides` : full));
      if (unit.left) box.append(sliderRow('left', unit.left, `${full}, the face's left`));
      if (unit.right) box.append(sliderRow('right', unit.right, `${full}, the face's right`));
      if (unit.both && unit.left && unit.right) {
        const label = document.createElement('label');
        label.className = 'link';
        const check = Object.assign(document.createElement('input'), { type: 'checkbox', checked: true });
        check.setAttribute('aria-label', `${full}: both sides together`);
        label.append(check, ' both sides together');
        heading.append(label);
        links.set(unit.number, { check, unit });
        check.addEventListener('change', () => {
          const [both, left, right] = [unit.both, unit.left, unit.right].map((n) => rows.get(n).range);
          if (check.checked) both.value = Math.max(Number(left.value), Number(right.value));
          else left.value = right.value = both.value;
          showLink(unit.number);
          applySliders();
        });
        showLink(unit.number);
      }
      group.append(box);
    }
    unitsBox.append(group);
  }
  const note = document.createElement('p');
  note.className = 'lede';
  note.textContent = 'Left and right are the face\u2019s own. Letters: A trace, B slight, C marked, D severe, E maximum.';
  unitsBox.append(note);
}

/** Shows a sided unit's one slider (linked) or its two. */
function showLink(number) {
  const { check, unit } = links.get(number);
  rows.get(unit.both).row.hidden = !check.checked;
  rows.get(unit.left).row.hidden = rows.get(unit.right).row.hidden = check.checked;
}

/** The expression string of the visible, non-zero sliders. */
function sliderSpec() {
  const parts = [];
  for (const [name, { range, row }] of rows) {
    const value = Number(range.value);
    if (!row.hidden && value > 0) parts.push(`${name}:${value.toFixed(2).replace(/0+$/, '').replace(/\.$/, '')}`);
  }
  return parts.join(', ');
}

function applySliders() {
  try {
    face.setExpression(sliderSpec());
    status.textContent = '';
  } catch (e) {
    status.textContent = e.message;
  }
}

function refreshLetters() {
  for (const { range, letter } of rows.values()) letter.textContent = letterOf(Number(range.value));
}

/**
 * Sets the sliders to an expression string. Returns whether they show all
 * of it (some presets move curves that no action unit does, e.g. the
 * paper's own smile).
 */
function setSlidersFrom(spec) {
  const controls = controlsOf(names, spec);
  if (!controls) return false;
  let complete = true;
  for (const { range } of rows.values()) range.value = 0;
  for (const [control, value] of controls) {
    const target = rows.get(controlRow.get(control));
    if (target) target.range.value = Math.min(1, value);
    else complete = false;
  }
  // A sided unit moved alike on both sides shows as one linked slider.
  for (const { check, unit } of links.values()) {
    const [l, r] = [controls.get(unit.left) ?? 0, controls.get(unit.right) ?? 0];
    check.checked = l === r;
    if (check.checked) rows.get(unit.both).range.value = Math.min(1, l);
    showLink(unit.number);
  }
  refreshLetters();
  return complete;
}

function morphTo(spec, label) {
  const duration = Number(document.getElementById('duration').value);
  const easing = document.getElementById('easing').value;
  const shown = setSlidersFrom(spec);
  status.textContent = shown ? '' : `“${label}” moves curves that no action unit slider shows; the sliders show the rest.`;
  face.animateTo(spec, { duration, easing }).catch((e) => {
    status.textContent = e.message;
  });
}

function presetButton(label, spec, title) {
  const button = Object.assign(document.createElement('button'), { type: 'button', textContent: label });
  button.dataset.spec = spec;
  if (title) button.title = title;
  button.addEventListener('click', () => morphTo(spec, label));
  return button;
}

face.addEventListener('load', (e) => {
  document.getElementById('renderer').textContent = `${e.detail.renderer}${e.detail.adapter ? ` (${e.detail.adapter})` : ''}`;
  status.textContent = '';
  if (Face) {
    // A model swap: the controls stay, and the new face takes the method's parameters shown.
    applyParameters();
    return;
  }
  const camera = (shared.get('camera') ?? '').split(',').map(Number);
  if (camera.length === 3 && camera.every(Number.isFinite)) face.view.setCamera(...camera);
  const models = document.getElementById('model');
  for (const name of face.models) models.append(new Option(name, name, false, name === (face.model ?? 'james')));
  Face = face.face.constructor;
  names = new Map(Face.expressionNames().map((n) => [n.name, n]));
  buildUnits(Face.actionUnits());
  for (const name of rows.keys()) {
    const meaning = names.get(name)?.meaning ?? [];
    if (meaning.length === 1 && meaning[0][1] === 1) controlRow.set(meaning[0][0], name);
  }
  const paper = document.getElementById('paper-presets');
  for (const [label, spec] of PAPER_PRESETS) paper.append(presetButton(label, spec));
  const emotions = document.getElementById('emotion-presets');
  for (const n of names.values()) if (n.source === 'emfacs') emotions.append(presetButton(n.name, n.name, n.note));
  setSlidersFrom(face.face.expression);
  defaults = Object.fromEntries(PARAMETERS.map((id) => [id, String(face.face[id])]));
  showParameters(face.face);
  if (PARAMETERS.some((id) => shared.has(id))) {
    for (const id of PARAMETERS) if (shared.has(id)) document.getElementById(id).value = shared.get(id);
    applyParameters();
  }
  showMeshSize();
  document.body.dataset.ready = '';
});
face.addEventListener('error', (e) => {
  // A file's blob: URL means nothing to its user; its name does.
  const message = opened ? e.detail.message.replaceAll(opened.url, opened.name) : e.detail.message;
  status.textContent = `${e.detail.type}: ${message}`;
});
face.addEventListener('expression-change', (e) => {
  if (document.activeElement !== input) input.value = e.detail.expression;
});

input.addEventListener('change', () => {
  try {
    face.setExpression(input.value);
    // The face's own spelling of it: numbers for FACS letters, names in full.
    const shown = setSlidersFrom(face.face.expression);
    status.textContent = shown ? '' : 'The sliders cannot show all of this expression.';
  } catch (e) {
    status.textContent = e.message;
  }
});
document.getElementById('neutral').addEventListener('click', () => morphTo('', 'neutral'));

// ---- model, share, readout ------------------------------------------------------------------

document.getElementById('model').addEventListener('change', (e) => {
  face.removeAttribute('src');
  face.model = e.target.value;
});

/** Loads a model file the user gave; a bad one fires `error` and the face stays. */
let opened = null; // { url, name } of the file the user gave last
function openModel(file) {
  if (!file) return;
  status.textContent = `Loading ${file.name}…`;
  if (opened) URL.revokeObjectURL(opened.url);
  opened = { url: URL.createObjectURL(file), name: file.name };
  face.src = opened.url;
}
document.getElementById('file').addEventListener('change', (e) => openModel(e.target.files[0]));
const stage = document.querySelector('.stage');
stage.addEventListener('dragover', (e) => {
  e.preventDefault();
  stage.classList.add('dropping');
});
stage.addEventListener('dragleave', () => stage.classList.remove('dropping'));
stage.addEventListener('drop', (e) => {
  e.preventDefault();
  stage.classList.remove('dropping');
  openModel(e.dataTransfer.files[0]);
});

/** The shareable state: model, expression, camera, overlays. */
function state() {
  const [yaw, pitch, zoom] = face.view ? [...face.view.cameraState()] : [0, 0, 1];
  const out = new URLSearchParams();
  if (!face.src && face.model && face.model !== 'james') out.set('model', face.model);
  if (face.face?.expression) out.set('expression', face.face.expression);
  const round = (x) => Math.round(x * 100) / 100;
  if (yaw || pitch || zoom !== 1) out.set('camera', [yaw, pitch, zoom].map(round).join(','));
  if (face.overlay) out.set('overlay', face.overlay);
  for (const [key, value] of Object.entries(parameters())) if (defaults && value !== defaults[key]) out.set(key, value);
  return out.toString();
}

const escapeAttribute = (text) => text.replace(/&/g, '&amp;').replace(/"/g, '&quot;').replace(/</g, '&lt;');

function copy(text, what) {
  navigator.clipboard.writeText(text).then(
    () => (status.textContent = `Copied ${what}.`),
    () => (status.textContent = `The browser refused the clipboard; the ${what}: ${text}`),
  );
}

function download(blob, name) {
  const a = Object.assign(document.createElement('a'), { href: URL.createObjectURL(blob), download: name });
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

document.getElementById('copy-expression').addEventListener('click', () => copy(face.face?.expression ?? '', 'expression'));
document.getElementById('copy-html').addEventListener('click', () => {
  const order = face.face?.order === 4 && 4;
  const attrs = [['model', !face.src && face.model], ['expression', face.face?.expression], ['overlay', face.overlay], ['order', order]]
    .filter(([, v]) => v)
    .map(([k, v]) => ` ${k}="${escapeAttribute(v)}"`)
    .join('');
  copy(`<script type="module" src="node_modules/pde-face/pde-face.js"></script>\n<pde-face${attrs} camera-controls></pde-face>`, 'HTML');
});
document.getElementById('download-png').addEventListener('click', async () => {
  try {
    download(await face.toBlob(), 'pde-face.png');
  } catch (e) {
    status.textContent = e.message;
  }
});
document.getElementById('download-obj').addEventListener('click', async () => {
  try {
    download(new Blob([await face.toObj()], { type: 'model/obj' }), 'pde-face.obj');
  } catch (e) {
    status.textContent = e.message;
  }
});
document.getElementById('download-glb').addEventListener('click', async () => {
  status.textContent = 'Writing the glTF…';
  try {
    download(await face.toGlb(), 'pde-face.glb');
    status.textContent = '';
  } catch (e) {
    status.textContent = `glTF: ${e.message}`;
  }
});

// Twice a second: the readout, and the state into the hash (replacing, not adding history).
setInterval(() => {
  if (!face.loaded) return;
  const ms = (x) => (x ? `${x.toFixed(2)} ms` : 'none yet');
  document.getElementById('readout').textContent = `update ${ms(face.updateTime)} · frame ${ms(face.frameTime)} (medians over the last second) · surface from the ${face.pathInUse ?? '?'} path`;
  const hash = state();
  if (hash !== location.hash.slice(1)) history.replaceState(null, '', hash ? `#${hash}` : location.pathname + location.search);
}, 500);

// ---- timeline -------------------------------------------------------------------------------
// Keyframes of expressions at times; between two, each control's weight
// goes linearly from one to the other (the rig blends weights linearly).

const keys = []; // { time, spec, controls }, by time
const scrub = document.getElementById('scrub');
const playButton = document.getElementById('play');
let playing = null; // { start (ms), from (s) }

function renderKeys() {
  const list = document.getElementById('keys');
  list.replaceChildren(
    ...keys.map((key, i) => {
      const item = document.createElement('li');
      const code = Object.assign(document.createElement('code'), { textContent: key.spec || '(neutral)' });
      const remove = Object.assign(document.createElement('button'), { type: 'button', textContent: 'remove' });
      remove.setAttribute('aria-label', `Remove the keyframe at ${key.time} s`);
      remove.addEventListener('click', () => {
        keys.splice(i, 1);
        renderKeys();
      });
      item.append(`${key.time.toFixed(1)} s `, code, remove);
      return item;
    }),
  );
  scrub.max = keys.length ? keys[keys.length - 1].time : 0;
}

/** The expression string at `t` seconds into the timeline. */
function specAt(t) {
  if (!keys.length) return '';
  let i = keys.findIndex((k) => k.time > t);
  if (i === -1) return keys[keys.length - 1].spec;
  if (i === 0) return keys[0].spec;
  const [a, b] = [keys[i - 1], keys[i]];
  const p = (t - a.time) / (b.time - a.time);
  const parts = [];
  for (const control of new Set([...a.controls.keys(), ...b.controls.keys()])) {
    const w = (a.controls.get(control) ?? 0) * (1 - p) + (b.controls.get(control) ?? 0) * p;
    if (Math.abs(w) > 5e-4) parts.push(`${control}:${Number(w.toFixed(3))}`);
  }
  return parts.join(', ');
}

function showAt(t) {
  scrub.value = t;
  document.getElementById('scrub-time').textContent = `${t.toFixed(2)} s`;
  try {
    face.setExpression(specAt(t));
    setSlidersFrom(face.face.expression);
  } catch (e) {
    status.textContent = e.message;
  }
}

function stop() {
  playing = null;
  playButton.textContent = 'Play';
  playButton.setAttribute('aria-pressed', 'false');
}

function frame(now) {
  if (!playing) return;
  const end = Number(scrub.max);
  let t = playing.from + (now - playing.start) / 1000;
  if (t >= end) {
    if (document.getElementById('loop').checked && end > 0) {
      playing = { start: now, from: 0 };
      t = 0;
    } else {
      showAt(end);
      stop();
      return;
    }
  }
  showAt(t);
  requestAnimationFrame(frame);
}

document.getElementById('add-key').addEventListener('click', () => {
  const spec = face.face?.expression ?? '';
  const controls = controlsOf(names, spec);
  const time = Math.max(0, Number(document.getElementById('key-time').value) || 0);
  if (!controls) {
    status.textContent = `“${spec}” uses names or letters the timeline cannot blend; use names with numbers.`;
    return;
  }
  const at = keys.findIndex((k) => k.time === time);
  if (at >= 0) keys.splice(at, 1);
  keys.push({ time, spec, controls });
  keys.sort((a, b) => a.time - b.time);
  document.getElementById('key-time').value = (time + 1).toFixed(1);
  renderKeys();
});
scrub.addEventListener('input', () => {
  stop();
  showAt(Number(scrub.value));
});
playButton.addEventListener('click', () => {
  if (playing) return stop();
  if (keys.length < 2) {
    status.textContent = 'Add two keyframes or more to play the timeline.';
    return;
  }
  const from = Number(scrub.value) >= Number(scrub.max) ? 0 : Number(scrub.value);
  playing = { start: performance.now(), from };
  playButton.textContent = 'Pause';
  playButton.setAttribute('aria-pressed', 'true');
  requestAnimationFrame(frame);
});
document.getElementById('idle').addEventListener('change', (e) => {
  face.animated = e.target.checked;
});
document.getElementById('look-at').addEventListener('change', (e) => {
  face.lookAt = e.target.value;
});

// ---- the method's parameters ----------------------------------------------------------------

function showMeshSize() {
  document.getElementById('mesh-size').textContent = `${face.face.vertexCount.toLocaleString('en')} vertices in 9 patches`;
}

const PARAMETERS = ['order', 'tangents', 'knots', 'modes', 'a', 'nu', 'nv'];
/** The method's parameters as the controls show them (strings, as in the hash). */
function parameters() {
  return Object.fromEntries(PARAMETERS.map((id) => [id, document.getElementById(id).value]));
}
/** The face's parameters when the page opened: the hash records only what differs. */
let defaults = null;

/** Shows the face's own parameters in the controls. */
function showParameters(f) {
  for (const id of PARAMETERS) document.getElementById(id).value = String(f[id]);
  document.getElementById('tangents').disabled = f.order !== 6;
}

/** Re-rigs the face for the order, tangents, knots, N, a, nu × nv shown; a bad set keeps the face and says why. */
function applyParameters() {
  const p = parameters();
  try {
    face.face.setParameters(Number(p.modes), Number(p.a), Number(p.nu), Number(p.nv), Number(p.order), p.tangents, p.knots);
    face.setExpression(face.face.expression); // draws the new mesh
    showMeshSize();
    status.textContent = '';
  } catch (e) {
    status.textContent = `The parameters order ${p.order}, ${p.knots} knots, N ${p.modes}, a ${p.a}, ${p.nu} × ${p.nv}: ${e.message}`;
  }
  showParameters(face.face);
}
for (const id of ['tangents', 'knots', 'modes', 'a', 'nu', 'nv']) document.getElementById(id).addEventListener('change', applyParameters);
// Another order takes that order's configuration (the paper's a = 1 and shared knots at order 4), keeping N and the grid.
document.getElementById('order').addEventListener('change', (e) => {
  try {
    face.face.setOrder(Number(e.target.value));
    document.getElementById('a').value = String(face.face.a);
    document.getElementById('tangents').value = face.face.tangents;
    document.getElementById('knots').value = face.face.knots;
  } catch (error) {
    status.textContent = `order ${e.target.value}: ${error.message}`;
  }
  applyParameters();
});

// ---- overlays: the curves, the patches, the wireframe (the paper's Figures 1–2, live) ----------

const overlayBoxes = [...document.querySelectorAll('input[name="overlay"]')];
const shownOverlays = new Set((face.overlay ?? '').split(/\s+/));
for (const box of overlayBoxes) {
  box.checked = shownOverlays.has(box.value);
  box.addEventListener('change', () => {
    const on = overlayBoxes.filter((b) => b.checked).map((b) => b.value).join(' ');
    if (on) face.overlay = on;
    else face.removeAttribute('overlay');
  });
}
