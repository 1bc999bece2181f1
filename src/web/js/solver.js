// pde-face in a browser without the widget: the solver-only API, for users
// who bring their own renderer.
//
//   import { loadSolver } from 'pde-face/solver';
//   const { Face } = await loadSolver();
import { packageFile } from './stage.js';
import init, { Face, buildInfo, enablePanicMessages, meshToGlb } from './wasm/solver/pde_face.js';

let ready = null;

/** Loads the solver's wasm once; resolves to the API. */
export function loadSolver() {
  const wasm = packageFile(new URL('./wasm/solver/pde_face_bg.wasm', import.meta.url), 'wasm/solver/pde_face_bg.wasm');
  ready ??= init({ module_or_path: wasm }).then(() => ({
    Face,
    buildInfo,
    enablePanicMessages,
    meshToGlb,
  }));
  return ready;
}
