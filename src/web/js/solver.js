// pde-face in a browser without the widget: the solver-only API, for users
// who bring their own renderer.
//
//   import { loadSolver } from 'pde-face/solver';
//   const { Face } = await loadSolver();
import { packageFile } from './stage.js';
import init, { Face, buildInfo, enablePanicMessages, meshToGlb } from './wasm/solver/pde_face.js';

// Read when first loaded, so that a page may set PDE_FACE_BASE after importing.
const WASM_URL = () => packageFile(new URL('./wasm/solver/pde_face_bg.wasm', import.meta.url));
let ready = null;

/** Loads the solver's wasm once; resolves to the API. */
export function loadSolver() {
  ready ??= init({ module_or_path: WASM_URL() }).then(() => ({
    Face,
    buildInfo,
    enablePanicMessages,
    meshToGlb,
  }));
  return ready;
}
