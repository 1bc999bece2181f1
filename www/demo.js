// The minimal demo page: one <pde-face>, an expression box and presets.
// (The full demo is issue 6.) The element is imported after the page has
// chosen its backend from the URL (?backend=webgpu|webgl2).
const face = document.getElementById('face');
const input = document.getElementById('expression');
const status = document.getElementById('status');
const backend = new URLSearchParams(location.search).get('backend');
if (backend) face.setAttribute('backend', backend);
await import('./node_modules/pde-face/pde-face.js');

face.addEventListener('load', (e) => {
  document.getElementById('renderer').textContent = `${e.detail.renderer}${e.detail.adapter ? ` (${e.detail.adapter})` : ''}`;
});
face.addEventListener('error', (e) => {
  status.textContent = `${e.detail.type}: ${e.detail.message}`;
});
face.addEventListener('expression-change', (e) => {
  status.textContent = '';
  if (document.activeElement !== input) input.value = e.detail.expression;
});

input.addEventListener('change', () => {
  try {
    face.setExpression(input.value);
  } catch (e) {
    status.textContent = e.message;
  }
});
for (const button of document.querySelectorAll('[data-spec]')) {
  button.addEventListener('click', () => {
    face.animateTo(button.dataset.spec, { duration: 500, easing: 'ease-in-out' }).catch((e) => {
      status.textContent = e.message;
    });
  });
}
