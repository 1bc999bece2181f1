// The wasm update benchmark, in a browser: the same loops as tools/bench-wasm.mjs runs in Node,
// and the CPU's share of an expression change as a view uploads it, on each path.
import { loadBackend } from '../../../pkg/pde-face.js';
import { STATE, measure, median } from './bench-loops.js';

/**
 * Median µs of CPU per expression change, each a new state set and uploaded
 * (`View.prepare`: the fit table on the GPU path, the mesh on the CPU path),
 * in batches of 20 timed together (the browser's clock is coarse), each
 * batch's uploads then drawn, untimed, so that none pile up.
 */
async function changeCosts(api) {
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = 256;
  document.body.append(canvas);
  const view = await api.View.create(canvas);
  const face = new api.Face();
  const states = [STATE, 'frown:0.6, au1:0.4, mouth-open:0.3'];
  // A build with no CPU mesher (WebGPU) draws the CPU path from the solver
  // build's mesh, handed over as the element does it: counted in the change.
  let copy = null;
  if (typeof face.adoptMesh === 'function') {
    const { loadSolver } = await import('../../../pkg/solver.js');
    copy = new (await loadSolver()).Face();
  }
  const adopt = (path) => {
    if (path !== 'cpu' || !copy) return;
    copy.setExpression(face.shownExpression);
    face.adoptMesh(copy.positions(), copy.normals());
  };
  const out = {};
  for (const path of ['gpu', 'cpu']) {
    view.setPath(path);
    adopt(path);
    view.draw(face);
    let k = 0;
    const batch = () => {
      const t0 = performance.now();
      for (let i = 0; i < 20; i++) {
        face.setExpression(states[k++ & 1]);
        adopt(path);
        view.prepare(face);
      }
      const us = ((performance.now() - t0) * 1000) / 20;
      view.draw(face);
      return us;
    };
    const warm = performance.now();
    while (performance.now() - warm < 1000) batch();
    out[`${path}_change_us`] = median(Array.from({ length: 25 }, batch));
    out[`${path}_path`] = view.path;
  }
  return out;
}

window.benchResult = (async () => {
  const { backend, api } = await loadBackend(new URLSearchParams(location.search).get('backend') ?? 'auto');
  const result = { variant: backend, ...measure(api.Face), ...(await changeCosts(api)) };
  document.getElementById('out').textContent = JSON.stringify(result, null, 2);
  return result;
})();
