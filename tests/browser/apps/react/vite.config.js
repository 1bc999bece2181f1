import react from '@vitejs/plugin-react';

// `base: './'` so that the built app works from any folder of any host.
export default { base: './', plugins: [react()] };
