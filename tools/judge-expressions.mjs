// The expression judge (issue 31): renders a face's neutral state and the
// six EMFACS emotions with the CLI, front and turned, and has a classifier
// nobody here wrote read each picture: `@vladmandic/face-api`'s expression
// model on TensorFlow.js's wasm backend, with the weights its npm package
// ships, offline. Prints the table; with --assert, exits 1 unless the face
// reads as issue 31's "Done when" asks.
//
//   tools/judge-expressions [--model NAME|FILE] [--cli PATH] [--yaw DEG]
//                           [--keep DIR] [--json] [--assert [--except STATE …]]
//                           [--expression E …]
//
// The pictures are `pdeface render --size 512 --background '#808080'`,
// textured (a transparent background changes the scores: the decoder fills
// it in). An --expression replaces the seven states with those given (for
// trying a design), each read front and turned.
//
// --except STATE names an emotion whose front reading is known to miss the
// bar: --assert still prints the miss, as not met, but does not fail on it
// (and says so when it stops missing), so that the rest of the bar is held.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, mkdirSync, existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const require = createRequire(import.meta.url);

/// The states judged, and the class each should read as.
const STATES = [
  ['neutral', '', 'neutral'],
  ['happiness', 'happiness', 'happy'],
  ['sadness', 'sadness', 'sad'],
  ['surprise', 'surprise', 'surprised'],
  ['fear', 'fear', 'fearful'],
  ['anger', 'anger', 'angry'],
  ['disgust', 'disgust', 'disgusted'],
];

/// Issue 31's bar: each of the six from the front at p ≥ 0.5, neutral as
/// neutral, and at least four of the six turned.
const FRONT_P = 0.5;
const TURNED_AT_LEAST = 4;

function parseArgs(argv) {
  const args = { model: 'james', cli: null, yaw: 20, keep: null, json: false, assert: false, except: [], expressions: [] };
  for (let k = 0; k < argv.length; k++) {
    const a = argv[k];
    const value = () => {
      if (k + 1 >= argv.length) throw new Error(`${a} needs a value`);
      return argv[++k];
    };
    if (a === '--model') args.model = value();
    else if (a === '--cli') args.cli = value();
    else if (a === '--yaw') args.yaw = Number(value());
    else if (a === '--keep') args.keep = value();
    else if (a === '--json') args.json = true;
    else if (a === '--assert') args.assert = true;
    else if (a === '--except') args.except.push(value());
    else if (a === '--expression') args.expressions.push(value());
    else if (a === '--help' || a === '-h') {
      console.log(readFileSync(fileURLToPath(import.meta.url), 'utf8').split('\nimport')[0].replace(/^\/\/ ?/gm, ''));
      process.exit(0);
    } else throw new Error(`unknown argument ${a} (see --help)`);
  }
  if (!Number.isFinite(args.yaw)) throw new Error('--yaw must be a number of degrees');
  const emotions = STATES.slice(1).map(([name]) => name);
  for (const e of args.except) {
    if (!emotions.includes(e)) throw new Error(`--except ${e}: not one of the six emotions (${emotions.join(', ')})`);
  }
  if (args.except.length && (!args.assert || args.expressions.length)) {
    throw new Error('--except goes with --assert on the seven states');
  }
  return args;
}

/// The CLI to render with: the one given, else the newest build of this checkout.
function findCli(given) {
  if (given) return given;
  const built = ['release', 'debug']
    .map((p) => path.join(ROOT, 'target', p, 'pdeface'))
    .filter((p) => existsSync(p));
  if (built.length === 0) throw new Error('no target/{release,debug}/pdeface: build it first (cargo build --release)');
  return built[0];
}

async function classifier() {
  // The wasm backend's build of face-api: TensorFlow.js with no native
  // binding and no network (the weights are read from the package's model/).
  const faceapi = require('@vladmandic/face-api/dist/face-api.node-wasm.js');
  const tf = faceapi.tf;
  await tf.setBackend('wasm');
  await tf.ready();
  const models = path.join(path.dirname(require.resolve('@vladmandic/face-api/package.json')), 'model');
  await faceapi.nets.ssdMobilenetv1.loadFromDisk(models);
  await faceapi.nets.faceLandmark68Net.loadFromDisk(models);
  await faceapi.nets.faceExpressionNet.loadFromDisk(models);
  const { PNG } = require('pngjs');
  return async (file) => {
    const png = PNG.sync.read(readFileSync(file));
    const rgb = new Uint8Array(png.width * png.height * 3);
    for (let i = 0; i < png.width * png.height; i++) {
      rgb[3 * i] = png.data[4 * i];
      rgb[3 * i + 1] = png.data[4 * i + 1];
      rgb[3 * i + 2] = png.data[4 * i + 2];
    }
    const input = tf.tensor3d(rgb, [png.height, png.width, 3], 'int32');
    try {
      const found = await faceapi
        .detectSingleFace(input, new faceapi.SsdMobilenetv1Options({ minConfidence: 0.2 }))
        .withFaceLandmarks()
        .withFaceExpressions();
      if (!found) return null;
      return { detection: found.detection.score, expressions: { ...found.expressions } };
    } finally {
      input.dispose();
    }
  };
}

function render(cli, model, expression, yaw, out) {
  const args = ['render', '--model', model, '--expression', expression, '--size', '512', '--background', '#808080'];
  if (yaw !== 0) args.push('--yaw', String(yaw));
  execFileSync(cli, [...args, '-o', out], { stdio: ['ignore', 'ignore', 'pipe'] });
}

function top(expressions) {
  return Object.entries(expressions).sort((a, b) => b[1] - a[1])[0];
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const cli = findCli(args.cli);
  const states = args.expressions.length
    ? args.expressions.map((e) => [e || 'neutral', e, null])
    : STATES;
  const dir = args.keep ?? mkdtempSync(path.join(tmpdir(), 'pde-face-judge-'));
  mkdirSync(dir, { recursive: true });
  const classify = await classifier();
  const rows = [];
  try {
    for (const [label, expression, expected] of states) {
      for (const yaw of [0, args.yaw]) {
        const file = path.join(dir, `${label.replace(/[^\w.-]+/g, '_')}-yaw${yaw}.png`);
        try {
          render(cli, args.model, expression, yaw, file);
        } catch (e) {
          // A state the face refuses is a row of its own, not the end of the table.
          const why = String(e.stderr ?? e.message).trim().split('\n').pop();
          rows.push({ state: label, yaw, detection: 0, top: `(refused: ${why})`, p_top: 0, expected, p_expected: 0, scores: null, file });
          continue;
        }
        const read = await classify(file);
        const [cls, p] = read ? top(read.expressions) : ['(no face)', 0];
        rows.push({
          state: label,
          yaw,
          detection: read ? read.detection : 0,
          top: cls,
          p_top: p,
          expected,
          p_expected: read && expected ? read.expressions[expected] : null,
          scores: read ? read.expressions : null,
          file,
        });
      }
    }
  } finally {
    if (!args.keep) rmSync(dir, { recursive: true, force: true });
  }
  if (args.json) {
    console.log(JSON.stringify({ model: args.model, rows }, null, 2));
  } else {
    const f = (x) => (x == null ? '' : x.toFixed(3));
    console.log(`model ${args.model}; face-api expression model, tfjs wasm; 512 px on #808080`);
    console.log('| state | yaw | face | top class | p(expected) | reads as itself | next |');
    console.log('|---|---|---|---|---|---|---|');
    for (const r of rows) {
      const ok = r.expected == null ? '' : r.top === r.expected ? 'yes' : 'no';
      const next = r.scores ? Object.entries(r.scores).sort((a, b) => b[1] - a[1]).slice(1, 3) : [];
      const others = next.map(([c, p]) => `${c} ${f(p)}`).join(', ');
      console.log(`| ${r.state} | ${r.yaw}° | ${f(r.detection)} | ${r.top} ${f(r.p_top)} | ${f(r.p_expected)} | ${ok} | ${others} |`);
    }
  }
  if (args.assert) {
    const all = verdict(rows, args.yaw);
    const excepted = all.filter((f) => args.except.includes(f.state));
    const failures = all.filter((f) => !args.except.includes(f.state));
    const bar = `front 6/6 at p ≥ ${FRONT_P}, neutral, ≥ ${TURNED_AT_LEAST}/6 at ${args.yaw}°`;
    for (const f of excepted) console.error(`judge-expressions: NOT MET (excepted by --except ${f.state}): ${f.line}`);
    for (const e of args.except.filter((e) => !excepted.some((f) => f.state === e))) {
      console.error(`judge-expressions: ${e} now reads as itself from the front: drop --except ${e}`);
    }
    if (failures.length) {
      console.error(`judge-expressions: ${args.model} does not read as issue 31 asks:\n  ${failures.map((f) => f.line).join('\n  ')}`);
      process.exit(1);
    }
    if (excepted.length) {
      const names = excepted.map((f) => f.state).join(', ');
      console.error(`judge-expressions: ${args.model} meets the rest of the bar (${bar}); not met: ${names} from the front`);
    } else {
      console.error(`judge-expressions: ${args.model} reads as asked (${bar})`);
    }
  }
}

/// What keeps the table from issue 31's bar: the state at fault (null for
/// the turned count) and a line saying why (none: it passes).
function verdict(rows, yaw) {
  const failures = [];
  const reads = (r) => r.top === r.expected;
  for (const r of rows.filter((r) => r.yaw === 0 && r.expected)) {
    if (r.state === 'neutral' ? !reads(r) : !(reads(r) && r.p_expected >= FRONT_P)) {
      const line = `${r.state}, front: read as ${r.top} ${r.p_top.toFixed(3)}, p(${r.expected}) ${(r.p_expected ?? 0).toFixed(3)}`;
      failures.push({ state: r.state, line });
    }
  }
  const turned = rows.filter((r) => r.yaw === yaw && r.expected && r.state !== 'neutral');
  const good = turned.filter(reads).length;
  if (good < TURNED_AT_LEAST) {
    failures.push({ state: null, line: `at ${yaw}°, ${good} of ${turned.length} read as themselves (at least ${TURNED_AT_LEAST} asked)` });
  }
  return failures;
}

main().catch((e) => {
  console.error(`judge-expressions: ${e.message}`);
  process.exit(2);
});
