// Types of the package in Node (`pde-face`, `pde-face/solver` and
// `pde-face/node`): the solver-only API, with no renderer.
export { Face, buildInfo, enablePanicMessages, meshToGlb } from './types.js';
export type { ActionUnit, ExpressionName } from './types.js';
