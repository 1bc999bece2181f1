// What an expression string moves, for the demo's pages: read through the
// package's catalogue (`Face.expressionNames()`), never by private imports.

/**
 * The controls an expression string made of names and weights
 * (`name[:weight], …`) moves, from each name's meaning in `names` (name →
 * an entry of `Face.expressionNames()`): control → weight. Null for what
 * these pages cannot read (an unknown name, a FACS letter).
 */
export function controlsOf(names, spec) {
  const controls = new Map();
  for (const part of spec.split(',').map((p) => p.trim()).filter(Boolean)) {
    const [name, weight = '1'] = part.split(':').map((x) => x.trim());
    const entry = names.get(name);
    const w = Number(weight);
    if (!entry || !Number.isFinite(w)) return null;
    for (const [control, cw] of entry.meaning) controls.set(control, (controls.get(control) ?? 0) + w * cw);
  }
  return controls;
}
