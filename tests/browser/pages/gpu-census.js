// An init script for the browser tests: counts the GPU devices and WebGL
// contexts the page asks for, and keeps them (window.gpuCensus), so that a
// test can check how many a page of faces uses, and lose them on purpose;
// and counts the GPU buffers and textures made and not yet destroyed
// (gpuCensus.live()), to find leaks.
(() => {
  const alive = new Map(); // kind -> Set of live objects
  const census = {
    devices: [],
    contexts: [],
    live: () => Object.fromEntries([...alive].map(([kind, set]) => [kind, set.size])),
  };
  window.gpuCensus = census;
  /** Wraps `proto[make]` to add what it returns to `kind`'s live set, and `owner[free]` to take it out. */
  const track = (proto, make, kind, freeProto, free, argIsObject) => {
    if (!proto?.[make]) return;
    alive.set(kind, new Set());
    const original = proto[make];
    proto[make] = function (...args) {
      const made = original.apply(this, args);
      if (made) alive.get(kind).add(made);
      return made;
    };
    const release = freeProto[free];
    freeProto[free] = function (...args) {
      alive.get(kind).delete(argIsObject ? args[0] : this);
      return release.apply(this, args);
    };
  };
  const device = globalThis.GPUDevice?.prototype;
  if (device) {
    track(device, 'createBuffer', 'webgpu buffers', GPUBuffer.prototype, 'destroy', false);
    track(device, 'createTexture', 'webgpu textures', GPUTexture.prototype, 'destroy', false);
  }
  const gl = globalThis.WebGL2RenderingContext?.prototype;
  if (gl) {
    for (const kind of ['Buffer', 'Texture', 'Renderbuffer', 'Framebuffer']) {
      track(gl, `create${kind}`, `webgl ${kind.toLowerCase()}s`, gl, `delete${kind}`, true);
    }
  }
  const adapter = globalThis.GPUAdapter?.prototype;
  if (adapter) {
    const requestDevice = adapter.requestDevice;
    adapter.requestDevice = async function (...args) {
      const device = await requestDevice.apply(this, args);
      census.devices.push(device);
      return device;
    };
  }
  for (const proto of [globalThis.HTMLCanvasElement?.prototype, globalThis.OffscreenCanvas?.prototype]) {
    if (!proto) continue;
    const getContext = proto.getContext;
    proto.getContext = function (type, ...args) {
      const context = getContext.call(this, type, ...args);
      if (context && (type === 'webgl2' || type === 'webgl') && !census.contexts.includes(context)) census.contexts.push(context);
      return context;
    };
  }
})();
