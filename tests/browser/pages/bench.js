// The wasm update benchmark, in a browser: the same loops as tools/bench-wasm.mjs runs in Node.
import { loadBackend } from '../../../pkg/pde-face.js';
import { measure } from './bench-loops.js';

window.benchResult = (async () => {
  const { backend, api } = await loadBackend(new URLSearchParams(location.search).get('backend') ?? 'auto');
  const result = { variant: backend, ...measure(api.Face) };
  document.getElementById('out').textContent = JSON.stringify(result, null, 2);
  return result;
})();
