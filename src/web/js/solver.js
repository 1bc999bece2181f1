// pde-face in a browser without the widget: the solver-only API, for users
// who bring their own renderer.
//
//   import { loadSolver } from 'pde-face/solver';
//   const { Face } = await loadSolver();
import init, { Face, buildInfo, enablePanicMessages, meshToGlb } from './wasm/solver/pde_face.js';

let ready = null;

/** Loads the solver's wasm once; resolves to the API. */
export function loadSolver() {
  ready ??= init({ module_or_path: new URL('./wasm/solver/pde_face_bg.wasm', import.meta.url) }).then(() => ({
    Face,
    buildInfo,
    enablePanicMessages,
    meshToGlb,
  }));
  return ready;
}
