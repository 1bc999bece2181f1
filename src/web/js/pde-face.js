// <pde-face>: a face built from PDE surfaces, as a custom element.
//
//   <script type="module" src="node_modules/pde-face/pde-face.js"></script>
//   <pde-face expression="smile:0.6" camera-controls animate alt="A smiling face"></pde-face>
//
// Attributes follow @google/model-viewer's conventions (kebab-case
// attributes, camelCase properties). The renderer is WebGPU where the
// browser has an adapter, else WebGL2 (a larger wasm, fetched only then);
// `backend="webgl2"` or `"webgpu"` forces one. See pde-face.d.ts.

import { LookAt } from './look.js';
import { GPU_LOST, decodeImage, loadBackend, packageFile, stageFor } from './stage.js';

export { loadBackend };

const TEXTURES = {
  james: () => packageFile(new URL('./assets/james.jpg', import.meta.url)),
  'mediapipe-canonical': () => packageFile(new URL('./assets/mediapipe-canonical.jpg', import.meta.url)),
};
// Built-in models whose curves the widget's wasm leaves out, to keep the
// first load small: fetched from the package when asked for.
const MODEL_FILES = {
  'mediapipe-canonical': () => packageFile(new URL('./assets/mediapipe-canonical.json', import.meta.url)),
};

/** Adds `[now, now − t0]` to `list`, keeping about the last second (and at least one entry). */
function record(list, t0) {
  const now = performance.now();
  list.push([now, now - t0]);
  while (list.length > 1 && list[0][0] < now - 1000) list.shift();
}

/** The median ms of a `record` list's last second (the newest entry's when none is that recent; 0 when empty). */
function recentMedian(list) {
  const since = performance.now() - 1000;
  const recent = list.filter(([when]) => when >= since).map(([, ms]) => ms);
  if (!recent.length) return list.length ? list[list.length - 1][1] : 0;
  recent.sort((a, b) => a - b);
  return recent[recent.length >> 1];
}

/** An error with the element's `detail.type`. */
class FaceError extends Error {
  constructor(type, message, cause) {
    super(message, cause ? { cause } : undefined);
    this.type = type;
  }
}

/** The type an error from the wasm carries in its message ("webgl-unsupported: …"). */
function typeOf(error, fallback) {
  const m = /^(webgl-unsupported|webgpu-unsupported|context-lost|render):/.exec(error?.message ?? '');
  return m ? (m[1] === 'webgpu-unsupported' ? 'webgl-unsupported' : m[1]) : fallback;
}

/**
 * A texture file's bytes as glTF takes them: PNG or JPEG as they are, any
 * other image the browser reads re-encoded as PNG.
 */
async function textureFile(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  const blob = await response.blob();
  const bytes = new Uint8Array(await blob.arrayBuffer());
  if (bytes[0] === 0x89 && bytes[1] === 0x50 && bytes[2] === 0x4e && bytes[3] === 0x47) return { bytes, mime: 'image/png' };
  if (bytes[0] === 0xff && bytes[1] === 0xd8) return { bytes, mime: 'image/jpeg' };
  const bitmap = await createImageBitmap(blob);
  const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
  canvas.getContext('2d').drawImage(bitmap, 0, 0);
  const png = await canvas.convertToBlob({ type: 'image/png' });
  return { bytes: new Uint8Array(await png.arrayBuffer()), mime: 'image/png' };
}

/** `#rgb`, `#rrggbb`, `#rrggbbaa` or `transparent` as straight-alpha sRGB in [0, 1]. */
function parseColor(text) {
  const t = (text ?? '').trim().toLowerCase();
  if (t === '' || t === 'transparent') return [0, 0, 0, 0];
  let m = /^#([0-9a-f])([0-9a-f])([0-9a-f])$/.exec(t);
  if (m) return [...m.slice(1).map((h) => parseInt(h + h, 16) / 255), 1];
  m = /^#([0-9a-f]{2})([0-9a-f]{2})([0-9a-f]{2})([0-9a-f]{2})?$/.exec(t);
  if (m) return [...m.slice(1, 4).map((h) => parseInt(h, 16) / 255), m[4] ? parseInt(m[4], 16) / 255 : 1];
  return null;
}

const STYLE = `
:host { display: inline-block; position: relative; width: 300px; height: 300px; contain: strict; outline: none; }
:host([hidden]) { display: none; }
:host(:focus-visible) { box-shadow: 0 0 0 3px #3b82f6; border-radius: 4px; }
canvas, img, .message { position: absolute; inset: 0; width: 100%; height: 100%; }
canvas { touch-action: none; }
:host([camera-controls]) canvas { cursor: grab; }
img { object-fit: contain; transition: opacity 0.3s; }
img.gone { opacity: 0; pointer-events: none; }
.message { display: flex; align-items: center; justify-content: center; text-align: center; padding: 1em;
  box-sizing: border-box; font: 14px system-ui, sans-serif; color: #555; }
.message:empty { display: none; }
`;

let sheet = null;
function styleSheet() {
  // A constructed sheet: allowed under a strict `style-src 'self'`.
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(STYLE);
  }
  return sheet;
}

const ATTRIBUTES = [
  'src', 'model', 'expression', 'alt', 'camera-controls', 'auto-rotate', 'animate', 'loading', 'poster',
  'backend', 'background', 'overlay', 'order', 'path', 'look-at',
];
const BOOLEAN = new Set(['camera-controls', 'auto-rotate', 'animate']);
// Each attribute's property is its camelCase name, but for `animate`: every
// element's `animate()` is the Web Animations API, which a page may use on
// this one too (a fade-in), so that attribute's property is `animated`.
const PROPERTY = { animate: 'animated' };
const camel = (a) => PROPERTY[a] ?? a.replace(/-([a-z])/g, (_, c) => c.toUpperCase());

// Where there is no DOM (Node, a worker, an edge runtime, a server-side
// render that picked this entry), importing defines nothing and throws
// nothing: the class extends an empty one there, and nothing registers it.
const ElementBase = globalThis.HTMLElement ?? class {};

export class PdeFaceElement extends ElementBase {
  static get observedAttributes() {
    return ATTRIBUTES;
  }

  #root;
  #canvas;
  #poster;
  #message;
  #backend = null; // { backend, api, memory }
  #stage = null; // the page's shared GPU for that backend (stage.js)
  #gpu = null; // the Gpu #view is on
  #look; // what the eyes follow (look.js)
  #face = null;
  #view = null;
  #textureUrl = null; // the texture shown, for toGlb and after a lost GPU
  #source = null; // how the face shown was made, { name } or { text }, for its copy in the solver build
  #solver = null; // the solver build's API, once loaded (solver.js)
  #copy = null; // { face, source, options }: a solver-build face, put in the shown state to mesh it
  #started = null;
  #token = 0; // bumped when the element lets its face go: work begun before stops
  #releasing = 0; // the timer that lets the face go after a disconnect
  #kept = null; // { expression, camera } kept from a face let go, for a reconnect
  #lostAt = null; // performance.now() when the GPU was lost, until it is back
  #frame = 0;
  #dirty = true;
  #visible = true; // in the viewport, as an IntersectionObserver last said (true without one)
  #observer = null;
  #resize = null;
  #pixelRatio = null; // the media query that changes when devicePixelRatio does
  #pointers = new Map();
  #morph = null; // { resolve } of a pending animateTo
  #loadedOnce = false;
  #clock0 = performance.now();
  #frameTimes = []; // [when, ms] of recent draws
  #frames = 0; // frames drawn since the element was made
  #updateTimes = []; // [when, ms] of recent expression updates (the blend of fits, and its upload)

  constructor() {
    super();
    this.#root = this.attachShadow({ mode: 'open' });
    this.#root.adoptedStyleSheets = [styleSheet()];
    this.#poster = document.createElement('img');
    this.#poster.alt = '';
    this.#poster.setAttribute('aria-hidden', 'true');
    this.#canvas = document.createElement('canvas');
    this.#message = document.createElement('div');
    this.#message.className = 'message';
    this.#message.setAttribute('role', 'status');
    this.#root.append(this.#poster, this.#canvas, this.#message);
    this.#bindControls();
    this.#look = new LookAt(this.#canvas, () => this.#applyLook());
  }

  // ---- attributes as properties -------------------------------------------------------------
  static {
    for (const a of ATTRIBUTES) {
      Object.defineProperty(this.prototype, camel(a), {
        get() {
          return BOOLEAN.has(a) ? this.hasAttribute(a) : this.getAttribute(a);
        },
        set(v) {
          if (BOOLEAN.has(a)) this.toggleAttribute(a, !!v);
          else if (v === null || v === undefined) this.removeAttribute(a);
          else this.setAttribute(a, String(v));
        },
        configurable: true,
        enumerable: true,
      });
    }
  }

  /** "webgpu" or "webgl2" once loaded, else null. */
  get renderer() {
    return this.#backend?.backend ?? null;
  }

  /** The path drawing now ("gpu" or "cpu"; a bad `path` attribute leaves it as it was), once loaded. */
  get pathInUse() {
    return this.#view?.path ?? null;
  }

  /** Whether the face has drawn its first frame. */
  get loaded() {
    return this.#loadedOnce;
  }

  /**
   * Frames drawn since the element was made: it counts up only when a frame
   * is drawn, so a page (or a test) can wait on frames rather than on time.
   */
  get frames() {
    return this.#frames;
  }

  /** Milliseconds per drawn frame: the median over the last second (the last frame's when older; 0 before any). */
  get frameTime() {
    return recentMedian(this.#frameTimes);
  }

  /** Milliseconds per expression update (the rig's blend of fits, and the fit table or mesh uploaded), as `frameTime`. */
  get updateTime() {
    return recentMedian(this.#updateTimes);
  }

  /** The model names the `model` attribute takes (once loaded; built in, or fetched from the package). */
  get models() {
    const api = this.#backend?.api;
    return api ? [...new Set([...api.Face.builtinModels(), ...Object.keys(MODEL_FILES)])] : [];
  }

  connectedCallback() {
    // Moved within the page (a disconnect and a connect in one task): the face stays.
    clearTimeout(this.#releasing);
    this.#releasing = 0;
    if (!this.hasAttribute('role')) this.setAttribute('role', 'img');
    this.#label();
    if (this.hasAttribute('camera-controls') && !this.hasAttribute('tabindex')) this.tabIndex = 0;
    this.#showPoster();
    const lazy = this.getAttribute('loading') === 'lazy';
    if ('IntersectionObserver' in globalThis) {
      // Off-screen, a face draws nothing and asks for no frames (but its
      // first, on load); lazy, it does not load until it is first on screen.
      // Until the observer first reports, it counts as off-screen.
      this.#visible = false;
      this.#observer = new IntersectionObserver((entries) => {
        this.#visible = entries[entries.length - 1].isIntersecting;
        if (!this.#visible) return;
        this.#start();
        this.#dirty = true;
        this.#wake();
      });
      this.#observer.observe(this);
    }
    if (!lazy || !this.#observer) this.#start();
    this.#resize = new ResizeObserver(() => this.#fit());
    this.#resize.observe(this);
    this.#followPixelRatio();
    this.#look.start();
    this.#wake();
  }

  disconnectedCallback() {
    this.#look.stop();
    this.#observer?.disconnect();
    this.#resize?.disconnect();
    this.#pixelRatio?.removeEventListener('change', this.#pixelRatioChanged);
    this.#pixelRatio = null;
    cancelAnimationFrame(this.#frame);
    this.#frame = 0;
    // Let the face and its GPU resources go, unless it comes back at once.
    this.#releasing = setTimeout(() => this.#release(), 0);
  }

  attributeChangedCallback(name, old, value) {
    if (old === value) return;
    switch (name) {
      case 'alt':
        this.#label();
        break;
      case 'poster':
        this.#showPoster();
        break;
      case 'camera-controls':
        if (value !== null && !this.hasAttribute('tabindex')) this.tabIndex = 0;
        break;
      case 'expression':
        if (this.#face) this.#applyExpression(value ?? '');
        else if (this.#kept) this.#kept.expression = null;
        break;
      case 'src':
      case 'model':
        // A failed load reports an error and keeps the face shown.
        if (this.#started) this.#reloadModel().catch((e) => this.#fail(e.type ?? 'model-load', e));
        break;
      case 'animate':
        this.#face?.setBlinking(this.#idle(), 1);
        this.#wake();
        break;
      case 'background':
        this.#applyBackground();
        break;
      case 'overlay':
        this.#applyOverlay();
        break;
      case 'order':
        this.#applyOrder();
        break;
      case 'path':
        this.#applyPath();
        break;
      case 'look-at':
        try {
          this.#look.set(value);
        } catch (e) {
          this.#report('attribute', e);
        }
        this.#applyLook();
        break;
      default:
        this.#wake();
    }
  }

  // ---- methods --------------------------------------------------------------------------------

  /** Sets the expression at once. Throws an Error (and keeps the face) when `spec` is bad. */
  setExpression(spec) {
    this.#requireFace();
    this.#setShown(String(spec ?? ''));
  }

  /**
   * Sets the expression at once from a tracker's weights, `{ jawOpen: 0.4, mouthSmileLeft: 0.8 }`: ARKit,
   * FACS, VRM or everyday names, each with a number in [0, 1], without writing a string. Throws an Error
   * (and keeps the face) for an unknown name, a value that is not a number in [0, 1], or a state whose
   * curves would cross.
   */
  setWeights(weights) {
    this.#requireFace();
    if (weights === null || typeof weights !== 'object' || Array.isArray(weights)) {
      throw new TypeError('<pde-face>: setWeights takes an object of names and numbers, like { jawOpen: 0.4 }');
    }
    const names = Object.keys(weights);
    const values = Object.values(weights);
    this.#show(() => this.#face.setWeights(names, values));
  }

  /**
   * Morphs to `spec` over `duration` ms with a CSS easing. Resolves when it
   * arrives (or when another change takes over); rejects at once, keeping
   * the face, when `spec` or the options are bad.
   */
  animateTo(spec, { duration = 400, easing = 'ease' } = {}) {
    try {
      this.#requireFace();
      this.#face.animateTo(String(spec ?? ''), Number(duration) / 1000, String(easing), this.#now());
    } catch (e) {
      return Promise.reject(e);
    }
    this.#settle();
    this.#expressionChanged();
    this.#wake();
    return new Promise((resolve) => {
      this.#morph = { resolve };
    });
  }

  /** The current frame as an image Blob (PNG by default). */
  async toBlob(type = 'image/png', quality) {
    this.#requireFace();
    if (!this.#view) throw new Error('<pde-face>: the GPU is being restored; try again after "context-restored"');
    this.#draw();
    // Read in the same task as the draw, before the canvas is presented.
    return new Promise((resolve, reject) =>
      this.#canvas.toBlob((b) => (b ? resolve(b) : reject(new Error('the canvas gave no image'))), type, quality),
    );
  }

  /**
   * The mesh shown now as binary glTF 2.0 (a Blob of model/gltf-binary,
   * in metres), with the texture in use embedded. The first call loads the
   * solver build (about 200 KB gzipped), which meshes and writes it.
   */
  async toGlb() {
    const face = await this.#meshed();
    const texture = this.#textureUrl ? await textureFile(this.#textureUrl) : null;
    return new Blob([face.toGlb(texture?.bytes, texture?.mime)], { type: 'model/gltf-binary' });
  }

  /**
   * The CPU mesh of the state shown now, `{positions, normals, uvs,
   * indices}` as the solver build's `Face.mesh()` gives them. The widget
   * builds draw the surface on the GPU and need no CPU mesh; the first call
   * loads the solver build (about 200 KB gzipped), which makes it.
   */
  async mesh() {
    return (await this.#meshed()).mesh();
  }

  /** The state shown now as Wavefront OBJ (as the solver build's `Face.toObj()`; loaded as for `mesh()`). */
  async toObj() {
    return (await this.#meshed()).toObj();
  }

  /** The face's API handle (see pde-face.d.ts `Face`), once loaded. */
  get face() {
    return this.#face;
  }

  /** The view's API handle (see pde-face.d.ts `View`), once loaded. */
  get view() {
    return this.#view;
  }

  // ---- loading --------------------------------------------------------------------------------

  /** The solver build's copy of the face, in the state shown now (the build loaded on first use). */
  async #meshed() {
    this.#requireFace();
    await this.#loadSolver();
    this.#requireFace();
    return this.#copyNow();
  }

  /** Loads the solver build once (solver.js shares the load) and keeps its API as `#solver`. */
  async #loadSolver() {
    this.#solver ??= await (await import('./solver.js')).loadSolver();
    return this.#solver;
  }

  /**
   * The solver-build copy of the face shown, made again when the model
   * changed, with its solver options and the expression shown now (a
   * morph's frame and a blink included), so that its CPU mesh is this
   * face's. Needs `#solver`.
   */
  #copyNow() {
    const face = this.#face;
    if (this.#copy?.source !== this.#source) {
      this.#copy?.face.free();
      const { Face } = this.#solver;
      const source = this.#source;
      this.#copy = { face: 'text' in source ? Face.fromJson(source.text) : new Face(source.name), source, options: '' };
    }
    const copy = this.#copy;
    const options = [face.modes, face.a, face.nu, face.nv, face.order, face.tangents, face.knots];
    if (copy.options !== options.join()) {
      copy.face.setParameters(...options);
      copy.options = options.join();
    }
    copy.face.setExpression(face.shownExpression);
    return copy.face;
  }

  /** Whether this build meshes on the CPU itself (the solver and WebGL2 builds; the WebGPU build asks the solver build). */
  #meshesItself() {
    return typeof this.#backend?.api.Face.prototype.adoptMesh !== 'function';
  }

  /** On the CPU path of a build with no CPU mesher: the copy's mesh of the state shown, handed to the face to draw. */
  #adopt() {
    if (this.#view?.path !== 'cpu' || this.#meshesItself() || this.#face.meshed) return;
    const copy = this.#copyNow();
    this.#face.adoptMesh(copy.positions(), copy.normals());
  }

  #requireFace() {
    if (!this.#face) throw new Error('<pde-face>: the face is not loaded yet (wait for the "load" event)');
  }

  #now() {
    return (performance.now() - this.#clock0) / 1000;
  }

  #start() {
    this.#started ??= this.#load().catch((e) => this.#fail(e.type ?? typeOf(e, 'model-load'), e));
    return this.#started;
  }

  async #load() {
    const token = this.#token;
    // One task later: attributes a page's scripts set right after adding
    // the element (its backend, its model) count from the start.
    await new Promise((resolve) => setTimeout(resolve));
    let backend;
    try {
      backend = await loadBackend(this.getAttribute('backend') ?? 'auto');
    } catch (e) {
      throw new FaceError('webgl-unsupported', `the renderer could not be loaded: ${e.message}`, e);
    }
    if (token !== this.#token) return;
    this.#backend = backend;
    this.#stage = stageFor(backend);
    this.#stage.join(this);
    this.#fit();
    try {
      await this.#attach(token);
    } catch (e) {
      throw new FaceError(typeOf(e, 'webgl-unsupported'), e.message, e);
    }
    if (token === this.#token) await this.#reloadModel();
  }

  /**
   * Puts a view of the canvas on the page's shared GPU, with the settings
   * the element has (background, overlay, the camera a lost view had, the
   * texture shown). Throws as `Gpu.open` does.
   */
  async #attach(token) {
    let gpu = await this.#stage.gpu();
    // Lost while this waited (its views are gone): the next one.
    while (!this.#stage.holds(gpu)) gpu = await this.#stage.gpu();
    if (token !== this.#token || this.#view) return;
    const view = this.#backend.api.View.on(gpu, this.#canvas);
    this.#gpu = gpu;
    this.#view = view;
    if (this.#kept?.camera) view.setCamera(...this.#kept.camera);
    this.#fit();
    this.#applyBackground();
    this.#applyOverlay();
    this.#applyPath();
    this.#applyLook();
    if (this.#face) await this.#showTexture(this.#textureUrl);
  }

  /**
   * Shows the texture at `url` (none for plain skin): shared with another
   * face on the same GPU that shows it, else decoded and uploaded. Throws
   * when it cannot be had; the view then shows plain skin.
   */
  async #showTexture(url) {
    if (!url) {
      this.#view?.setTextured(false);
      return;
    }
    const key = String(url);
    if (!this.#view?.shareTexture(key)) {
      let image;
      try {
        image = await decodeImage(url);
      } catch (e) {
        this.#view?.setTextured(false);
        throw e;
      }
      // Meanwhile another face may have uploaded it, or a lost GPU taken
      // the view (the new one, if any, is the one to show it; with none
      // yet, restoring puts it on).
      const view = this.#view;
      if (!view) return;
      if (!view.shareTexture(key)) view.setTexture(image.width, image.height, image.rgba, key);
    }
    this.#view?.setTextured(true);
  }

  /** Loads `src` (or the built-in `model`), keeping the current face on failure. */
  async #reloadModel() {
    const token = this.#token;
    const api = this.#backend?.api;
    if (!api || !this.#view) return;
    const src = this.getAttribute('src');
    let face;
    let source;
    let textureUrl;
    try {
      if (src) {
        const url = new URL(src, document.baseURI);
        const response = await fetch(url);
        if (!response.ok) throw new Error(`HTTP ${response.status} ${response.statusText}`);
        const text = await response.text();
        face = api.Face.fromJson(text);
        source = { text };
        textureUrl = face.texture ? new URL(face.texture, url) : null;
      } else {
        const name = this.getAttribute('model') ?? 'james';
        if (!api.Face.builtinModels().includes(name) && MODEL_FILES[name]) {
          const response = await fetch(MODEL_FILES[name]());
          if (!response.ok) throw new Error(`HTTP ${response.status} ${response.statusText}`);
          const text = await response.text();
          face = api.Face.fromJson(text);
          source = { text };
        } else {
          face = new api.Face(name);
          source = { name };
        }
        textureUrl = TEXTURES[name]?.() ?? null;
      }
    } catch (e) {
      throw new FaceError('model-load', `the model ${src ?? this.getAttribute('model')} could not be loaded: ${e.message}`, e);
    }
    if (token !== this.#token) {
      face.free();
      return;
    }
    this.#applyOrder(face);
    // A face let go and connected again comes back as it was.
    const expression = this.#kept?.expression ?? this.getAttribute('expression') ?? '';
    try {
      face.setExpression(expression);
    } catch (e) {
      this.#report('expression', e);
    }
    let shownTexture = null;
    if (this.#view) {
      try {
        await this.#showTexture(textureUrl);
        shownTexture = textureUrl;
      } catch (e) {
        this.#report('texture-load', e);
      }
    }
    if (token !== this.#token) {
      face.free();
      return;
    }
    this.#face?.free();
    this.#face = face;
    this.#source = source;
    this.#kept = null;
    this.#textureUrl = shownTexture;
    face.setBlinking(this.#idle(), 1);
    this.#message.textContent = '';
    this.#dirty = true;
    if (this.#view) this.#draw();
    this.#poster.classList.add('gone');
    this.#loadedOnce = true;
    this.dispatchEvent(new CustomEvent('load', { detail: { renderer: this.#backend.backend, adapter: this.#gpu?.adapter ?? '' } }));
    this.#wake();
  }

  /**
   * The shared GPU was lost (`gpu`, or this view found it so when it drew):
   * tells the page, keeps the face and the camera, and puts the view on a
   * new GPU as soon as one opens, retrying while there is none.
   */
  [GPU_LOST](gpu, message) {
    if (!this.#view || gpu !== this.#gpu) return;
    const camera = this.#view.cameraState();
    this.#kept = { ...this.#kept, camera: [...camera] };
    this.#view.free();
    this.#view = null;
    this.#gpu = null;
    cancelAnimationFrame(this.#frame);
    this.#frame = 0;
    this.#lostAt = performance.now();
    this.#report('context-lost', new FaceError('context-lost', message));
    this.#restore(this.#token);
  }

  async #restore(token) {
    for (let wait = 50; token === this.#token && !this.#view; wait = Math.min(2 * wait, 2000)) {
      try {
        await this.#attach(token);
      } catch {
        await new Promise((resolve) => setTimeout(resolve, wait));
      }
    }
    if (token !== this.#token || !this.#view) return;
    // The face has the expression and the view the camera now.
    if (this.#face) this.#kept = null;
    this.#dirty = true;
    if (this.#face) this.#draw();
    const ms = performance.now() - this.#lostAt;
    this.#lostAt = null;
    this.dispatchEvent(new CustomEvent('context-restored', { detail: { renderer: this.#backend.backend, ms } }));
    this.#wake();
  }

  /**
   * Lets the face go, after a disconnect that no connect followed: the
   * wasm memory and the GPU resources are freed now, not when the
   * collector gets to them. Connected again, it loads anew, with the
   * expression and camera it had.
   */
  #release() {
    this.#releasing = 0;
    this.#token++;
    if (this.#face) this.#kept = { expression: this.#face.expression, camera: this.#view ? [...this.#view.cameraState()] : null };
    this.#settle();
    this.#stage?.leave(this);
    this.#view?.free();
    this.#face?.free();
    this.#copy?.face.free();
    this.#view = this.#face = this.#gpu = this.#copy = null;
    this.#started = null;
    this.#loadedOnce = false;
    this.#lostAt = null;
    this.#poster.classList.remove('gone');
  }

  #fail(type, error) {
    // Text, never HTML; and a face already shown stays, with no message over
    // it. With no GPU at all, a plain sentence; the event has the details.
    if (!this.#face) {
      const asked = { webgpu: 'WebGPU', webgl2: 'WebGL2' }[this.getAttribute('backend')];
      const none = asked ? `this browser does not offer ${asked}` : 'this browser offers neither WebGPU nor WebGL2';
      const why = type === 'webgl-unsupported' ? none : error.message;
      this.#message.textContent = this.hasAttribute('poster') ? '' : `This face cannot be shown: ${why}.`;
    }
    this.#report(type, error);
  }

  #report(type, error) {
    this.dispatchEvent(new CustomEvent('error', { detail: { type, message: error?.message ?? String(error), error } }));
  }

  // ---- state ----------------------------------------------------------------------------------

  /** Sets the face's expression at once (timed), ends a morph, tells listeners; throws for a bad `spec`. */
  #setShown(spec) {
    this.#show(() => this.#face.setExpression(spec));
  }

  /** Runs `set`, a change of the face's state at once, then as `#setShown`; throws what `set` throws. */
  #show(set) {
    const t0 = performance.now();
    set();
    this.#prepare();
    record(this.#updateTimes, t0);
    this.#settle();
    this.#expressionChanged();
  }

  #applyExpression(spec) {
    try {
      this.#setShown(spec);
    } catch (e) {
      this.#report('expression', e);
    }
  }

  #expressionChanged() {
    this.#dirty = true;
    this.#wake();
    this.dispatchEvent(new CustomEvent('expression-change', { detail: { expression: this.#face.expression } }));
  }

  /** Ends a pending `animateTo` promise: it arrived, or another change took over. */
  #settle() {
    this.#morph?.resolve();
    this.#morph = null;
  }

  /** What `look-at` follows now, on the view (drawn with the next frame). */
  #applyLook() {
    if (!this.#view) return;
    try {
      this.#view.setLookAt(...this.#look.args());
    } catch (e) {
      this.#report('attribute', e);
    }
    this.#dirty = true;
    this.#wake();
  }

  /** The `overlay` attribute on the view; an unknown name is reported and the overlay shown stays. */
  #applyOverlay() {
    if (!this.#view) return;
    try {
      this.#view.setOverlay(this.getAttribute('overlay') ?? '');
    } catch (e) {
      this.#report('attribute', e);
    }
    this.#dirty = true;
    this.#wake();
  }

  /**
   * The `path` attribute on the view: "gpu" (or none) evaluates the surface
   * on the GPU from the state's fit, "cpu" draws the CPU mesh. A
   * bad value is reported and the path drawn stays.
   */
  #applyPath() {
    if (!this.#view) return;
    const path = (this.getAttribute('path') ?? 'gpu').trim();
    if (path === 'cpu' && !this.#meshesItself() && !this.#solver) {
      // The WebGPU build has no CPU mesher: the solver build meshes for
      // it. Until that is loaded the path drawn stays.
      const token = this.#token;
      this.#loadSolver().then(
        () => token === this.#token && this.#applyPath(),
        (e) => this.#report('attribute', new Error(`path "cpu": the solver build, which meshes for it, could not be loaded: ${e.message}`, { cause: e })),
      );
      return;
    }
    try {
      this.#view.setPath(path);
    } catch (e) {
      this.#report('attribute', e);
    }
    this.#dirty = true;
    this.#wake();
  }

  /**
   * The `order` attribute on the face: "6" (or none) the default, "4" the
   * paper's configuration. A bad value is reported and the face stays as it is.
   */
  #applyOrder(face = this.#face) {
    if (!face) return;
    const value = this.getAttribute('order') ?? '6';
    const order = { 4: 4, 6: 6 }[value.trim()];
    try {
      if (!order) throw new Error(`order ${JSON.stringify(value)} is not 4 (the paper's configuration) or 6 (smooth joins)`);
      if (face.order !== order) face.setOrder(order);
    } catch (e) {
      this.#report('attribute', e);
    }
    this.#dirty = true;
    this.#wake();
  }

  #applyBackground() {
    const c = parseColor(this.getAttribute('background'));
    if (!c) {
      this.#report('attribute', new Error(`background ${JSON.stringify(this.getAttribute('background'))} is not #rrggbb or transparent`));
      return;
    }
    this.#view?.setBackground(...c);
    this.#dirty = true;
    this.#wake();
  }

  #idle() {
    return this.hasAttribute('animate') && !globalThis.matchMedia?.('(prefers-reduced-motion: reduce)').matches;
  }

  #label() {
    const alt = this.getAttribute('alt');
    if (alt) this.setAttribute('aria-label', alt);
    else this.removeAttribute('aria-label');
  }

  #showPoster() {
    const poster = this.getAttribute('poster');
    if (poster) this.#poster.src = poster;
    else this.#poster.removeAttribute('src');
    this.#poster.hidden = !poster;
  }

  /**
   * Refits the canvas when devicePixelRatio changes with no resize (browser
   * zoom, a window moved to another screen), which a ResizeObserver of the
   * CSS box does not report: a `(resolution: …dppx)` query of the current
   * ratio changes once, and is then replaced by one of the new ratio.
   */
  #followPixelRatio() {
    this.#pixelRatio?.removeEventListener('change', this.#pixelRatioChanged);
    this.#pixelRatio = globalThis.matchMedia?.(`(resolution: ${globalThis.devicePixelRatio || 1}dppx)`) ?? null;
    this.#pixelRatio?.addEventListener('change', this.#pixelRatioChanged);
  }

  #pixelRatioChanged = () => {
    this.#followPixelRatio();
    this.#fit();
  };

  /** Sizes the canvas to the element's box in device pixels. */
  #fit() {
    const dpr = globalThis.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(this.clientWidth * dpr));
    const h = Math.max(1, Math.round(this.clientHeight * dpr));
    const resized = this.#canvas.width !== w || this.#canvas.height !== h;
    if (resized) {
      this.#canvas.width = w;
      this.#canvas.height = h;
    }
    this.#view?.resize(w, h);
    this.#dirty = true;
    // A resized canvas is blank: draw it now (a ResizeObserver runs before
    // the paint), so that no empty frame shows while the page resizes.
    if (resized && this.#view && this.#face && this.#visible && this.#lostAt === null) this.#draw();
    this.#wake();
  }

  // ---- frames ---------------------------------------------------------------------------------

  #wake() {
    // (While a lost GPU is restored, the view waits for its texture.)
    if (!this.#frame && this.isConnected && this.#face && this.#view && this.#visible && this.#lostAt === null) {
      this.#frame = requestAnimationFrame(() => this.#tick());
    }
  }

  #tick() {
    this.#frame = 0;
    if (!this.#face || !this.#view || !this.isConnected || !this.#visible) return;
    const now = this.#now();
    const wasAnimating = this.#face.animating;
    try {
      const t0 = performance.now();
      if (this.#face.tick(now)) {
        this.#prepare();
        record(this.#updateTimes, t0);
        this.#dirty = true;
      }
    } catch (e) {
      this.#report('expression', e);
      this.#settle();
    }
    if (wasAnimating && !this.#face.animating) this.#settle();
    const idle = this.#idle();
    if (idle) {
      this.#view.setBreath(0.004 * Math.sin((2 * Math.PI * now) / 4.2));
      this.#dirty = true;
    }
    if (this.hasAttribute('auto-rotate') && !this.#pointers.size) {
      // A slow sway, not a spin: the face is open at the back.
      const yaw = 25 * Math.sin(now * 0.35);
      const [, pitch, zoom] = this.#view.cameraState();
      this.#view.setCamera(yaw, pitch, zoom);
      this.#dirty = true;
    }
    if (this.#dirty) this.#draw();
    if (idle || this.#face.animating || this.hasAttribute('auto-rotate')) this.#wake();
  }

  /** Uploads a changed state (the fit table, or the mesh on the CPU path), so that an update's time counts it. */
  #prepare() {
    try {
      this.#adopt();
      this.#view?.prepare(this.#face);
    } catch (e) {
      this.#renderFailed(e);
    }
  }

  #renderFailed(e) {
    const type = typeOf(e, 'render');
    if (type === 'context-lost') this[GPU_LOST](this.#gpu, e.message);
    else this.#report(type, e);
  }

  #draw() {
    const t0 = performance.now();
    try {
      this.#adopt();
      this.#view.draw(this.#face);
    } catch (e) {
      this.#renderFailed(e);
      return;
    }
    this.#dirty = false;
    this.#frames++;
    record(this.#frameTimes, t0);
  }

  // ---- camera controls ------------------------------------------------------------------------

  #bindControls() {
    const c = this.#canvas;
    const on = () => this.hasAttribute('camera-controls') && this.#view;
    c.addEventListener('pointerdown', (e) => {
      if (!on()) return;
      c.setPointerCapture(e.pointerId);
      this.#pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    });
    const up = (e) => this.#pointers.delete(e.pointerId);
    c.addEventListener('pointerup', up);
    c.addEventListener('pointercancel', up);
    c.addEventListener('pointermove', (e) => {
      const p = this.#pointers.get(e.pointerId);
      if (!p || !on()) return;
      if (this.#pointers.size === 1) {
        this.#view.orbit(-(e.clientX - p.x) * 0.01, (e.clientY - p.y) * 0.01);
      } else {
        // Pinch: the change in distance between the two pointers.
        const [a, b] = [...this.#pointers.values()];
        const before = Math.hypot(a.x - b.x, a.y - b.y);
        p.x = e.clientX;
        p.y = e.clientY;
        const after = Math.hypot(a.x - b.x, a.y - b.y);
        if (before > 0 && after > 0) this.#view.zoom(before / after);
      }
      p.x = e.clientX;
      p.y = e.clientY;
      this.#dirty = true;
      this.#wake();
    });
    c.addEventListener(
      'wheel',
      (e) => {
        if (!on()) return;
        e.preventDefault();
        this.#view.zoom(Math.exp(e.deltaY * 0.001));
        this.#dirty = true;
        this.#wake();
      },
      { passive: false },
    );
    this.addEventListener('keydown', (e) => {
      if (!on()) return;
      const step = (5 * Math.PI) / 180;
      const keys = {
        ArrowLeft: () => this.#view.orbit(step, 0),
        ArrowRight: () => this.#view.orbit(-step, 0),
        ArrowUp: () => this.#view.orbit(0, step),
        ArrowDown: () => this.#view.orbit(0, -step),
        '+': () => this.#view.zoom(0.9),
        '=': () => this.#view.zoom(0.9),
        '-': () => this.#view.zoom(1 / 0.9),
        Home: () => this.#view.setCamera(0, 0, 1),
      };
      if (!keys[e.key]) return;
      e.preventDefault();
      keys[e.key]();
      this.#dirty = true;
      this.#wake();
    });
  }
}

if (globalThis.customElements && !customElements.get('pde-face')) {
  customElements.define('pde-face', PdeFaceElement);
}
