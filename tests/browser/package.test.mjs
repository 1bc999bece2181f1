// The npm package as a user gets it: `npm pack` of pkg/, installed from the
// tarball into fresh folders with no network and no postinstall, then used
// from Node (the solver-only API), from a plain static page, from a Vite
// app (`vite build`, served as built), and from the React and Vue example
// apps of tests/browser/apps/.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { cpSync, mkdtempSync, readFileSync, readdirSync, rmSync, symlinkSync, writeFileSync, mkdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createRequire } from 'node:module';
import ts from 'typescript';
import { ARTIFACTS, ROOT, browser, declared, faceLoaded, serve } from './harness.mjs';

// The Khronos glTF validator (npm gltf-validator, its official JS build).
const validator = createRequire(import.meta.url)('gltf-validator');

const work = mkdtempSync(join(tmpdir(), 'pde-face-package-'));
let tarball, chrome;
const sh = (cmd, args, cwd) => execFileSync(cmd, args, { cwd, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });

/** A fresh folder with the tarball installed (offline: the package has no dependencies). */
function install(name, extra = {}) {
  const dir = join(work, name);
  mkdirSync(dir, { recursive: true });
  writeFileSync(join(dir, 'package.json'), JSON.stringify({ name, private: true, type: 'module', ...extra }));
  sh('npm', ['install', '--offline', '--no-audit', '--no-fund', '--ignore-scripts=false', tarball], dir);
  return dir;
}

before(async () => {
  const out = sh('npm', ['pack', '--json', '--pack-destination', work], join(ROOT, 'pkg'));
  tarball = join(work, JSON.parse(out)[0].filename);
  chrome = await browser();
});
after(async () => {
  await chrome?.close();
  rmSync(work, { recursive: true, force: true });
});

test('the tarball holds the element, the three wasm variants, the textures and the types', () => {
  const files = JSON.parse(sh('npm', ['pack', '--dry-run', '--json'], join(ROOT, 'pkg')))[0].files.map((f) => f.path);
  for (const f of ['pde-face.js', 'pde-face.d.ts', 'node.js', 'solver.js', 'assets/james.jpg',
    'wasm/webgpu/pde_face_bg.wasm', 'wasm/webgl2/pde_face_bg.wasm', 'wasm/solver/pde_face_bg.wasm']) {
    assert.ok(files.includes(f), `${f} is in the tarball (it has ${files.join(', ')})`);
  }
  assert.ok(!files.some((f) => f.startsWith('sizes')), 'build reports stay out of the tarball');
  // The scripts are minified; each one's source map, with the code as written, comes with it.
  for (const f of files.filter((f) => f.endsWith('.js'))) {
    assert.ok(files.includes(`${f}.map`), `${f}.map is in the tarball beside ${f}`);
    const map = JSON.parse(readFileSync(join(ROOT, 'pkg', `${f}.map`), 'utf8'));
    assert.ok(map.sourcesContent?.[0]?.length > readFileSync(join(ROOT, 'pkg', f), 'utf8').length,
      `${f}.map holds the unminified source`);
  }
});

test('the tarball carries what package.json lists: its README, LICENSE, FORMAT.md and the faces\' NOTICE files', () => {
  // The tarball itself, unpacked as npm would, not `npm pack --dry-run`'s plan.
  const entries = sh('tar', ['-tzf', tarball], work).split('\n').filter(Boolean).map((e) => e.replace(/^package\//, ''));
  const meta = JSON.parse(readFileSync(join(ROOT, 'pkg', 'package.json'), 'utf8'));
  for (const listed of meta.files) {
    const found = listed.endsWith('/') ? entries.some((e) => e.startsWith(listed)) : entries.includes(listed);
    assert.ok(found, `${listed}, listed in package.json's files, is in the tarball (it has ${entries.join(', ')})`);
  }
  for (const f of ['README.md', 'LICENSE', 'FORMAT.md', 'assets/james.NOTICE', 'assets/mediapipe-canonical.NOTICE']) {
    assert.ok(entries.includes(f), `${f} is in the tarball`);
  }
  const readme = readFileSync(join(ROOT, 'pkg', 'README.md'), 'utf8');
  for (const heading of ['# pde-face', '## On a web page: `<pde-face>`', '## Expressions', '## Sizes', '## License']) {
    assert.ok(readme.split('\n').includes(heading), `the package's README has "${heading}"`);
  }
  for (const text of ['npm install pde-face', 'Events: `load`', "import { Face } from 'pde-face'", 'Content-Security-Policy',
    'assets/james.NOTICE', '`FORMAT.md`']) {
    assert.ok(readme.includes(text), `the package's README says ${text}`);
  }
  assert.ok(!readme.includes('tools/build.py') && !readme.includes('pdeface mesh'), 'and nothing of how the repository builds it');
  assert.match(readFileSync(join(ROOT, 'pkg', 'assets', 'james.NOTICE'), 'utf8'), /Imperial College London/);
  assert.match(readFileSync(join(ROOT, 'pkg', 'assets', 'mediapipe-canonical.NOTICE'), 'utf8'), /Apache License/);
});

test('Node: import "pde-face" gives the solver: a mesh as typed arrays, OBJ, glTF, clear errors', async (t) => {
  const dir = install('node-app');
  writeFileSync(join(dir, 'main.js'), `
    import { copyFileSync, readFileSync, writeFileSync } from 'node:fs';
    import { Face, buildInfo, meshToGlb } from 'pde-face';
    const face = new Face();
    face.setExpression('smile:0.8, blink');
    const { positions, normals, uvs, indices } = face.mesh();
    let error = '';
    try { face.setExpression('smiel'); } catch (e) { error = e.message; }
    console.log(JSON.stringify({
      info: buildInfo(), name: face.name, expression: face.expression, vertices: face.vertexCount,
      lengths: [positions.length, normals.length, uvs.length, indices.length],
      kinds: [positions.constructor.name, indices.constructor.name],
      obj: face.toObj(true).split('\\n').filter((l) => l.startsWith('v ')).length, error,
      objects: face.toObj().split('\\n').filter((l) => l.startsWith('o ')).map((l) => l.slice(2)),
      materials: face.toMtl().split('\\n').filter((l) => l.startsWith('newmtl ')).map((l) => l.slice(7)),
      // OBJ with its material and texture, written as the README says.
      mtl: (() => {
        writeFileSync('face.obj', face.toObj());
        writeFileSync('face.mtl', face.toMtl());
        copyFileSync('node_modules/pde-face/assets/james.jpg', 'james.jpg');
        return face.toMtl();
      })(),
      mtlNone: face.toMtl(''), mtlOwn: face.toMtl('skin.png'),
      mtlError: (() => { try { face.toMtl('a.jpg\\nmap_Bump x.png'); } catch (e) { return e.message; } })(),
      au12: Face.actionUnits().find((u) => u.number === 12),
      au30: Face.actionUnits().find((u) => u.number === 30),
      happiness: Face.expressionNames().find((n) => n.name === 'happiness'),
      letters: [0, 0.2, 0.6, 1].map((x) => Face.facsLetter(x)),
      glb: [...face.toGlb().subarray(0, 4)].map((b) => String.fromCharCode(b)).join(''),
      glbOf: meshToGlb(positions, normals, uvs, indices, face.name).join() === face.toGlb(undefined, undefined, true).join(),
      glbParts: face.toGlb().length > face.toGlb(undefined, undefined, true).length,
      // For the Khronos glTF validator, below: plain and textured.
      glbFiles: (() => {
        writeFileSync('plain.glb', face.toGlb());
        writeFileSync('textured.glb', face.toGlb(readFileSync('node_modules/pde-face/assets/james.jpg'), 'image/jpeg'));
        return true;
      })(),
      // Issue 31: each patch's knots are an option; the default is centripetal.
      knots: (() => {
        const before = [face.knots, face.mesh().positions[3 * 1000 + 1]];
        face.setParameters(3, 0.5, 31, 41, 6, 'c2', 'shared');
        const shared = [face.knots, face.mesh().positions[3 * 1000 + 1]];
        face.setParameters(3, 0.5, 31, 41);
        return { before, shared, after: [face.knots, face.mesh().positions[3 * 1000 + 1]] };
      })(),
      glbError: (() => { try { meshToGlb(positions, normals, uvs.subarray(2), indices, 'x'); } catch (e) { return e.message; } })(),
      // Issue 17: refused, each with a message naming what was wrong, fast,
      // and the same face still works after each.
      refused: [
        () => face.setParameters(3, 1, 4294967298, 41),
        () => face.setParameters(3, 1, 31.5, 41),
        () => face.setParameters(3, 1, 4097, 4097),
        () => face.setParameters(NaN, 1, 31, 41),
        () => face.setParameters(3, 1, 31, 41, 6.5),
        () => face.setParameters(3, 1, 31, 41, 6, 'c2', 'even'),
        () => face.setOrder(-4),
        () => face.setExpression('a'.repeat(1 << 20)),
        () => face.setExpression('smile:' + '9'.repeat(4000)),
        () => Face.fromJson(' '.repeat(200 << 20)),
        () => face.setExpression(42),
        () => Face.fromJson({}),
      ].map((call) => {
        const t0 = performance.now();
        let message = null;
        try { call(); } catch (e) { message = e.message; }
        const ms = performance.now() - t0;
        face.setExpression('smile:0.5');
        return { message, ms, works: face.expression === 'smile:0.5' && face.mesh().positions.length === 3 * face.vertexCount, grid: [face.nu, face.nv] };
      }),
    }));`);
  const r = JSON.parse(sh('node', ['main.js'], dir));
  assert.match(r.info, /solver$/);
  assert.equal(r.name, 'james');
  assert.equal(r.expression, 'smile:0.8, blink');
  assert.deepEqual(r.lengths, [3 * r.vertices, 3 * r.vertices, 2 * r.vertices, r.lengths[3]]);
  assert.ok(r.lengths[3] > 0 && r.lengths[3] % 3 === 0);
  assert.deepEqual(r.kinds, ['Float32Array', 'Uint32Array']);
  assert.equal(r.obj, r.vertices, 'the surface alone');
  // Issue 31: the eyes and the mouth's interior, each in its material.
  assert.equal(r.objects[0], 'skin');
  assert.ok(['right sclera', 'left pupil', 'upper teeth', 'tongue', 'mouth'].every((p) => r.objects.includes(p)), String(r.objects));
  assert.deepEqual(r.materials, ['face', 'sclera', 'iris', 'pupil', 'teeth', 'gums', 'tongue', 'mouth']);
  assert.ok(r.glbParts, 'the glTF holds the parts too');
  // The Khronos glTF validator finds nothing wrong with either.
  for (const file of ['plain.glb', 'textured.glb']) {
    const report = await validator.validateBytes(new Uint8Array(readFileSync(join(dir, file))));
    const found = report.issues.messages.map((m) => `${m.code} ${m.pointer}: ${m.message}`);
    assert.equal(report.issues.numErrors + report.issues.numWarnings, 0, `${file}: ${found.join('; ')}`);
  }
  assert.match(r.error, /smiel/);
  // The OBJ's mtllib and the material's map_Kd name files that are there.
  const line = (file, key) => readFileSync(join(dir, file), 'utf8').split('\n').find((l) => l.startsWith(`${key} `))?.slice(key.length + 1);
  assert.equal(line('face.obj', 'mtllib'), 'face.mtl');
  assert.equal(line('face.obj', 'usemtl'), 'face');
  assert.equal(line('face.mtl', 'newmtl'), 'face');
  assert.equal(line('face.mtl', 'map_Kd'), 'james.jpg');
  assert.ok(readdirSync(dir).includes('james.jpg'), 'the texture the material names is beside it');
  assert.ok(!r.mtlNone.includes('map_Kd') && r.mtlNone.includes('newmtl face'), r.mtlNone);
  assert.match(r.mtlOwn, /^map_Kd skin\.png$/m);
  assert.match(r.mtlError ?? 'accepted', /control character/);
  // The catalogue, for user interfaces.
  assert.deepEqual(r.au12, { number: 12, name: 'lip corner puller', sides: 'each', both: 'au12', left: 'au12-left', right: 'au12-right' });
  assert.equal(r.au30.sides, 'towards');
  assert.equal(r.au30.both, null);
  assert.deepEqual(r.happiness.source, 'emfacs');
  assert.ok(r.happiness.meaning.some(([c, w]) => c.startsWith('au12') && w === 1), JSON.stringify(r.happiness));
  assert.deepEqual(r.letters, [null, 'A', 'C', 'E']);
  // glTF: from the face, or from its arrays; bad arrays are refused.
  assert.equal(r.glb, 'glTF');
  assert.ok(r.glbOf, 'meshToGlb of the face\'s arrays is its surface-only toGlb');
  assert.match(r.glbError, /texture coordinates/);
  assert.equal(r.knots.before[0], 'centripetal');
  assert.equal(r.knots.shared[0], 'shared');
  assert.notEqual(r.knots.shared[1], r.knots.before[1], 'shared knots move the mesh');
  assert.deepEqual(r.knots.after, r.knots.before, 'back to the default');
  const wanted = [/nu must be a whole number/, /nu must be a whole number/, /at most 262144 points per patch/, /modes must be a whole number/, /order must be a whole number/, /"even" is not a placement of the knots/, /order must be a whole number/, /1048576 characters long/, /intensity of smile/, /at most 1048576 bytes/, /must be a string/, /must be given as a string/];
  r.refused.forEach((o, k) => {
    assert.match(o.message ?? 'accepted', wanted[k], `refused call ${k}`);
    assert.ok(o.message.length < 300, `refused call ${k}: a ${o.message.length}-character message`);
    assert.ok(o.works, `after refused call ${k} the same face still works`);
    assert.deepEqual(o.grid, [31, 41], `refused call ${k} changed nothing`);
  });
  // A generous ceiling, not a benchmark (a busy machine must not fail it):
  // the megabyte expression took 10.6 s, and is now well under a
  // millisecond (its length is read before it is copied); the times are
  // printed for the record.
  t.diagnostic(`refused calls took ${JSON.stringify(r.refused.map((o) => +o.ms.toFixed(1)))} ms`);
  assert.ok(r.refused.every((o) => o.ms < 5000), JSON.stringify(r.refused.map((o) => o.ms)));
});

test('the browser entry imports where there is no DOM (Node, a worker, an edge runtime) and defines nothing', () => {
  const dir = install('no-dom-app');
  // What an importer sees: the module's exports, and whether it touched customElements.
  const probe = `
    const m = await import(${JSON.stringify('./node_modules/pde-face/pde-face.js')});
    return { exports: Object.keys(m).sort(), element: typeof m.PdeFaceElement,
      customElements: typeof globalThis.customElements, htmlElement: typeof globalThis.HTMLElement };`;
  writeFileSync(join(dir, 'node.mjs'), `console.log(JSON.stringify(await (async () => { ${probe} })()));`);
  // A worker-like global: self and a WorkerGlobalScope, fetch and navigator, no DOM.
  writeFileSync(join(dir, 'worker-body.mjs'), `
    import { parentPort } from 'node:worker_threads';
    globalThis.self = globalThis;
    globalThis.WorkerGlobalScope = class WorkerGlobalScope {};
    (async () => { ${probe} })().then((r) => parentPort.postMessage({ ok: true, r, self: typeof self, fetch: typeof fetch }),
      (e) => parentPort.postMessage({ ok: false, error: String(e) }));`);
  writeFileSync(join(dir, 'worker.mjs'), `
    import { Worker } from 'node:worker_threads';
    const worker = new Worker(new URL('./worker-body.mjs', import.meta.url));
    worker.once('message', (m) => { console.log(JSON.stringify(m)); worker.terminate(); });
    worker.once('error', (e) => console.log(JSON.stringify({ ok: false, error: String(e) })));`);
  const node = JSON.parse(sh('node', ['node.mjs'], dir));
  assert.deepEqual(node, { exports: ['PdeFaceElement', 'loadBackend'], element: 'function', customElements: 'undefined', htmlElement: 'undefined' });
  const worker = JSON.parse(sh('node', ['worker.mjs'], dir));
  assert.ok(worker.ok, `the import in a worker-like global threw: ${worker.error}`);
  assert.deepEqual(worker.r, node, 'the same in a worker-like global');
  assert.deepEqual([worker.self, worker.fetch], ['object', 'function'], 'that global had self and fetch');
});

test('the hand-written declarations name every method of every wasm build, and none they lack', () => {
  const ours = { ...declared(join(ROOT, 'pkg', 'types.d.ts')), ...declared(join(ROOT, 'pkg', 'pde-face.d.ts')) };
  const builds = ['solver', 'webgpu', 'webgl2'].map((v) => [v, declared(join(ROOT, 'pkg', 'wasm', v, 'pde_face.d.ts'))]);
  const machinery = new Set(['free', '[Symbol.dispose]']);
  // The declared class that describes a build's class: the WebGPU build's
  // Face, with no CPU mesher, is WidgetFace (the others' are Face, which
  // extends it).
  const describing = (build, cls) => (build === 'webgpu' && cls === 'Face' ? 'WidgetFace' : cls);
  const described = (build, cls) => Object.entries(builds.find(([b]) => b === build)[1]).find(([c]) => describing(build, c) === cls)?.[1];
  for (const [build, classes] of builds) {
    for (const [cls, members] of Object.entries(classes)) {
      const ourCls = describing(build, cls);
      assert.ok(ours[ourCls], `pde-face.d.ts declares the class ${ourCls} of the ${build} build`);
      const missing = [...members.keys()].filter((m) => !machinery.has(m) && !ours[ourCls].has(m));
      assert.deepEqual(missing, [], `pde-face.d.ts declares every member of ${build}'s ${cls} (as ${ourCls})`);
    }
  }
  for (const [cls, members] of Object.entries(ours)) {
    if (cls === 'PdeFaceElement') continue;
    for (const [m, { optional }] of members) {
      const having = builds.filter(([b]) => described(b, cls)?.has(m)).map(([b]) => b);
      const offering = builds.filter(([b]) => described(b, cls)).map(([b]) => b);
      // (A base's optional member may be in the builds of the other class only: WidgetFace.adoptMesh.)
      const wasmCls = cls === 'WidgetFace' ? 'Face' : cls;
      assert.ok(builds.some(([, classes]) => classes[wasmCls]?.has(m)), `${cls}.${m} is in some build`);
      if (!optional) assert.deepEqual(having, offering, `${cls}.${m}, not optional, is in every build with ${cls}`);
    }
  }
});

/** The names a .d.ts exports as values (not `export type`), through TypeScript's checker. */
function valueExports(file) {
  const program = ts.createProgram([file], { noEmit: true, target: ts.ScriptTarget.ES2022, module: ts.ModuleKind.ESNext,
    moduleResolution: ts.ModuleResolutionKind.Bundler, lib: ['lib.es2022.d.ts', 'lib.dom.d.ts'], strict: true });
  const checker = program.getTypeChecker();
  const module = checker.getSymbolAtLocation(program.getSourceFile(file));
  const typeOnly = (s) => s.declarations?.some((d) => d.isTypeOnly || d.parent?.parent?.isTypeOnly);
  const resolved = (s) => (s.flags & ts.SymbolFlags.Alias ? checker.getAliasedSymbol(s) : s);
  return checker.getExportsOfModule(module).filter((s) => !typeOnly(s) && resolved(s).flags & ts.SymbolFlags.Value)
    .map((s) => s.name).sort();
}

test('each entry point\'s declarations export as values exactly what its module exports', async () => {
  const meta = JSON.parse(readFileSync(join(ROOT, 'pkg', 'package.json'), 'utf8'));
  // Every condition's types beside the module it describes.
  const typesOnly = [];
  const pairs = [];
  const walk = (entry, where) => {
    if (typeof entry === 'string') return;
    if (entry.types && entry.default) pairs.push([where, entry.types, entry.default]);
    // Types only (the frameworks' JSX): nothing to import at run time, nor declared as a value.
    if (entry.types && !entry.default && Object.keys(entry).length === 1) {
      assert.deepEqual(valueExports(join(ROOT, 'pkg', entry.types)), [], `${where}: ${entry.types} declares no values`);
      typesOnly.push(where);
    }
    for (const [k, v] of Object.entries(entry)) if (k !== 'types' && k !== 'default') walk(v, `${where} ${k}`);
  };
  for (const [path, entry] of Object.entries(meta.exports)) walk(entry, path);
  assert.deepEqual(pairs.map(([w]) => w).sort(), ['.', '. node', './node', './solver', './solver node'], JSON.stringify(pairs));
  assert.deepEqual(typesOnly.sort(), ['./react', './vue']);
  for (const [where, types, module] of pairs) {
    const declaredValues = valueExports(join(ROOT, 'pkg', types));
    const actual = Object.keys(await import(join(ROOT, 'pkg', module))).sort();
    assert.deepEqual(declaredValues, actual, `${where}: ${types} declares as values what ${module} exports`);
  }
});

test('TypeScript: the declarations type-check, strictly, a page and a Node program using the installed package', () => {
  const dir = install('ts-app');
  // A page, compiled as a bundler resolves it; and Node, as Node resolves it.
  writeFileSync(join(dir, 'page.ts'), `
    import 'pde-face';
    import { loadBackend, type WidgetFace, type PdeFaceErrorDetail } from 'pde-face';
    const el = document.createElement('pde-face');
    el.expression = 'smile:0.6';
    el.cameraControls = true;
    el.loading = 'lazy';
    el.addEventListener('error', (e) => { const d: PdeFaceErrorDetail = e.detail; console.log(d.type, d.message); });
    el.addEventListener('load', (e) => console.log(e.detail.renderer, e.detail.adapter));
    el.addEventListener('context-restored', (e) => console.log(e.detail.ms.toFixed(0)));
    export async function use(): Promise<number> {
      await el.animateTo('frown', { duration: 300, easing: 'ease-in-out' });
      const png: Blob = await el.toBlob('image/png');
      const face: WidgetFace | null = el.face;
      const obj: string = await el.toObj();
      const { positions } = await el.mesh();
      // @ts-expect-error: the widget's face has no CPU mesh of its own (el.mesh() asks the solver build)
      face?.positions();
      const { api, backend } = await loadBackend('auto');
      const gpu = await api.Gpu.open();
      const view = api.View.on(gpu, document.createElement('canvas'));
      view.draw(face ?? new api.Face());
      const found = document.querySelector('pde-face');
      return png.size + obj.length + positions.length + (found?.frameTime ?? 0) + (backend === 'webgpu' ? 1 : 2);
    }
    // @ts-expect-error: a duration is a number of milliseconds
    el.animateTo('smile', { duration: 'slow' });
    // @ts-expect-error: the renderer is read-only
    el.renderer = 'webgl2';
    // @ts-expect-error: no such error type
    const wrong: PdeFaceErrorDetail = { type: 'gpu-exploded', message: '' };
    // The browser entry has no Face to construct: it is a type there (reach the class through loadBackend).
    import { Face as OnlyAType } from 'pde-face';
    // @ts-expect-error: 'OnlyAType' cannot be used as a value
    new OnlyAType();
    import { loadSolver, type Face as SolverFace } from 'pde-face/solver';
    export async function solve(): Promise<SolverFace> {
      const { Face: Made, enablePanicMessages } = await loadSolver();
      enablePanicMessages();
      return new Made();
    }
  `);
  writeFileSync(join(dir, 'node.mts'), `
    import { Face, meshToGlb } from 'pde-face';
    const face = new Face();
    face.setExpression('smile:0.8, blink');
    const { positions, normals, uvs, indices } = face.mesh();
    const glb: Uint8Array = meshToGlb(positions, normals, uvs, indices, face.name);
    const letter: string | null = Face.facsLetter(0.6);
    console.log(glb.length, letter, Face.actionUnits()[0].sides, face.toObj().length);
    // @ts-expect-error: a mesh's positions are a Float32Array
    const wrong: number[] = face.positions();
    // @ts-expect-error: Node's entry has no loadSolver (the solver is ready on import)
    import { loadSolver } from 'pde-face';
    // @ts-expect-error: nor the element
    import { PdeFaceElement } from 'pde-face';
  `);
  const strict = ['--noEmit', '--strict', '--skipLibCheck', 'false', '--target', 'es2022'];
  const tsc = (...args) => {
    try {
      sh(join(ROOT, 'node_modules', '.bin', 'tsc'), [...strict, ...args], dir);
    } catch (e) {
      assert.fail(`tsc ${args.at(-1)}:\n${e.stdout}${e.stderr}`);
    }
  };
  tsc('--module', 'esnext', '--moduleResolution', 'bundler', '--lib', 'es2022,dom,dom.iterable', 'page.ts');
  tsc('--module', 'nodenext', '--moduleResolution', 'nodenext', '--lib', 'es2022,dom', 'node.mts');
});

test('TypeScript: JSX for <pde-face> in React 19 and in Vue 3, attributes and events typed', () => {
  const dir = install('jsx-app');
  // React's and Vue's types from the workspace (npm ci put them there), as an app would have them.
  for (const name of ['@types', 'csstype', 'vue', '@vue', '@babel', 'entities', 'estree-walker', 'magic-string', 'source-map-js', 'postcss', 'nanoid', 'picocolors']) {
    symlinkSync(join(ROOT, 'node_modules', name), join(dir, 'node_modules', name));
  }
  writeFileSync(join(dir, 'react-app.tsx'), `
    import type {} from 'pde-face/react';
    import { useState } from 'react';
    export function App() {
      const [expression] = useState('smile:0.6');
      return (
        <pde-face expression={expression} camera-controls loading="lazy" order="4" alt="A face"
          onload={(e) => console.log(e.detail.renderer, e.detail.adapter)}
          onerror={(e) => console.log(e.detail.type, e.detail.message)}
          onexpression-change={(e) => console.log(e.detail.expression)}
          style={{ width: 320, height: 320 }} />
      );
    }
    // @ts-expect-error: camera-controls is there or not, not a string
    export const A = () => <pde-face camera-controls="yes" />;
    // @ts-expect-error: no such backend
    export const B = () => <pde-face backend="opengl" />;
    // @ts-expect-error: an error's detail has no renderer
    export const C = () => <pde-face onerror={(e) => e.detail.renderer} />;
  `);
  writeFileSync(join(dir, 'vue-app.tsx'), `
    import type {} from 'pde-face/vue';
    import { defineComponent, ref } from 'vue';
    export const App = defineComponent(() => {
      const expression = ref('smile:0.6');
      return () => (
        <pde-face expression={expression.value} camera-controls animate overlay="curves"
          onLoad={(e) => console.log(e.detail.renderer)}
          onExpressionChange={(e) => console.log(e.detail.expression)} />
      );
    });
    // @ts-expect-error: camera-controls is there or not, not a string
    export const A = () => <pde-face camera-controls="yes" />;
    // @ts-expect-error: no such loading
    export const B = () => <pde-face loading="later" />;
  `);
  const strict = ['--noEmit', '--strict', '--skipLibCheck', 'false', '--target', 'es2022', '--module', 'esnext',
    '--moduleResolution', 'bundler', '--lib', 'es2022,dom,dom.iterable', '--jsx', 'react-jsx'];
  for (const [file, extra] of [['react-app.tsx', []], ['vue-app.tsx', ['--jsxImportSource', 'vue']]]) {
    try {
      sh(join(ROOT, 'node_modules', '.bin', 'tsc'), [...strict, ...extra, file], dir);
    } catch (e) {
      assert.fail(`tsc ${file}:\n${e.stdout}${e.stderr}`);
    }
  }
});

/** Serves `dir`, opens its index.html and waits for the page's <pde-face>; returns the event and console problems. */
async function seeFace(dir, name) {
  const server = await serve(dir);
  try {
    return await openFace(`${server.url}/index.html`, name);
  } finally {
    await server.close();
  }
}

async function openFace(url, name) {
  const page = await chrome.page();
  await page.goto(url);
  const result = await page.evaluate(
    () =>
      new Promise((resolve) => {
        const el = document.querySelector('pde-face');
        if (el.loaded) resolve({ event: 'load', renderer: el.renderer });
        el.addEventListener('load', (e) => resolve({ event: 'load', renderer: e.detail.renderer }));
        el.addEventListener('error', (e) => resolve({ event: 'error', ...e.detail, error: undefined }));
        setTimeout(() => resolve({ event: 'timeout' }), 120_000); // a ceiling, not a measure
      }),
  );
  mkdirSync(ARTIFACTS, { recursive: true });
  const shot = join(ARTIFACTS, `package-${name}.png`);
  await page.locator('pde-face').screenshot({ path: shot });
  const problems = page.problems;
  await page.close();
  return { result, shot, problems };
}

const PAGE = (script) => `<!doctype html><html lang="en"><meta charset="utf-8"><title>pde-face</title><link rel="icon" href="data:,">
<body style="margin:0;background:#fff"><pde-face alt="A face" camera-controls style="width:300px;height:300px" background="#ffffff"></pde-face>
${script}</body></html>`;

test('a plain static page: <script type="module" src="node_modules/pde-face/pde-face.js">', async () => {
  const dir = install('static-app');
  writeFileSync(join(dir, 'index.html'), PAGE('<script type="module" src="node_modules/pde-face/pde-face.js"></script>'));
  const { result, problems } = await seeFace(dir, 'static');
  assert.equal(result.event, 'load', JSON.stringify(result));
  assert.deepEqual(problems, []);
});

test('the single-file build loads a face on a page of its own, beside the package or apart from it', async () => {
  const dir = install('cdn-app');
  const pkg = join(dir, 'node_modules', 'pde-face');
  // A CDN that serves modules from one place and the package's other files
  // from another: the page names the package's folder in PDE_FACE_BASE.
  mkdirSync(join(dir, 'modules'));
  writeFileSync(join(dir, 'modules', 'pde-face.bundle.js'), readFileSync(join(pkg, 'pde-face.bundle.js')));
  const apart = `<script>globalThis.PDE_FACE_BASE = '/node_modules/pde-face/';</script>
<script type="module" src="/modules/pde-face.bundle.js"></script>`;
  // And as jsDelivr or unpkg serve a package: the file beside the rest.
  const beside = '<script type="module" src="node_modules/pde-face/pde-face.bundle.js"></script>';
  const cases = [['apart', 'webgpu'], ['apart', 'webgl2'], ['beside', 'webgl2']];
  for (const [page, backend] of cases) {
    const html = PAGE(page === 'apart' ? apart : beside).replace('<pde-face ', `<pde-face backend="${backend}" `);
    writeFileSync(join(dir, `${page}-${backend}.html`), html);
  }
  const server = await serve(dir);
  try {
    for (const [page, backend] of cases) {
      const p = await chrome.page();
      const scripts = [];
      p.on('request', (r) => r.resourceType() === 'script' && scripts.push(new URL(r.url()).pathname));
      await p.goto(`${server.url}/${page}-${backend}.html`);
      const result = await faceLoaded(p);
      assert.equal(result.renderer, backend, `${page} on ${backend}: ${JSON.stringify(result)}`);
      await p.waitForFunction(() => document.querySelector('pde-face').frames > 0);
      const bundle = page === 'apart' ? '/modules/pde-face.bundle.js' : '/node_modules/pde-face/pde-face.bundle.js';
      assert.deepEqual(scripts, [bundle], `${page}: the one script is the single file (it loaded ${scripts.join(', ')})`);
      assert.deepEqual(p.problems, [], `${page} on ${backend}`);
      await p.close();
    }
  } finally {
    await server.close();
  }
});

test('a Vite app: import "pde-face", vite build, served as built', async () => {
  const dir = install('vite-app');
  writeFileSync(join(dir, 'index.html'), PAGE('<script type="module" src="./main.js"></script>'));
  writeFileSync(join(dir, 'main.js'), "import 'pde-face';\n");
  sh(join(ROOT, 'node_modules', '.bin', 'vite'), ['build', '--logLevel', 'warn'], dir);
  const assets = readdirSync(join(dir, 'dist', 'assets'));
  assert.ok(assets.some((f) => f.endsWith('.wasm')), `vite copied the wasm (dist/assets: ${assets.join(', ')})`);
  const { result, problems } = await seeFace(join(dir, 'dist'), 'vite');
  assert.equal(result.event, 'load', JSON.stringify(result));
  assert.deepEqual(problems, []);
});

/**
 * The example app tests/browser/apps/NAME, as its user has it: copied into
 * a fresh folder with the tarball installed, its framework and Vite plugin
 * linked from the workspace (npm ci put them there; the test runs offline),
 * and built with `vite build`. Returns the built folder.
 */
function buildApp(name, framework) {
  const dir = install(`${name}-app`);
  cpSync(join(ROOT, 'tests', 'browser', 'apps', name), dir, { recursive: true });
  for (const p of [...framework, '@vitejs']) symlinkSync(join(ROOT, 'node_modules', p), join(dir, 'node_modules', p));
  sh(join(ROOT, 'node_modules', '.bin', 'vite'), ['build', '--logLevel', 'warn'], dir);
  return join(dir, 'dist');
}

/**
 * The checks of a framework's example app on each backend: the face
 * loads, and the element's load event reaches the framework's handler (the
 * app shows the renderer it was given); a click on the app's "smile"
 * button, through the framework's state, sets the element's `expression`,
 * its expression-change event reaches the framework's handler, and the
 * face drawn after it differs from the one before it.
 */
async function frameworkApp(t, name, dist) {
  const server = await serve(dist);
  try {
    for (const backend of ['webgpu', 'webgl2']) {
      await t.test(backend, async (t) => {
        const page = await chrome.page();
        await page.goto(`${server.url}/index.html?backend=${backend}`);
        await page.waitForFunction(() => document.querySelector('#status').textContent !== 'loading', null, { timeout: 120_000 });
        const status = await page.textContent('#status');
        if (backend === 'webgpu' && status.startsWith('error: webgl-unsupported')) {
          t.skip(`WebGPU is not available in this Chromium (${status}); the WebGL2 run covers the app`);
          return void (await page.close());
        }
        assert.equal(status, backend, `${name}'s load handler got the renderer`);
        const pixels = () =>
          page.evaluate(async () => {
            const bitmap = await createImageBitmap(await document.querySelector('pde-face').toBlob());
            const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
            const g = canvas.getContext('2d');
            g.drawImage(bitmap, 0, 0);
            return Array.from(g.getImageData(0, 0, bitmap.width, bitmap.height).data);
          });
        const before = await pixels();
        const frames = await page.evaluate(() => document.querySelector('pde-face').frames);
        await page.click('button:text-is("smile")');
        // Waits on the framework's state and on a frame drawn after the change.
        await page.waitForFunction(
          (f) => document.querySelector('#shown').textContent === 'smile' && document.querySelector('pde-face').frames > f,
          frames,
          { timeout: 60_000 },
        );
        const after = await pixels();
        let changed = 0;
        for (let i = 0; i < before.length; i += 4) {
          const d = Math.abs(before[i] - after[i]) + Math.abs(before[i + 1] - after[i + 1]) + Math.abs(before[i + 2] - after[i + 2]);
          if (d > 24) changed++;
        }
        const share = changed / (before.length / 4);
        const state = await page.evaluate(() => {
          const el = document.querySelector('pde-face');
          return { attribute: el.getAttribute('expression'), face: el.face.expression };
        });
        mkdirSync(ARTIFACTS, { recursive: true });
        await page.locator('pde-face').screenshot({ path: join(ARTIFACTS, `package-${name}-${backend}-smile.png`) });
        t.diagnostic(`${name} on ${backend}: the smile changed ${(100 * share).toFixed(1)}% of the pixels`);
        assert.deepEqual(state, { attribute: 'smile', face: 'smile' }, `${name}'s state reached the element`);
        assert.ok(share > 0.005, `the smile changed only ${(100 * share).toFixed(2)}% of the pixels`);
        assert.deepEqual(page.problems, []);
        await page.close();
      });
    }
  } finally {
    await server.close();
  }
}

test('a Vite + React 19 app (tests/browser/apps/react): onload and onexpression-change reach React, and its state drives the face', async (t) => {
  await frameworkApp(t, 'react', buildApp('react', ['react', 'react-dom']));
});

test('a Vite + Vue 3 app (tests/browser/apps/vue): @load and @expression-change reach Vue, and its state drives the face', async (t) => {
  await frameworkApp(t, 'vue', buildApp('vue', ['vue']));
});
