// The loops of the wasm benchmark, shared by Node and the browser: the same
// state as benches/update.rs ("expression re-solve" and "expression blend").
export const STATE = 'smile:0.8, au2-left:0.5, blink:0.3';

export function median(values) {
  const v = [...values].sort((a, b) => a - b);
  return v[v.length >> 1];
}

/**
 * Median µs per call of `f` over `rounds` rounds of `n` calls, after a
 * warm-up of at least a second (as criterion warms up): wasm engines tier
 * hot functions up from a baseline compiler only after a while.
 */
function time(f, n = 100, rounds = 15) {
  const warm = performance.now();
  while (performance.now() - warm < 1000) f();
  const per = [];
  for (let r = 0; r < rounds; r++) {
    const t0 = performance.now();
    for (let k = 0; k < n; k++) f();
    per.push(((performance.now() - t0) * 1000) / n);
  }
  return median(per);
}

/**
 * The loops on a `Face` class: a build without a CPU mesher (the WebGPU
 * widget's) has no re-solve and no mesh to time, and gives the blend alone.
 */
export function measure(Face) {
  // A new face: the model read and the rig made (every control's fit and
  // table), as the element does once per model.
  const loads = Array.from({ length: 7 }, () => {
    const t0 = performance.now();
    new Face().free();
    return performance.now() - t0;
  });
  const load_ms = median(loads);
  const face = new Face();
  face.setExpression(STATE);
  // A change of weights alone: the rig checks the state (includes parsing
  // the string). The fits are blended and the mesh made when something asks.
  const blend_us = time(() => face.setExpression(STATE));
  // A tracker's frame (issue 32: at most 20 µs in Chromium): ARKit's 52
  // weights by name, as setWeights takes them, checked by the rig likewise.
  const arkit = Face.expressionNames().filter((n) => n.source === 'arkit').map((n) => n.name);
  const frame = arkit.map(() => 0.1);
  const weights_us = time(() => face.setWeights(arkit, frame));
  if (typeof face.positions !== 'function') return { load_ms, blend_us, weights_us };
  return {
    load_ms,
    weights_us,
    // Curves → Fourier coefficients → mesh (the solver route).
    resolve_us: time(() => face.solve()),
    blend_us,
    // The same, then the mesh (copied out to JS, as a user reading it would).
    blend_mesh_us: time(() => {
      face.setExpression(STATE);
      face.positions();
    }),
  };
}
