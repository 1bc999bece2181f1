import { useState } from 'react';

// ?backend=webgpu or ?backend=webgl2 picks the renderer (the default: WebGPU where it works).
const backend = new URLSearchParams(location.search).get('backend') ?? undefined;
const EXPRESSIONS = ['smile', 'surprise', 'mouth-open'];

export function App() {
  const [expression, setExpression] = useState('');
  const [status, setStatus] = useState('loading');
  const [shown, setShown] = useState('');
  // React 19 hands an `on` + event-name prop of a custom element to
  // addEventListener under that exact name: `onload`, `onerror` and
  // `onexpression-change`, lowercase. (`onLoad` and `onError` are React's
  // own events, which never reach this element's.)
  return (
    <main>
      <pde-face
        backend={backend}
        expression={expression}
        alt="A face"
        background="#ffffff"
        style={{ display: 'block', width: 300, height: 300 }}
        onload={(e) => setStatus(e.detail.renderer)}
        onerror={(e) => setStatus(`error: ${e.detail.type}: ${e.detail.message}`)}
        onexpression-change={(e) => setShown(e.detail.expression)}
      />
      <p>
        {EXPRESSIONS.map((name) => (
          <button key={name} type="button" onClick={() => setExpression(name)}>
            {name}
          </button>
        ))}
      </p>
      <p>
        Renderer: <output id="status">{status}</output>; expression: <output id="shown">{shown}</output>
      </p>
    </main>
  );
}
