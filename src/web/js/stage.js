// What every <pde-face> on a page shares: the renderer's wasm (loaded once
// per backend), one GPU per backend (a page's faces draw with one device,
// and on WebGL2 with one context: browsers cap live contexts at about 16),
// and texture decoding (a texture many faces show is fetched and decoded
// once). A lost GPU is reopened for the faces that still need it.

/** The package's folder, where every module of it lies (the single-file build too). */
const PACKAGE = new URL('./', import.meta.url).href;

/**
 * A file of the package, given as a literal `new URL('./…',
 * import.meta.url)` (so that bundlers see and copy the file): that URL, or
 * the same path under `globalThis.PDE_FACE_BASE` when the page sets it: the
 * URL of the package's folder, for the single-file build loaded from
 * somewhere its files are not (a CDN that serves modules apart from other
 * files).
 */
export function packageFile(url) {
  const base = globalThis.PDE_FACE_BASE;
  if (!base || !url.href.startsWith(PACKAGE)) return url;
  const folder = String(base).endsWith('/') ? String(base) : `${base}/`;
  return new URL(url.href.slice(PACKAGE.length), new URL(folder, globalThis.location?.href));
}

const BACKENDS = {
  // Literal paths, so that bundlers see and copy them.
  webgpu: () => import('./wasm/webgpu/pde_face.js'),
  webgl2: () => import('./wasm/webgl2/pde_face.js'),
};
const WASM_URLS = {
  webgpu: () => packageFile(new URL('./wasm/webgpu/pde_face_bg.wasm', import.meta.url)),
  webgl2: () => packageFile(new URL('./wasm/webgl2/pde_face_bg.wasm', import.meta.url)),
};

const loaded = new Map();

/** Whether this browser gives a WebGPU adapter. */
async function hasWebGPU() {
  try {
    return !!(globalThis.navigator?.gpu && (await navigator.gpu.requestAdapter()));
  } catch {
    return false;
  }
}

/**
 * Loads a renderer's wasm once per page: "webgpu", "webgl2", or "auto"
 * (WebGPU where it has an adapter). Resolves to `{ backend, api, memory }`
 * (`memory`: the wasm instance's, for diagnostics).
 */
export async function loadBackend(preference = 'auto') {
  let name = preference;
  if (name === 'auto' || !BACKENDS[name]) name = (await hasWebGPU()) ? 'webgpu' : 'webgl2';
  if (!loaded.has(name)) {
    const loading = BACKENDS[name]().then(async (api) => {
      const wasm = await api.default({ module_or_path: WASM_URLS[name]() });
      return { backend: name, api, memory: wasm.memory };
    });
    // A failed load (a network error, say) may be tried again.
    loading.catch(() => loaded.delete(name));
    loaded.set(name, loading);
  }
  return loaded.get(name);
}

/** The method a `Stage` calls on each member when its GPU is lost: `member[GPU_LOST](gpu, message)`. */
export const GPU_LOST = Symbol('pde-face GPU lost');

/** Polls after a member leaves, a quarter second apart: the fewest, and the most while the GPU still has work in flight (a minute). */
const COLLECT_POLLS = 4;
const COLLECT_POLLS_MAX = 240;

/**
 * The page's GPU for one backend, shared by the faces that `join` it.
 * When it is lost, each member's `[GPU_LOST](gpu, message)` is called; the
 * next `gpu()` opens a new one.
 */
class Stage {
  #api;
  #opening = null;
  #current = null;
  #members = new Set();
  #collecting = 0;

  constructor(api) {
    this.#api = api;
  }

  /** The shared `Gpu`, opened on first use and after a loss; rejects as `Gpu.open` does. */
  gpu() {
    this.#opening ??= this.#api.Gpu.open().then(
      (gpu) => {
        this.#current = gpu;
        gpu.lost.then((message) => this.#lose(gpu, message));
        return gpu;
      },
      (error) => {
        this.#opening = null;
        throw error;
      },
    );
    return this.#opening;
  }

  /** Whether `gpu` is the one in use (not lost). */
  holds(gpu) {
    return this.#current === gpu;
  }

  join(member) {
    this.#members.add(member);
  }

  leave(member) {
    this.#members.delete(member);
    this.#collect();
  }

  /**
   * Polls the GPU a quarter second apart, so that what a member's view let
   * go of is freed once the GPU is done with it: at least `COLLECT_POLLS`
   * times (on WebGL2 each poll frees what the last one found finished),
   * then on while the GPU still has work in flight (a busy machine's GPU
   * process may lag seconds behind), up to `COLLECT_POLLS_MAX` in all.
   * `polled` counts the polls made so far.
   */
  #collect(polled = 0) {
    clearTimeout(this.#collecting);
    this.#collecting = setTimeout(() => {
      this.#collecting = 0;
      const settled = this.#current?.collect() ?? true;
      const next = polled + 1;
      if (next < COLLECT_POLLS_MAX && (next < COLLECT_POLLS || !settled)) this.#collect(next);
    }, 250);
  }

  /** Whether polls to free what members let go of are still to come (tests wait on this, not on the clock). */
  get collecting() {
    return this.#collecting !== 0;
  }

  /** Members on it, for tests and diagnostics. */
  get size() {
    return this.#members.size;
  }

  #lose(gpu, message) {
    if (this.#current !== gpu) return;
    this.#current = null;
    this.#opening = null;
    for (const member of [...this.#members]) member[GPU_LOST](gpu, message);
    gpu.free();
  }
}

const stages = new Map();

/** The page's `Stage` for a loaded backend (`loadBackend`'s result). */
export function stageFor(backend) {
  if (!stages.has(backend.backend)) stages.set(backend.backend, new Stage(backend.api));
  return stages.get(backend.backend);
}

const decoding = new Map();

/**
 * RGBA pixels of an image URL, decoded by the browser: `{ width, height,
 * rgba }`. Faces asking for the same URL at once share one fetch and
 * decode; nothing is kept afterwards (the GPU keeps the texture).
 */
export function decodeImage(url) {
  const key = String(url);
  if (!decoding.has(key)) {
    const pending = (async () => {
      const response = await fetch(url);
      if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
      const bitmap = await createImageBitmap(await response.blob());
      const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
      const ctx = canvas.getContext('2d');
      ctx.drawImage(bitmap, 0, 0);
      bitmap.close();
      const { data } = ctx.getImageData(0, 0, canvas.width, canvas.height);
      return { width: canvas.width, height: canvas.height, rgba: new Uint8Array(data.buffer) };
    })();
    decoding.set(key, pending);
    pending.then(
      () => decoding.delete(key),
      () => decoding.delete(key),
    );
  }
  return decoding.get(key);
}
