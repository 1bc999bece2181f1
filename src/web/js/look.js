// The element's `look-at` (issue 31): what the eyes follow. "pointer": the
// mouse, pen or touch point anywhere on the page, taken as a point of the
// element's canvas (x and y from -1 at its left and bottom edges to 1 at
// the others, and beyond outside it); "camera": the viewer; absent or empty:
// nothing, the expression's gaze alone. The head never turns with them.
// Under prefers-reduced-motion the eyes hold still, whatever the mode.

const MODES = ['pointer', 'camera'];

export class LookAt {
  #canvas;
  #changed;
  #mode = null;
  #point = [0, 0];
  #reduced = globalThis.matchMedia?.('(prefers-reduced-motion: reduce)') ?? null;
  #listening = false;

  /** Follows for `canvas`; calls `changed()` whenever what the eyes follow moves. */
  constructor(canvas, changed) {
    this.#canvas = canvas;
    this.#changed = changed;
  }

  /**
   * Sets the mode from the attribute's value. An unknown value is thrown as
   * an Error that names it, and the mode stays as it was.
   */
  set(value) {
    const mode = value === null || value === '' ? null : value;
    if (mode !== null && !MODES.includes(mode)) {
      throw new Error(`look-at ${JSON.stringify(value)} is not "pointer", "camera" or empty`);
    }
    this.#mode = mode;
  }

  /** The arguments of `View.setLookAt` now. */
  args() {
    if (this.#mode === null || this.#reduced?.matches) return ['none', 0, 0];
    if (this.#mode === 'camera') return ['camera', 0, 0];
    return ['pointer', ...this.#point];
  }

  /** Listens while the element is on the page (only the pointer's mode moves on its own). */
  start() {
    if (this.#listening) return;
    this.#listening = true;
    globalThis.addEventListener?.('pointermove', this.#moved, { passive: true });
    globalThis.addEventListener?.('pointerdown', this.#moved, { passive: true });
    this.#reduced?.addEventListener('change', this.#changed);
  }

  /** Lets go of every listener (the element left the page). */
  stop() {
    if (!this.#listening) return;
    this.#listening = false;
    globalThis.removeEventListener?.('pointermove', this.#moved);
    globalThis.removeEventListener?.('pointerdown', this.#moved);
    this.#reduced?.removeEventListener('change', this.#changed);
  }

  #moved = (e) => {
    if (this.#mode !== 'pointer') return;
    const r = this.#canvas.getBoundingClientRect();
    if (!(r.width > 0 && r.height > 0)) return;
    this.#point = [((e.clientX - r.left) / r.width) * 2 - 1, 1 - ((e.clientY - r.top) / r.height) * 2];
    if (!this.#reduced?.matches) this.#changed();
  };
}
