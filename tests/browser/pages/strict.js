// The element on a page served with a strict Content-Security-Policy (see
// robust.test.mjs): every violation the page reports is kept, and hostile
// attribute values are set to see that none is ever treated as HTML.
window.violations = [];
document.addEventListener('securitypolicyviolation', (e) => {
  window.violations.push(`${e.violatedDirective}: ${e.blockedURI || e.sample || '(inline)'}`);
});
await import('../../../pkg/pde-face.js');

const HOSTILE = '<img src=x onerror="window.pwned=1"><script>window.pwned=2</script>';

/** A <pde-face> with `attrs`; resolves to its first load or error event. */
window.place = (attrs) =>
  new Promise((resolve) => {
    const el = document.createElement('pde-face');
    for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v.replaceAll('HOSTILE', HOSTILE));
    el.addEventListener('load', (e) => resolve({ event: 'load', renderer: e.detail.renderer }), { once: true });
    el.addEventListener('error', (e) => resolve({ event: 'error', type: e.detail.type, message: e.detail.message }), { once: true });
    document.body.append(el);
    window.last = el;
  });

/** What the element's shadow tree holds: its elements' tag names and its text. */
window.inside = (el = window.last) => ({
  tags: [...el.shadowRoot.querySelectorAll('*')].map((n) => n.tagName.toLowerCase()),
  text: el.shadowRoot.textContent,
  label: el.getAttribute('aria-label'),
});
