// pkg/ as an npm package (issue 11): `npm pack` of it installs into an empty project with no
// registry (it has no dependencies), runs under Node 20 (summarize, psd, analyze, kalman; the wasm
// loaded with initSync), and its TypeScript types accept a program that uses the whole API and
// refuse a wrong option type (tsc --noEmit, from the dev dependency typescript).
//
//   node --test tests/npm/          (needs pkg/ from scripts/build.sh; TSC=/path/to/tsc overrides
//                                    node_modules/.bin/tsc)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(here, '..', '..');
const PKG = path.join(ROOT, 'pkg');
const TSC = process.env.TSC || path.join(ROOT, 'node_modules', '.bin', 'tsc');
const LOG = path.join(ROOT, 'tests', 'data', 'logs', 'gpsd_firefly-II.log');
const EXPECTED = JSON.parse(readFileSync(path.join(ROOT, 'tests', 'data', 'expected', 'gpsd_firefly-II.log.json'), 'utf8'));

const dir = mkdtempSync(path.join(tmpdir(), 'gpsnoise-npm-'));
const project = path.join(dir, 'project');
let tarball, typed;

before(() => {
  assert.ok(existsSync(path.join(PKG, 'gpsnoise_bg.wasm')) && existsSync(path.join(PKG, 'package.json')), 'pkg/ is built (scripts/build.sh)');
  const packed = JSON.parse(execFileSync('npm', ['pack', '--json', '--pack-destination', dir], { cwd: PKG, encoding: 'utf8' }));
  tarball = path.join(dir, packed[0].filename);
  mkdirSync(project);
  writeFileSync(path.join(project, 'package.json'), JSON.stringify({ name: 'consumer', private: true, type: 'module' }));
  // --offline: any registry request would fail the install.
  execFileSync('npm', ['install', '--offline', '--no-audit', '--no-fund', tarball], { cwd: project, encoding: 'utf8' });
});
after(() => rmSync(dir, { recursive: true, force: true }));

test('the packed package holds the wasm, the module, the types and its README, and the fields of pkg-config/', () => {
  const files = JSON.parse(execFileSync('npm', ['pack', '--dry-run', '--json'], { cwd: PKG, encoding: 'utf8' }))[0].files.map((f) => f.path).sort();
  assert.deepEqual(files, ['README.md', 'gpsnoise.d.ts', 'gpsnoise.js', 'gpsnoise_bg.wasm', 'gpsnoise_bg.wasm.d.ts', 'package.json']);
  const installed = JSON.parse(readFileSync(path.join(project, 'node_modules', 'gpsnoise', 'package.json'), 'utf8'));
  const config = JSON.parse(readFileSync(path.join(ROOT, 'pkg-config', 'package.json'), 'utf8'));
  for (const k of ['name', 'version', 'description', 'license', 'repository', 'exports', 'types']) assert.deepEqual(installed[k], config[k], k);
  const cargo = /^version = "([^"]+)"/m.exec(readFileSync(path.join(ROOT, 'Cargo.toml'), 'utf8'))[1];
  assert.equal(installed.version, cargo, 'the npm version is the crate\'s');
  assert.equal(installed.dependencies, undefined, 'no dependencies');
  assert.deepEqual(readdirSync(path.join(project, 'node_modules')).filter((n) => !n.startsWith('.')), ['gpsnoise'], 'nothing else installed');
});

/** A seeded standard normal sequence (LCG + Box–Muller), independent of the package. */
function normals(n, seed) {
  let s = BigInt(seed);
  const u = () => { s = (s * 6364136223846793005n + 1442695040888963407n) & ((1n << 64n) - 1n); return (Number(s >> 11n) + 0.5) / 2 ** 53; };
  const out = [];
  while (out.length < n) {
    const r = Math.sqrt(-2 * Math.log(u())), t = 2 * Math.PI * u();
    out.push(r * Math.cos(t), r * Math.sin(t));
  }
  return out.slice(0, n);
}

test('under Node: summarize, psd, analyze and kalman from the installed package', () => {
  const dt = 0.5, white = normals(1 << 15, 7);
  const steps = 400, z = 5;
  const input = {
    log: LOG, white, dt_s: dt, sim: { hours: 1, rate_hz: 1, seed: 3 },
    kalman: { params: { dt_s: 1, q: 1e-6, d: 1e-4, v: 1e-2, psi: 0.5 }, z_pos: Array(steps).fill(z), z_vel: Array(steps).fill(0) },
  };
  copyFileSync(path.join(here, 'consumer.mjs'), path.join(project, 'consumer.mjs'));
  writeFileSync(path.join(project, 'input.json'), JSON.stringify(input));
  const r = spawnSync(process.execPath, ['consumer.mjs', 'input.json'], { cwd: project, encoding: 'utf8', maxBuffer: 64 << 20 });
  assert.equal(r.status, 0, r.stderr);
  const out = JSON.parse(r.stdout);
  typed = out.typed;

  assert.equal(out.version, JSON.parse(readFileSync(path.join(PKG, 'package.json'), 'utf8')).version);

  // summarize: the independent reference's numbers for this log (tests/reference/summary_ref.py).
  for (const k of ['lines', 'epochs', 'fixed_epochs', 'missing_checksum']) assert.equal(out.summary[k], EXPECTED[k], k);
  assert.deepEqual(out.summary.rejected, EXPECTED.rejected);
  for (const k of ['cep50_m', 'cep95_m', 'drms2_m']) {
    assert.ok(Math.abs(out.summary.position[k] - EXPECTED.position[k]) <= 1e-9 * EXPECTED.position[k], `${k}: ${out.summary.position[k]} vs ${EXPECTED.position[k]}`);
  }

  // psd: white noise of variance s² sampled every dt has the flat two-sided S(ω) = s²·dt.
  assert.ok(out.psd.is_float64, 'psd columns are Float64Arrays');
  const mean = white.reduce((a, b) => a + b, 0) / white.length;
  const s2 = white.reduce((a, b) => a + (b - mean) ** 2, 0) / (white.length - 1);
  const interior = out.psd.psd.slice(1, -1);
  const level = interior.reduce((a, b) => a + b, 0) / interior.length;
  assert.ok(Math.abs(level / (s2 * dt) - 1) < 0.03, `mean S(ω) ${level} vs s²·dt ${s2 * dt}`);

  // analyze: the simulated hour at 1 Hz, every position axis identified.
  assert.equal(out.analysis.fixed_epochs, 3600);
  assert.deepEqual(out.analysis.axes, ['east', 'north', 'up']);
  for (const s of out.analysis.selected) assert.ok(s === null || s === 'gm1' || s === 'gm2', String(s));

  // kalman: a receiver held at 5 m with zero velocity; the estimate settles there.
  for (const m of ['naive', 'hybrid']) {
    const { p, var_p: v, is_float64 } = out.kalman[m];
    assert.ok(is_float64, `${m}: Float64Arrays`);
    assert.equal(p.length, steps);
    assert.ok(Math.abs(p.at(-1) - z) < 0.05, `${m}: last estimate ${p.at(-1)}`);
    assert.ok(v.at(-1) < v[0], `${m}: its variance falls`);
  }
});

/** tsc --noEmit --strict on `file` (tests/npm/types/, or the given text) in the consumer project. */
function tsc(file, text = readFileSync(path.join(here, 'types', file), 'utf8')) {
  assert.ok(existsSync(TSC), `${TSC} is missing: run scripts/setup.sh (typescript is a dev dependency) or set TSC`);
  writeFileSync(path.join(project, file), text);
  // esnext: the generated classes name Symbol.dispose; dom: the browser's init takes a Response.
  return spawnSync(TSC, ['--noEmit', '--strict', '--target', 'esnext', '--module', 'nodenext', '--moduleResolution', 'nodenext',
    '--lib', 'esnext,dom', file], { cwd: project, encoding: 'utf8' });
}

test('tsc accepts a program that uses the whole API with its types', () => {
  const r = tsc('uses-api.ts');
  assert.equal(r.status, 0, `tsc --noEmit uses-api.ts:\n${r.stdout}${r.stderr}`);
});

test('the declared result types are those of the objects every function returns (tsc on them as literals: no field missing, none extra)', (t) => {
  if (!typed) return t.skip('needs the run under Node above');
  const names = Object.keys(typed);
  const literal = (v) => JSON.stringify(v).replace(/\{"\$float64array":(\d+)\}/g, 'new Float64Array($1)');
  const text = `import type { ${names.join(', ')} } from 'gpsnoise';\n${names.map((n) => `export const ${n.toLowerCase()}: ${n} = ${literal(typed[n])};\n`).join('')}`;
  const r = tsc('results.ts', text);
  assert.equal(r.status, 0, `tsc --noEmit on the results as literals:\n${r.stdout.slice(0, 4000)}${r.stderr}`);
});

test('tsc refuses a wrong option type, a misspelt option and an unknown method', () => {
  const r = tsc('wrong-option.ts');
  assert.notEqual(r.status, 0, 'a string for a numeric option is a type error');
  const errors = r.stdout.split('\n').filter((l) => /error TS/.test(l));
  assert.equal(errors.length, 3, r.stdout);
  assert.match(errors[0], /^wrong-option\.ts\(6,.*'string' is not assignable to type 'number'/);
  assert.match(errors[1], /^wrong-option\.ts\(7,.*'windw' does not exist in type 'PsdOptions'/);
  assert.match(errors[2], /^wrong-option\.ts\(8,.*'"rts"' is not assignable to parameter of type 'KalmanMethod'/);
});
