// Types for <pde-face> in Vue 3 (JSX with `jsxImportSource: "vue"`, and
// templates checked by vue-tsc). Once in a project:
//
//   import type {} from 'pde-face/vue';
//
// Vue sets a custom element's attributes from its props and listens for
// `onLoad`, `onError`, `onExpressionChange` and `onContextRestored` as the
// events `load`, `error`, `expression-change` and `context-restored` (in a
// template: `@load`, `@error`, `@expression-change`, `@context-restored`).
// Tell Vue's compiler the tag is a custom element:
// `compilerOptions.isCustomElement: (tag) => tag === 'pde-face'`.
import type { DefineComponent, HTMLAttributes } from 'vue';
import type { PdeFaceAttributes, PdeFaceEvents } from './pde-face.js';

export interface PdeFaceVueProps extends PdeFaceAttributes {
  onLoad?: (event: PdeFaceEvents['load']) => void;
  onError?: (event: PdeFaceEvents['error']) => void;
  onExpressionChange?: (event: PdeFaceEvents['expression-change']) => void;
  onContextRestored?: (event: PdeFaceEvents['context-restored']) => void;
}

declare module '@vue/runtime-dom' {
  interface IntrinsicElementAttributes {
    'pde-face': Omit<HTMLAttributes, 'onLoad' | 'onError'> & PdeFaceVueProps;
  }
}

declare module 'vue' {
  interface GlobalComponents {
    'pde-face': DefineComponent<PdeFaceVueProps>;
  }
}
