import vue from '@vitejs/plugin-vue';

// Vue compiles <pde-face> as a custom element, not a component to resolve;
// `base: './'` so that the built app works from any folder of any host.
export default {
  base: './',
  plugins: [vue({ template: { compilerOptions: { isCustomElement: (tag) => tag === 'pde-face' } } })],
};
