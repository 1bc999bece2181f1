// Types of `pde-face/solver` in a browser: `loadSolver`, which loads the
// solver-only wasm. Its classes come as types, reached through it.
export { loadSolver } from './types.js';
export type { ActionUnit, AnimateOptions, ExpressionName, Face, Gpu, PdeFaceErrorDetail, PdeFaceErrorType, View } from './types.js';
