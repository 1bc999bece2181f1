// pde-face in Node: the solver-only API (no renderer), ready on import.
//
//   import { Face } from 'pde-face';
//   const face = new Face();               // the default face, "james"
//   face.setExpression('smile:0.8, blink');
//   const { positions, normals, uvs, indices } = face.mesh();
import { readFileSync } from 'node:fs';
import { initSync, Face, buildInfo, enablePanicMessages, meshToGlb } from './wasm/solver/pde_face.js';

initSync({ module: readFileSync(new URL('./wasm/solver/pde_face_bg.wasm', import.meta.url)) });

export { Face, buildInfo, enablePanicMessages, meshToGlb };
