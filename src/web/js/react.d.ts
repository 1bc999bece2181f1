// JSX for <pde-face> in React 19 (with @types/react 19). Once in a project:
//
//   import type {} from 'pde-face/react';
//
// React 19 sets a custom element's attributes from its props and, for a
// prop `on` + an event's name, adds that event's listener to the element:
// the element's events are `onload`, `onerror`, `onexpression-change` and
// `oncontext-restored`, lowercase (React keeps `onLoad` and `onError` for
// its own events, which this element's do not reach).
import type { DetailedHTMLProps, HTMLAttributes } from 'react';
import type { PdeFaceAttributes, PdeFaceElement, PdeFaceEvents } from './pde-face.js';

export interface PdeFaceReactProps extends PdeFaceAttributes {
  onload?: (event: PdeFaceEvents['load']) => void;
  onerror?: (event: PdeFaceEvents['error']) => void;
  'onexpression-change'?: (event: PdeFaceEvents['expression-change']) => void;
  'oncontext-restored'?: (event: PdeFaceEvents['context-restored']) => void;
}

declare module 'react' {
  namespace JSX {
    interface IntrinsicElements {
      'pde-face': DetailedHTMLProps<HTMLAttributes<PdeFaceElement>, PdeFaceElement> & PdeFaceReactProps;
    }
  }
}
