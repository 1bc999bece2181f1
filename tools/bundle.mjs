// The single-file build: the element, stage.js and every wasm build's JS
// glue (both renderers', and the solver's that toGlb loads) bundled into one
// ES module, for a CDN <script type="module"> (rolldown; tools/build.py runs it
// on the assembled, unminified package).
//
//   node tools/bundle.mjs pkg/pde-face.js pkg/pde-face.bundle.js
//
// It fetches the wasm, the textures and the models beside itself, as the
// package's own entry does, or under globalThis.PDE_FACE_BASE when the page
// sets it (see stage.js's packageFile).
import { rolldown } from 'rolldown';

const [input, output] = process.argv.slice(2);
if (!input || !output) {
  console.error('usage: node tools/bundle.mjs ENTRY.js OUT.js');
  process.exit(2);
}
const bundle = await rolldown({ input, platform: 'browser', logLevel: 'warn' });
await bundle.write({ file: output, format: 'es', inlineDynamicImports: true });
await bundle.close();
