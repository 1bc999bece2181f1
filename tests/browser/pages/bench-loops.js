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

export function measure(Face) {
  const face = new Face();
  face.setExpression(STATE);
  return {
    // Curves → Fourier coefficients → mesh (the solver route).
    resolve_us: time(() => face.solve()),
    // A change of weights alone: the rig blends precomputed fits (includes
    // parsing the string). The mesh is not made until something asks.
    blend_us: time(() => face.setExpression(STATE)),
    // The same, then the mesh (copied out to JS, as a user reading it would).
    blend_mesh_us: time(() => {
      face.setExpression(STATE);
      face.positions();
    }),
  };
}
