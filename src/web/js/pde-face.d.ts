// Types of the package's browser entry (`pde-face`): the <pde-face>
// element and `loadBackend`. The wasm's classes come as types: they are
// reached through `loadBackend()`, or `el.face` and `el.view`.
import type { AnimateOptions, PdeFaceErrorDetail, View, WidgetFace } from './types.js';

export { loadBackend } from './types.js';
export type { ActionUnit, AnimateOptions, ExpressionName, Face, Gpu, PdeFaceErrorDetail, PdeFaceErrorType, View, WidgetFace } from './types.js';

/**
 * The element's attributes as markup gives them (for the JSX declarations
 * of `pde-face/react` and `pde-face/vue`): strings, and booleans for the
 * attributes that are there or not.
 */
export interface PdeFaceAttributes {
  src?: string;
  model?: string;
  expression?: string;
  alt?: string;
  'camera-controls'?: boolean;
  'auto-rotate'?: boolean;
  animate?: boolean;
  loading?: 'lazy' | 'eager';
  poster?: string;
  backend?: 'auto' | 'webgpu' | 'webgl2';
  background?: string;
  overlay?: string;
  order?: '4' | '6' | 4 | 6;
  path?: 'gpu' | 'cpu';
  'look-at'?: 'pointer' | 'camera' | '';
}

/** The details of the element's events. */
export interface PdeFaceEvents {
  load: CustomEvent<{ renderer: 'webgpu' | 'webgl2'; adapter: string }>;
  error: CustomEvent<PdeFaceErrorDetail>;
  'expression-change': CustomEvent<{ expression: string }>;
  'context-restored': CustomEvent<{ renderer: 'webgpu' | 'webgl2'; ms: number }>;
}

/** `<pde-face>`. */
export declare class PdeFaceElement extends HTMLElement {
  /** A model file's URL; the built-in `model` when absent. */
  src: string | null;
  /** A built-in model's name (default "james"). */
  model: string | null;
  /** The expression string, e.g. "smile:0.6, au2:B". */
  expression: string | null;
  /** The accessible name (the element has role="img"). */
  alt: string | null;
  cameraControls: boolean;
  /** A slow sway from side to side. */
  autoRotate: boolean;
  /**
   * The `animate` attribute: idle life, blinking and a slight breath (off
   * under prefers-reduced-motion). Not `animate`, which stays every
   * element's Web Animations method.
   */
  animated: boolean;
  loading: 'lazy' | 'eager' | null;
  poster: string | null;
  /** "auto" (default), "webgpu" or "webgl2". */
  backend: string | null;
  /** "transparent" (default) or #rgb / #rrggbb / #rrggbbaa. */
  background: string | null;
  /** Lines over the face, the method laid bare: any of "curves", "patches", "wireframe", space-separated. */
  overlay: string | null;
  /** The PDE's order: "6" (default: tangent-continuous joins) or "4" (the paper's configuration, a = 1, creased at the joins). */
  order: string | null;
  /**
   * Where the surface's points come from: "gpu" (default: the GPU evaluates
   * the surface from the state's fit, so an expression change
   * uploads about 32 KB) or "cpu" (the CPU mesh, uploaded whole).
   */
  path: string | null;
  /**
   * What the eyes follow: "pointer" (the mouse or touch point, anywhere on
   * the page), "camera" (the viewer, as the camera orbits), or nothing
   * (absent or empty, the default: the expression's gaze alone). The head
   * never turns; under prefers-reduced-motion the eyes hold still.
   */
  lookAt: string | null;
  /** The renderer in use once loaded. */
  readonly renderer: 'webgpu' | 'webgl2' | null;
  /** The path drawing now, once loaded (a bad `path` attribute leaves it as it was). */
  readonly pathInUse: 'gpu' | 'cpu' | null;
  readonly loaded: boolean;
  /** Frames drawn since the element was made; it changes only when a frame is drawn (wait on it, not on the clock). */
  readonly frames: number;
  /** Milliseconds per drawn frame: the median over the last second. */
  readonly frameTime: number;
  /** Milliseconds per expression update (the rig's blend of fits, and its upload: the fit table on the GPU path, the mesh on the CPU path): the median over the last second. */
  readonly updateTime: number;
  /** The names `model` takes, once loaded. */
  readonly models: string[];
  /** The face's API handle, once loaded: on WebGPU with no CPU mesh of its own (see `mesh()`). */
  readonly face: WidgetFace | null;
  readonly view: View | null;
  setExpression(spec: string): void;
  /** Sets the expression at once from weights by name, `{ jawOpen: 0.4 }`; throws, keeping the face, for a bad name or value. */
  setWeights(weights: Readonly<Record<string, number>>): void;
  /** Resolves on arrival (or when another change takes over); rejects, keeping the face, for a bad spec or options. */
  animateTo(spec: string, options?: AnimateOptions): Promise<void>;
  toBlob(type?: string, quality?: number): Promise<Blob>;
  /** The mesh shown as binary glTF (model/gltf-binary, in metres) with the texture in use; the first call loads the solver build. */
  toGlb(): Promise<Blob>;
  /** The CPU mesh of the state shown; the first call loads the solver build, which makes it (the widget draws on the GPU). */
  mesh(): Promise<{ positions: Float32Array; normals: Float32Array; uvs: Float32Array; indices: Uint32Array }>;
  /** The state shown as Wavefront OBJ (material `face` of `face.mtl`); loads the solver build as `mesh()` does. */
  toObj(): Promise<string>;
  addEventListener(type: 'error', listener: (e: CustomEvent<PdeFaceErrorDetail>) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: 'load', listener: (e: CustomEvent<{ renderer: 'webgpu' | 'webgl2'; adapter: string }>) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: 'expression-change', listener: (e: CustomEvent<{ expression: string }>) => void, options?: boolean | AddEventListenerOptions): void;
  /** After an `error` of type "context-lost": the face is drawn again, as it was, on a new GPU; `ms` since the loss. */
  addEventListener(type: 'context-restored', listener: (e: CustomEvent<{ renderer: 'webgpu' | 'webgl2'; ms: number }>) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
}

declare global {
  interface HTMLElementTagNameMap {
    'pde-face': PdeFaceElement;
  }
}
