#!/usr/bin/env node
// A small static server on 127.0.0.1, for the demo (tools/demo.sh) and the
// browser tests. `mounts` maps URL prefixes to folders, longest first.
//
//   node tools/serve.mjs [PORT]      serves the demo (DEMO_MOUNTS): www/ at /,
//                                    the built package pkg/ at
//                                    /node_modules/pde-face/, where a user's
//                                    page would find it, and three.js
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = resolve(fileURLToPath(new URL('..', import.meta.url)));

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
  '.jpg': 'image/jpeg',
  '.png': 'image/png',
  '.css': 'text/css',
  '.svg': 'image/svg+xml',
  '.webp': 'image/webp',
};

/** Serves `mounts` ({ '/prefix/': folder }, or one folder for '/') on 127.0.0.1:`port` (0: any free one). */
export async function serve(mounts = ROOT, { headers = {}, port = 0 } = {}) {
  const table = Object.entries(typeof mounts === 'string' ? { '/': mounts } : mounts)
    .map(([prefix, dir]) => [prefix, resolve(dir)])
    .sort((a, b) => b[0].length - a[0].length);
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    const mount = table.find(([prefix]) => path.startsWith(prefix));
    if (!mount) return void res.writeHead(404).end();
    const [prefix, dir] = mount;
    let file = normalize(join(dir, path.slice(prefix.length)));
    if (!file.startsWith(dir)) return void res.writeHead(403).end();
    try {
      if ((await stat(file)).isDirectory()) file = join(file, 'index.html');
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream', ...headers });
      res.end(body);
    } catch {
      res.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
    }
  });
  await new Promise((ok, fail) => server.once('error', fail).listen(port, '127.0.0.1', ok));
  const url = `http://127.0.0.1:${server.address().port}`;
  // Closing drops the browser's keep-alive connections too, which would
  // otherwise hold close() open while the browser lives on.
  return {
    url,
    close: () =>
      new Promise((ok) => {
        server.close(ok);
        server.closeAllConnections();
      }),
  };
}

/** The demo's folders: www/ at /, the built package and three.js (the performance page's) where a user's page would find them. */
export const DEMO_MOUNTS = {
  '/': join(ROOT, 'www'),
  '/node_modules/pde-face/': join(ROOT, 'pkg'),
  '/node_modules/three/': join(ROOT, 'node_modules', 'three'),
};

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const port = Number(process.argv[2] ?? process.env.PORT ?? 8080);
  const { url } = await serve(DEMO_MOUNTS, { port });
  console.log(`pde-face demo: ${url}/  (Ctrl-C to stop)`);
}
