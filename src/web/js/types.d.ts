// The declarations the package's entry points share: the API of its wasm
// (`Face` in `pde-face/solver` and in Node; in the widget's builds
// `WidgetFace`, which `Face` extends with the CPU mesh). Not an
// entry point: each of pde-face.d.ts (the browser's `pde-face`), solver.d.ts
// (`pde-face/solver` in a browser) and node.d.ts (`pde-face` and
// `pde-face/solver` in Node) exports as values exactly what its module
// does, and the rest as types.

/**
 * A face model with its expression state and animation, as the widget's
 * builds have it (`el.face`, `loadBackend()`'s `Face`): `Face` less the CPU
 * mesh's methods. The WebGPU build draws the surface on the GPU from the
 * state's fit and has no CPU mesher (the element's `mesh()`, `toObj()` and
 * `toGlb()` ask the solver build); there `adoptMesh` takes a CPU mesh that
 * the solver build made, for a view on the CPU path. The WebGL2 build's
 * face has the CPU mesh's methods as `Face` does.
 */
export declare class WidgetFace {
  /** A built-in model ("james" when absent; see `Face.builtinModels()`), neutral. Throws for an unknown name. */
  constructor(name?: string | null);
  /** A face from a model file's JSON text. Throws an Error saying what is wrong and where. */
  static fromJson(text: string): WidgetFace;
  /** The built-in models' names, the default first. */
  static builtinModels(): string[];
  /** The FACS action units and the expression names that move them. */
  static actionUnits(): ActionUnit[];
  /** Every expression name, with its meaning as [control, weight] pairs. */
  static expressionNames(): ExpressionName[];
  /** The FACS letter (A–E) of an intensity, or null for 0. */
  static facsLetter(intensity: number): string | null;
  readonly name: string;
  /** The texture file the model names (relative to the model file, or a URL). */
  readonly texture: string | undefined;
  /** The expression asked for, in full: "smile:0.8, au2-left:0.5". */
  readonly expression: string;
  /** The expression on the surface now, in full: the one asked for, or a morph's frame, with any blink. */
  readonly shownExpression: string;
  /** Whether the CPU mesh of the state shown now is made (or, on the WebGPU build, given by `adoptMesh`). */
  readonly meshed: boolean;
  /**
   * WebGPU widget build only: takes `positions` and `normals` (as a solver-build `Face` in the state shown
   * now gives them) as this state's CPU mesh, for a view on the CPU path. Throws, changing nothing, for
   * arrays of another length or a number that is not finite.
   */
  adoptMesh?(positions: Float32Array, normals: Float32Array): void;
  /** Whether a morph is under way. */
  readonly animating: boolean;
  readonly vertexCount: number;
  /** Sets the expression at once; throws (and changes nothing) for a bad string (at most 16 KiB) or a state whose curves would cross. */
  setExpression(spec: string): void;
  /**
   * Sets the expression at once from a tracker's weights: `names[k]` (ARKit, FACS, VRM or everyday) at
   * `values[k]`, a number in [0, 1]; throws (and changes nothing) for an unknown or repeated name, a value
   * that is not a number in [0, 1], arrays of different lengths (or over 1024), or a state whose curves would cross.
   */
  setWeights(names: readonly string[], values: readonly number[]): void;
  /** Morphs to `spec` over `duration` seconds with a CSS easing, from time `now` (s, the clock given to `tick`: finite, within ±1e12). */
  animateTo(spec: string, duration: number, easing: string, now: number): void;
  /** Idle blinking on or off, seeded. */
  setBlinking(on: boolean, seed: number): void;
  /** Advances the animation to `now` (s; throws, changing nothing, unless finite and within ±1e12, which holds `performance.now() / 1000` and `Date.now() / 1000`); true when the mesh changed. */
  tick(now: number): boolean;
  /**
   * Re-rigs for Fourier modes N, the PDE's a, nu × nv points per patch, and the PDE's order (4, or 6 by
   * default) with, at order 6, its tangent scheme ("c2" by default, "central" or "spline"), keeping the
   * expression; throws (and changes nothing) for a bad one. `modes`, `nu`, `nv` and `order` must be whole
   * numbers (31.5 or 2³² + 2 is refused, not rounded or wrapped); nu and nv run from 2 to 4097, at most
   * 512 × 512 points per patch in all.
   */
  setParameters(modes: number, a: number, nu: number, nv: number, order?: 4 | 6, tangents?: 'c2' | 'central' | 'spline', knots?: 'centripetal' | 'chord' | 'shared'): void;
  /** Re-rigs at order 4 with the paper's configuration (a = 1), or at order 6 with the default (a = 0.5), keeping N, nu × nv and the expression. */
  setOrder(order: 4 | 6): void;
  /** The PDE's order: 4 (eq. 1 as printed) or 6 (tangent-continuous joins, the default). */
  readonly order: number;
  /** At order 6, how the tangents at the joins are estimated. */
  readonly tangents: 'c2' | 'central' | 'spline';
  /** Where each patch meets its inner curves: by the neutral face's distances between them (their square roots, "centripetal", the default, or themselves, "chord"), or at the thirds of every patch ("shared", the paper's). */
  readonly knots: 'centripetal' | 'chord' | 'shared';
  /** Fourier modes N. */
  readonly modes: number;
  /** The PDE's parameter a. */
  readonly a: number;
  /** Mesh points per patch along u (chin to forehead) and along v (right to left). */
  readonly nu: number;
  readonly nv: number;
  /** The surface's (U, V) per vertex: U chin 0 → forehead 1, V face's right 0 → left 1. */
  uvs(): Float32Array;
  indices(): Uint32Array;
  /** Names in the expression that move nothing on this face (tracker names with no counterpart). */
  unsupportedNames(): string[];
  /** Frees the wasm memory now (otherwise when garbage-collected). */
  free(): void;
}

/**
 * A face model with its expression state and animation, and its CPU mesh
 * in wasm memory: the solver build's (Node, `pde-face/solver`).
 */
export declare class Face extends WidgetFace {
  /** A built-in model ("james" when absent; see `Face.builtinModels()`), neutral. Throws for an unknown name. */
  constructor(name?: string | null);
  /** A face from a model file's JSON text. Throws an Error saying what is wrong and where. */
  static fromJson(text: string): Face;
  /** Re-solves the mesh the long way, for comparison and benchmarks: the expression's curves moved, refitted (eqs. 2–6) and meshed, not the rig's fits blended. The same mesh to rounding. */
  solve(): void;
  positions(): Float32Array;
  normals(): Float32Array;
  mesh(): { positions: Float32Array; normals: Float32Array; uvs: Float32Array; indices: Uint32Array };
  /**
   * The state shown as Wavefront OBJ text: the surface (material `face` of `face.mtl`, see `toMtl`) with its
   * openings left out where they are open, and the eyes (sclera, iris, pupil) and the mouth's interior (teeth,
   * gums, tongue, its lining) as objects of their own, each in its material. `surfaceOnly`: the PDE surface alone.
   */
  toObj(surfaceOnly?: boolean): string;
  /**
   * The material library `face.mtl` that `toObj()` names: `face` white and matte, with `texture` (a file name
   * relative to the `.mtl`) as its diffuse map, and the eyes' and the mouth's materials (`surfaceOnly`: `face`
   * alone). Omitted: the model's own texture (`james.jpg` for the default face, the package's
   * `assets/james.jpg`); `''`: none. Throws on a name with a line break or another control character.
   * Solver build only (Node, `pde-face/solver`).
   */
  toMtl?(texture?: string, surfaceOnly?: boolean): string;
  /**
   * The state shown as binary glTF 2.0 (in metres), with a texture file (PNG or JPEG) as the skin's base colour
   * when given: a node per part (the surface, its openings left out where open, the eyes, the mouth's interior),
   * each with its material; `surfaceOnly`: the PDE surface alone. Solver build only (Node, `pde-face/solver`).
   */
  toGlb?(texture?: Uint8Array, mimeType?: 'image/png' | 'image/jpeg', surfaceOnly?: boolean): Uint8Array;
}

/**
 * A GPU device with the renderer's pipelines, which many views share
 * (widget builds only). Browsers cap a page's live WebGL contexts at about
 * 16: a page with many faces opens one `Gpu` and puts each view on it. On
 * WebGL2 it draws on one offscreen canvas, and each view copies its frames
 * into its own canvas's 2D context.
 */
export declare class Gpu {
  /** Opens one; rejects with "webgl-unsupported: …" (or "webgpu-unsupported: …") when there is no adapter. */
  static open(): Promise<Gpu>;
  readonly backend: 'webgpu' | 'webgl2';
  readonly adapter: string;
  /** Samples per pixel: 4 with multisampling. */
  readonly samples: number;
  /** Resolves with a message starting "context-lost:" when the device or context is lost; its views are dead then: open a new Gpu. */
  readonly lost: Promise<string>;
  /** Whether it is lost (at once, where `lost` waits for the browser's event). */
  readonly isLost: boolean;
  /** Face textures alive on it (shared by key, see `View.setTexture`). */
  readonly textureCount: number;
  /**
   * Frees what views let go of and the GPU has finished with (WebGL2 frees
   * such buffers at a later poll); `true` when the GPU has finished all that
   * was submitted, so nothing let go of is left to free.
   */
  collect(): boolean;
  free(): void;
}

/** A canvas with the renderer on it (widget builds only). */
export declare class View {
  /** Opens a Gpu of its own for `canvas` (see `Gpu.open`); many views should share one with `View.on`. */
  static create(canvas: HTMLCanvasElement): Promise<View>;
  /** A view of `canvas` on a shared `gpu`. On WebGL2 the canvas gets a 2D context, so it must have no other. Throws "context-lost: …" on a lost Gpu. */
  static on(gpu: Gpu, canvas: HTMLCanvasElement): View;
  /** "webgpu" or "webgl2". */
  readonly backend: 'webgpu' | 'webgl2';
  readonly adapter: string;
  /** Samples per pixel: 4 with multisampling. */
  readonly samples: number;
  resize(width: number, height: number): void;
  /** RGBA pixels, rows from the top. With a `key` (its URL, say) other views on the same Gpu can share it (`shareTexture`) while any shows it. */
  setTexture(width: number, height: number, rgba: Uint8Array, key?: string): void;
  /** Shows the texture another view on this Gpu set under `key`, if any still shows it; false otherwise. */
  shareTexture(key: string): boolean;
  setBackground(r: number, g: number, b: number, a: number): void;
  setTextured(on: boolean): void;
  /** Lines over the face: any of "curves" (the 28 generating curves; those the expression moves in orange), "patches", "wireframe"; "" for none. Throws for an unknown name. */
  setOverlay(names: string): void;
  /** Where the surface's points come from: "gpu" (default: evaluated on the GPU from the state's fit) or "cpu" (the CPU mesh). */
  readonly path: 'gpu' | 'cpu';
  /** Sets `path`; the next draw uploads the face anew, the camera stays. Throws on another name, and the path stays. */
  setPath(path: 'gpu' | 'cpu'): void;
  /** Uploads what changed in `face` since the last draw (its fit table, or its mesh on the CPU path) without drawing: the CPU's share of an expression change. */
  prepare(face: WidgetFace): void;
  orbit(yaw: number, pitch: number): void;
  zoom(factor: number): void;
  setCamera(yawDeg: number, pitchDeg: number, zoom: number): void;
  cameraState(): Float32Array;
  setBreath(lift: number): void;
  /**
   * What the eyes follow, from the next draw: "none" (the expression's gaze
   * alone), "camera" (the viewer), or "pointer" with the view's point (x, y),
   * -1 to 1 from the left and bottom edges. They turn at most 25° across and
   * 15° up or down. Throws for another mode or a coordinate that is not finite.
   */
  setLookAt(mode: 'none' | 'camera' | 'pointer', x: number, y: number): void;
  /** Draws the face; throws "context-lost: …" once the Gpu is lost, touching nothing. */
  draw(face: WidgetFace): void;
  free(): void;
}

export declare function buildInfo(): string;
export declare function enablePanicMessages(): void;

/**
 * A mesh's arrays, as `Face.mesh()` gives them, as binary glTF 2.0 named
 * `name`, with a texture file (PNG or JPEG) as its base colour when given.
 * Solver build only (Node, `pde-face/solver`).
 */
export declare function meshToGlb(
  positions: Float32Array,
  normals: Float32Array,
  uvs: Float32Array,
  indices: Uint32Array,
  name: string,
  texture?: Uint8Array,
  mimeType?: 'image/png' | 'image/jpeg',
): Uint8Array;

/** The solver-only API in a browser (`pde-face/solver`). */
export declare function loadSolver(): Promise<{
  Face: typeof Face;
  buildInfo: typeof buildInfo;
  enablePanicMessages: typeof enablePanicMessages;
  meshToGlb: typeof meshToGlb;
}>;

/** Loads a renderer's wasm ("auto": WebGPU where it has an adapter, else WebGL2). */
export declare function loadBackend(
  preference?: 'auto' | 'webgpu' | 'webgl2',
): Promise<{ backend: 'webgpu' | 'webgl2'; api: { Face: typeof WidgetFace; View: typeof View; Gpu: typeof Gpu }; memory: WebAssembly.Memory }>;

export type PdeFaceErrorType =
  | 'webgl-unsupported'
  | 'model-load'
  | 'texture-load'
  | 'context-lost'
  | 'expression'
  | 'attribute'
  | 'render';

export interface PdeFaceErrorDetail {
  type: PdeFaceErrorType;
  message: string;
  error?: unknown;
}

export interface AnimateOptions {
  /** Milliseconds (default 400). */
  duration?: number;
  /** A CSS easing: "linear", "ease" (default), "ease-in", "ease-out", "ease-in-out", "cubic-bezier(a, b, c, d)". */
  easing?: string;
}

export interface ActionUnit {
  number: number;
  name: string;
  /** "each" (each side apart), "middle" (on the midline) or "towards" (a direction). */
  sides: 'each' | 'middle' | 'towards';
  both: string | null;
  left: string | null;
  right: string | null;
}

export interface ExpressionName {
  name: string;
  source: 'control' | 'facs' | 'everyday' | 'paper' | 'emfacs' | 'arkit' | 'vrm';
  supported: boolean;
  note: string;
  meaning: [string, number][];
}

