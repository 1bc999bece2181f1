// The JS API's numeric arguments, fuzzed (issue 17): the Node build's `Face`
// takes random numbers and non-numbers in every numeric slot of
// `setParameters`, `animateTo`, `tick`, `setBlinking` and `Face.facsLetter`.
// Each call either works or throws an Error that says why in a line; never a
// trap, and the same face still works afterwards (a good expression sets, its
// mesh is finite and whole).
//
// PDE_FACE_FUZZ_CASES cases (default 20 000, a few seconds); the long run of
// issue 17 is `PDE_FACE_FUZZ_CASES=1000000 node --test tests/browser/js-api-fuzz.test.mjs`.
// Cases come from a seeded generator; a failure names its seed and case.
import { test } from 'node:test';
import assert from 'node:assert/strict';

const { Face } = await import('../../pkg/node.js');
const CASES = Number(process.env.PDE_FACE_FUZZ_CASES ?? 20000);
const SEED = Number(process.env.PDE_FACE_FUZZ_SEED ?? 17);

/** mulberry32: a small seeded generator, so that a failing case can be replayed. */
function generator(seed) {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

// Numbers a hostile or careless caller passes: edges of every range the API
// has, and things that are not numbers at all.
const HOSTILE = [
  NaN, Infinity, -Infinity, 0, -0, 0.5, 1, 2, 3, 4, 6, 6.5, 12, 31, 31.5, 41, 512, 4097, 4098,
  2 ** 24, 2 ** 24 + 1, 2 ** 31, 2 ** 32, 2 ** 32 + 2, -1, -(2 ** 31), 1e-300, 5e-324, 1e308, -1e308,
  Number.MAX_SAFE_INTEGER, Number.EPSILON, '3', '', null, undefined, {}, [], [3], true, false,
];

function pick(rand, list) {
  return list[Math.floor(rand() * list.length)];
}

/** A number slot's argument: a hostile value, or a random double of any size. */
function value(rand) {
  const r = rand();
  if (r < 0.7) return pick(rand, HOSTILE);
  if (r < 0.85) return (rand() - 0.5) * 10 ** Math.floor(rand() * 12);
  return new Float64Array(new Uint32Array([rand() * 2 ** 32, rand() * 2 ** 32]).buffer)[0];
}

/** The grid slots, kept to grids that mesh quickly when they are valid. */
function gridValue(rand) {
  return rand() < 0.5 ? pick(rand, [2, 3, 5, 9, 31, 41, 4097]) : value(rand);
}

const CALLS = [
  (face, rand) => face.setParameters(value(rand), value(rand), gridValue(rand), gridValue(rand)),
  (face, rand) =>
    face.setParameters(pick(rand, [1, 3, 6]), pick(rand, [0.5, 1]), gridValue(rand), gridValue(rand), value(rand),
      pick(rand, ['c2', 'central', 'spline', 'bogus', undefined])),
  (face, rand) => face.animateTo(pick(rand, ['smile', 'au12:0.5, blink', '', 'mouth-open:1.5']), value(rand),
    pick(rand, ['linear', 'ease-in-out', 'cubic-bezier(0.4, 0, 0.2, 1)', 'steps(3)', 'bogus']), value(rand)),
  (face, rand) => face.tick(value(rand)),
  (face, rand) => face.setBlinking(rand() < 0.5, value(rand)),
  (_face, rand) => {
    const letter = Face.facsLetter(value(rand));
    assert.ok(letter === null || /^[A-E]$/.test(letter), `a FACS letter: ${letter}`);
  },
];

/** The same face still works: a good expression sets, and its mesh is finite and whole. */
function stillWorks(face, where) {
  face.setExpression('smile:0.5');
  const positions = face.positions();
  assert.equal(positions.length, 3 * face.vertexCount, `${where}: the mesh is whole`);
  assert.ok(positions.every(Number.isFinite), `${where}: the mesh is finite`);
}

test(`the JS API's numeric arguments, ${CASES} cases: work or say why, and the face goes on`, () => {
  const rand = generator(SEED);
  const face = new Face();
  const refused = new Map();
  for (let k = 0; k < CASES; k++) {
    const call = Math.floor(rand() * CALLS.length);
    const where = `seed ${SEED}, case ${k}, call ${call}`;
    try {
      CALLS[call](face, rand);
    } catch (e) {
      if (e instanceof assert.AssertionError) throw e;
      assert.ok(e instanceof Error, `${where}: threw ${String(e)}, not an Error`);
      assert.ok(e.message.trim().length > 0 && e.message.length < 500 && !e.message.includes('\n'),
        `${where}: a useless message: ${JSON.stringify(e.message)}`);
      assert.ok(!/unreachable|RuntimeError|recursive use/.test(`${e.name} ${e.message}`), `${where}: ${e.message}`);
      refused.set(call, (refused.get(call) ?? 0) + 1);
    }
    // A grid the fuzz left large costs every later case: back to the default now and then.
    if (k % 64 === 63) {
      stillWorks(face, where);
      face.setParameters(3, 0.5, 31, 41);
    }
  }
  stillWorks(face, 'the end');
  // The calls with arguments to refuse were refused somewhere (the
  // blinker's seed and `facsLetter` take any number: a seed is any bits, a
  // letter is null or A–E).
  for (const call of [0, 1, 2, 3]) {
    assert.ok((refused.get(call) ?? 0) > 0, `call ${call} was never refused: the fuzz is not reaching its checks`);
  }
  face.free();
});

test('the animation clock: a time that is not finite is refused and changes nothing; seconds since 1970 work', () => {
  const face = new Face();
  face.animateTo('smile', 1, 'linear', 100);
  for (const now of [NaN, Infinity, -Infinity, 1e13]) {
    assert.throws(() => face.tick(now), /clock `now` must be a finite number of seconds/, `tick(${now})`);
    assert.throws(() => face.animateTo('frown', 1, 'linear', now), /clock `now`/, `animateTo(…, ${now})`);
  }
  assert.equal(face.animating, true, 'the refused clocks left the morph running');
  assert.equal(face.expression, 'smile');
  assert.equal(face.tick(100.5), true, 'and it goes on from the good clock');
  assert.equal(face.tick(101), true);
  assert.equal(face.animating, false);
  // A page's wall clock in seconds is inside the range.
  const now = Date.now() / 1000;
  face.animateTo('frown', 0.5, 'linear', now);
  assert.equal(face.tick(now + 0.25), true);
  face.free();
});
