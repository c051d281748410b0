// Browser tests of the Identification view: node --test tests/e2e/
//
// Same needs as page.test.mjs: site/ assembled by scripts/build-site.sh (run here first unless
// SKIP_BUILD=1), playwright-core from node_modules and a system Chromium (`command -v chromium`, or
// CHROMIUM=/path); and the CLI target/release/gpsnoise built from the same sources as the wasm
// package (`bash scripts/build.sh` builds both). Never downloads a browser.
//
// What is checked against what (never against the page's own arithmetic):
// - every displayed number of the fits (σ, β and their standard errors, Table 1's coefficients,
//   the discrete model, χ², AICc, the Cramér–Rao bound, the velocity noise, the simulation's
//   standard deviations) against `gpsnoise analyze FILE --json` on the same log with the same
//   options: equal to 1e−6 relative (the native and wasm builds differ in the last digits of their
//   floating point), second-order parameters to 1e−3 where they are determined and not at all where
//   the core says they are not (the objective is flat there: both builds stop somewhere on it);
// - the warnings listed against the CLI's, in order, by code and word for word (numbers masked
//   only in second-order warnings, for the same reason); each shown warning's code is its
//   data-code, its message its data-value;
// - the sample against the truth it was simulated from (the paper's Table 2): σ and β within
//   3 standard errors, or, at the automatic segment length, flagged by the core's own warning that β
//   rests on the segment length (plateau_not_seen; east of the seed-1 sample is 3.1 se low there);
// - the exports (CSV, JSON) against the displayed full-precision values.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import {
  ROOT, startSiteAndBrowser, openPage, openLogIn, assertClean, waitForView, recompute as recomputeView, outputs as viewOutputs, canvasStats, selectIn,
} from './harness.mjs';

const CLI = path.join(ROOT, 'target', 'release', 'gpsnoise');
const AXES = ['north', 'east', 'up'];
// The sample's true models (gpsnoise simulate's defaults = the paper's Table 2).
const TRUTH = { north: { sigma: 4.053, beta: 0.0023 }, east: { sigma: 3.023, beta: 0.0020 }, up: { sigma: 10.93, beta: 0.0016 } };
// The page's sample (www/app.js SAMPLE_PARAMS, worker.js sampleBytes): 24 h, 1 Hz, seed 1.
const SAMPLE_ARGS = ['simulate', '--hours', '24', '--rate', '1', '--seed', '1'];
const GM1_KEYS = ['sigma_m', 'sigma_m_se', 'beta_per_s', 'beta_per_s_se', 'time_constant_s', 'white_m', 'psd_numerator', 'psd_beta_sq', 'tf_gain',
  'discrete.psi', 'discrete.gain_m', 'discrete.paper_eq12_gain', 'stats.chi2', 'stats.aicc'];
const GM2_PARAMS = ['a', 'b', 'zeta', 'omega_n_rad_s'];
// Determined fits of the wasm and the native build agree to about 1e-8 (measured up to 1.3e-8 on
// standard errors): their searches end within tolerance of each other on slightly different
// sin/cos/exp. The data the fits start from (grids, spectra, moments) agree to 1e-9.
const REL_FIT = 1e-7;

let tmp;

function cli(args) {
  const r = spawnSync(CLI, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`gpsnoise ${args.join(' ')} failed (${r.status}): ${r.stderr}`);
  return r.stdout;
}

const analyzeCli = (file, ...args) => JSON.parse(cli(['analyze', file, ...args, '--json']));

/** The page's own wasm core (site/pkg), in node: analyze() as the worker runs it. */
let wasmCore = null;
async function analyzeWasm(file, options) {
  if (!wasmCore) {
    wasmCore = await import(pathToFileURL(path.join(ROOT, 'site', 'pkg', 'gpsnoise.js')).href);
    wasmCore.initSync({ module: readFileSync(path.join(ROOT, 'site', 'pkg', 'gpsnoise_bg.wasm')) });
  }
  return wasmCore.analyze(readFileSync(file), options);
}

startSiteAndBrowser();

before(() => {
  if (!existsSync(CLI)) throw new Error(`${CLI} is missing: run bash scripts/build.sh`);
  tmp = mkdtempSync(path.join(os.tmpdir(), 'gpsnoise-identify-'));
});

after(() => {
  if (tmp) rmSync(tmp, { recursive: true, force: true });
});

// This view's [data-out] values, a warning's as { code, message } (its data-code and data-value);
// a failed recomputation quotes the view's first 600 characters.
async function outputs(page) {
  const out = await viewOutputs(page, 'identify');
  const shown = await page.$$eval('#view-identify [data-out][data-code]', (els) => els.map((e) => [e.dataset.out, { code: e.dataset.code, message: e.dataset.value }]));
  for (const [k, w] of shown) out.set(k, w);
  return out;
}
const recompute = (page, view, action) => recomputeView(page, view, action, { maxText: 600 });

const getPath = (o, p) => p.split('.').reduce((v, k) => (v == null ? undefined : v[k]), o);
const isNum = (v) => typeof v === 'number' && Number.isFinite(v);

function close(got, want, rel, what) {
  if (!isNum(want)) { assert.ok(got === '' || got === undefined, `${what}: the CLI has none (${want}), shown ${got}`); return; }
  assert.ok(isNum(got), `${what}: shown ${got}, the CLI has ${want}`);
  const d = Math.abs(got - want);
  assert.ok(d <= rel * Math.abs(want) || d < 1e-300, `${what}: shown ${got}, the CLI has ${want} (relative difference ${d / Math.abs(want)})`);
}

const STALE = ' (if the CLI and the page disagree in kind, check that target/release/gpsnoise and pkg/ were built from the same sources: bash scripts/build.sh)';
const undetermined = (v, se) => !isNum(se) || Math.abs(se) > Math.abs(v);
/** The warnings shown for an axis, in order, as { code, message }. */
const warningsShown = (out, axis) => {
  const list = [];
  for (let i = 0; out.has(`fit.${axis}.warnings.${i}`); i++) list.push(out.get(`fit.${axis}.warnings.${i}`));
  return list;
};
/** A core result's warnings as the page shows them: code and message (not the `model` field). */
const codeAndMessage = (list) => list.map(({ code, message }) => ({ code, message }));

/**
 * Warnings (`got`: shown, or the wasm core's) against the CLI's (`want`), in order: the same
 * codes, and the messages word for word, numbers masked only in warnings about the second order
 * (CLI `model` "gm2"). With `loose` (fits on bounds or flat objectives; `got` must then be the
 * wasm core's, which carries `model`): only the first order's warnings (`model` "gm1"), numbers
 * masked, because an undetermined second-order fit can end at another point of its flat objective
 * in the native and the wasm build, and then, say, have a fast pole beyond Nyquist, or lower AICc,
 * in one of them only.
 */
function sameWarnings(got, want, what, { loose = false } = {}) {
  if (loose) {
    got = got.filter((w) => w.model === 'gm1');
    want = want.filter((w) => w.model === 'gm1');
  }
  const codes = (list) => list.map((w) => w.code);
  assert.deepEqual(codes(got), codes(want), `${what}: warnings ${JSON.stringify(got)}, the CLI has ${JSON.stringify(want)}${STALE}`);
  const mask = (s) => String(s).replace(/[-+]?\d+(\.\d+)?(e[-+]?\d+)?/gi, '#');
  want.forEach((w, i) => {
    if (got[i].message === w.message) return;
    // psd_ml_disagree quotes ML's estimates, which the two builds' searches end at nearby points of (docs/ml.md).
    assert.ok((loose || w.model === 'gm2' || w.code === 'psd_ml_disagree') && mask(got[i].message) === mask(w.message), `${what}: warning ${i} (${w.code}) shown "${got[i].message}", the CLI has "${w.message}"`);
  });
}

/**
 * The displayed fits of every axis against an analysis of the same log: the CLI's (native: to 1e−6,
 * second-order parameters to 1e−3 where determined), or with `strict` the wasm core's own run in
 * node (the page's binary: equal to 1e−12, everything, warnings word for word); `rel` tightens the
 * native comparison.
 */
function checkAgainstCli(out, cliA, what, { strict = false, rel = strict ? 1e-12 : 1e-6 } = {}) {
  for (const axis of AXES) {
    const f = cliA.fits[axis];
    if (!f) {
      if (cliA.errors?.[axis]) assert.equal(out.get(`errors.${axis}`), cliA.errors[axis], `${what} ${axis}: the CLI's error is shown`);
      continue;
    }
    const tag = `${what} ${axis}`;
    assert.equal(out.get(`fit.${axis}.selected`), f.selected ?? '', `${tag}: the selected model`);
    if (strict) assert.deepEqual(warningsShown(out, axis), codeAndMessage(f.warnings), `${tag}: the warnings`);
    else sameWarnings(warningsShown(out, axis), f.warnings, tag);
    assert.equal(out.get(`fit.${axis}.n_warnings`), f.warnings.length, `${tag}: the warning count`);
    close(out.get(`fit.${axis}.record_s`), f.record_s, 1e-12, `${tag} record_s`);
    close(out.get(`fit.${axis}.beta_rel_sd_bound`), f.beta_rel_sd_bound, rel, `${tag} Cramér–Rao bound`);
    if (f.gm1) {
      for (const k of GM1_KEYS) {
        // A white floor forced onto data without one sits on its bound: not determined, compared only strictly.
        if (k === 'white_m' && !strict && undetermined(f.gm1.white_m, f.gm1.white_m_se)) continue;
        close(out.get(`fit.${axis}.gm1.${k}`), getPath(f.gm1, k), rel, `${tag} gm1.${k}`);
      }
    }
    if (f.gm2) {
      close(out.get(`fit.${axis}.gm2.stats.aicc`), f.gm2.stats.aicc, rel, `${tag} gm2 AICc`);
      for (const k of GM2_PARAMS) {
        if (!strict && undetermined(f.gm2[k], f.gm2[`${k}_se`])) continue;
        close(out.get(`fit.${axis}.gm2.${k}`), f.gm2[k], strict ? rel : 1e-3, `${tag} gm2.${k}`);
        close(out.get(`fit.${axis}.gm2.${k}_se`), f.gm2[`${k}_se`], strict ? rel : 1e-3, `${tag} gm2.${k}_se`);
      }
    }
    if (f.simulation) {
      close(out.get(`sim.${axis}.sd_data`), f.simulation.sd_data, strict ? rel : 1e-9, `${tag} sd of the data`);
      close(out.get(`sim.${axis}.sd_simulated`), f.simulation.sd_simulated, rel, `${tag} sd of the simulation`);
      assert.equal(out.get(`sim.${axis}.seed`), f.simulation.seed, `${tag}: the simulation's seed`);
    }
  }
  for (const [axis, v] of Object.entries(cliA.velocity_noise || {})) {
    const tag = `${what} velocity ${axis}`;
    for (const k of ['sigma', 'sigma_from_level', 'slope_db_per_decade', 'slope_db_per_decade_se', 'n_bins']) close(out.get(`velocity.${axis}.${k}`), v[k], rel, `${tag} ${k}`);
    assert.equal(out.get(`velocity.${axis}.flat`), String(v.flat), `${tag}: flat`);
  }
}

/** σ and β of the first-order fits in standard errors from the truth. */
function zScores(out, axis) {
  const g = (k) => out.get(`fit.${axis}.gm1.${k}`);
  return { sigma: (g('sigma_m') - TRUTH[axis].sigma) / g('sigma_m_se'), beta: (g('beta_per_s') - TRUTH[axis].beta) / g('beta_per_s_se') };
}

function parseCsv(text) {
  const rows = [];
  let row = [], cell = '', q = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (q) {
      if (c === '"' && text[i + 1] === '"') { cell += '"'; i++; } else if (c === '"') q = false; else cell += c;
    } else if (c === '"') q = true;
    else if (c === ',') { row.push(cell); cell = ''; } else if (c === '\n') { row.push(cell.replace(/\r$/, '')); rows.push(row); row = []; cell = ''; } else cell += c;
  }
  if (cell || row.length) { row.push(cell); rows.push(row); }
  return rows;
}

async function downloadText(page, kind) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.locator(`#view-identify [data-export="${kind}"]`).click()]);
  return readFileSync(await dl.path(), 'utf8');
}

// ------------------------------------------------------------------ the sample

test('the Identification view of the sample: fits equal the CLI\'s, σ and β near the truth, warnings, charts, exports, controls re-run in the worker', { timeout: 400000 }, async () => {
  const file = path.join(tmp, 'sample.nmea');
  writeFileSync(file, cli(SAMPLE_ARGS));
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.evaluate(() => { delete document.body.dataset.state; });
    await page.getByRole('button', { name: 'Try the sample' }).click();
    await page.waitForFunction(() => ['done', 'error'].includes(document.body.dataset.state), null, { timeout: 200000 });
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'done', await page.locator('#alerts').innerText());

    // The view computes when its tab is opened, in the worker.
    await page.getByRole('tab', { name: 'Identification' }).click();
    if (await waitForView(page, 'identify') !== 'done') assert.fail((await page.locator('#view-identify').innerText()).slice(0, 600));
    let out = await outputs(page);

    // Defaults: the CLI's defaults (auto model, auto floor, auto segments, seed 0).
    const cliDefault = analyzeCli(file);
    checkAgainstCli(out, cliDefault, 'sample, defaults');
    for (const axis of AXES) {
      assert.ok(['gm1', 'gm2'].includes(out.get(`fit.${axis}.selected`)), `${axis}: a model is selected`);
      const z = zScores(out, axis);
      const flagged = warningsShown(out, axis).some((w) => w.code === 'plateau_not_seen');
      assert.ok((Math.abs(z.sigma) <= 3 && Math.abs(z.beta) <= 3) || flagged,
        `${axis}: σ ${z.sigma.toFixed(2)} se and β ${z.beta.toFixed(2)} se from the truth, and no warning says β is unreliable`);
    }

    // The warnings are shown prominently, per axis, with the card of that axis.
    for (const axis of AXES) {
      const n = out.get(`fit.${axis}.n_warnings`);
      const box = page.locator(`#view-identify .id-axis[data-axis="${axis}"] .id-warnings li`);
      assert.equal(await box.count(), n, `${axis}: ${n} warnings listed in its card`);
    }

    // Table 1's forms carry the numbers.
    const north = await page.locator('#view-identify .id-axis[data-axis="north"]').innerText();
    assert.match(north, /G\(s\) = \u221a\(2\u03c3\u00b2\u03b2\)\/\(s \+ \u03b2\)\s+[\d.]+ \/ \(s \+ [\d.]+\)/, 'G(s) of the first order with numbers');
    assert.match(north, /S\(\u03c9\) = \(a\u00b2\u03c9\u00b2 \+ b\u00b2\)/, 'the second-order S(ω)');
    assert.match(north, /eq\. 12 gain/, 'the paper\'s eq. 12 gain beside the exact one');

    // Charts: the PSD, the simulation and its autocorrelation per axis, the Bode diagram.
    await page.waitForTimeout(300);
    for (const axis of AXES) {
      for (const chart of ['psd', 'sim', 'acf']) {
        const c = await canvasStats(page, `#view-identify [data-chart="${chart}-${axis}"]`);
        assert.equal(c.length, 1, `${chart} chart of ${axis}`);
        assert.ok(c[0].width > 200 && c[0].height > 150 && c[0].coloured > 500, `${chart} chart of ${axis} has drawn curves (${JSON.stringify(c[0])})`);
      }
    }
    for (const chart of ['bode-magnitude', 'bode-phase']) {
      const c = await canvasStats(page, `#view-identify [data-chart="${chart}"]`);
      assert.equal(c.length, 1, chart);
      assert.ok(c[0].coloured > 500, `${chart} has curves (${c[0].coloured})`);
    }
    const label = () => page.locator('#view-identify [data-out="fit.north.density"]').innerText();
    assert.equal(await label(), 'S(ω), two-sided, m²/(rad/s)');
    await selectIn(page, 'id-density', 'one');
    assert.equal(await label(), 'P(f), one-sided, m²/Hz');
    assert.ok((await canvasStats(page, '#view-identify [data-chart="psd-north"]'))[0].coloured > 500, 'the PSD is redrawn per Hz');
    await selectIn(page, 'id-density', 'two');

    // Velocity: band-limited white on both horizontal axes (the sample has no vertical velocity).
    for (const axis of ['north', 'east']) {
      assert.equal(out.get(`velocity.${axis}.flat`), 'true', `${axis} velocity is flat`);
      const s = out.get(`velocity.${axis}.sigma`);
      assert.ok(Math.abs(s - 0.03) < 0.002, `${axis} velocity σ ${s} near the simulated 0.03 m/s`);
    }
    assert.equal(out.has('velocity.up.sigma'), false, 'no vertical velocity row');

    // Exports: a CSV row per axis and the JSON, both with the displayed full-precision values.
    const rows = parseCsv(await downloadText(page, 'csv'));
    const head = rows[0];
    assert.deepEqual(rows.slice(1).map((r) => r[head.indexOf('axis')]), AXES, 'a CSV row per axis');
    for (const r of rows.slice(1)) {
      assert.equal(r.length, head.length, 'every CSV row has every column');
      const axis = r[head.indexOf('axis')];
      for (const [col, key] of [['gm1_sigma_m', 'gm1.sigma_m'], ['gm1_beta_per_s', 'gm1.beta_per_s'], ['gm1_beta_per_s_se', 'gm1.beta_per_s_se'], ['gm1_discrete_psi', 'gm1.discrete.psi']]) {
        assert.equal(Number(r[head.indexOf(col)]), out.get(`fit.${axis}.${key}`), `CSV ${axis} ${col}`);
      }
      assert.equal(r[head.indexOf('selected')], out.get(`fit.${axis}.selected`), `CSV ${axis} selected`);
      assert.equal(r[head.indexOf('warnings')], warningsShown(out, axis).map((w) => w.message).join(' | '), `CSV ${axis} warnings`);
    }
    const json = JSON.parse(await downloadText(page, 'json'));
    for (const axis of AXES) {
      assert.equal(json.fits[axis].gm1.sigma_m, out.get(`fit.${axis}.gm1.sigma_m`), `JSON ${axis} σ`);
      assert.equal(json.fits[axis].gm1.beta_per_s_se, out.get(`fit.${axis}.gm1.beta_per_s_se`), `JSON ${axis} se(β)`);
      assert.deepEqual(codeAndMessage(json.fits[axis].warnings), warningsShown(out, axis), `JSON ${axis} warnings`);
    }

    // Longer segments (32 768 samples, 9.1 h): recomputed in the worker; equal to the CLI's with
    // --nperseg 32768, and now every axis within 3 standard errors of the truth.
    await recompute(page, 'identify', () => selectIn(page, 'id-nperseg', 32768));
    out = await outputs(page);
    checkAgainstCli(out, analyzeCli(file, '--nperseg', '32768'), 'sample, nperseg 32768');
    for (const axis of AXES) {
      const z = zScores(out, axis);
      assert.ok(Math.abs(z.sigma) <= 3, `${axis}: σ ${out.get(`fit.${axis}.gm1.sigma_m`)} is ${z.sigma.toFixed(2)} se from ${TRUTH[axis].sigma}`);
      assert.ok(Math.abs(z.beta) <= 3, `${axis}: β ${out.get(`fit.${axis}.gm1.beta_per_s`)} is ${z.beta.toFixed(2)} se from ${TRUTH[axis].beta}`);
    }

    // Another seed: the simulation changes and still equals the CLI's with that seed.
    const before = out.get('sim.north.sd_simulated');
    await recompute(page, 'identify', () => page.locator('#id-seed').fill('7'));
    out = await outputs(page);
    assert.deepEqual(AXES.map((a) => out.get(`sim.${a}.seed`)), [7, 8, 9], 'the seed (+1 per axis, as the core does)');
    assert.notEqual(out.get('sim.north.sd_simulated'), before, 'another simulation');
    checkAgainstCli(out, analyzeCli(file, '--nperseg', '32768', '--seed', '7'), 'sample, nperseg 32768, seed 7');

    // The first order asked for, with a white floor: selected everywhere.
    await recompute(page, 'identify', () => selectIn(page, 'id-model', 'gm1'));
    await recompute(page, 'identify', () => selectIn(page, 'id-white', 'yes'));
    out = await outputs(page);
    checkAgainstCli(out, analyzeCli(file, '--nperseg', '32768', '--seed', '7', '--model', 'gm1', '--white', 'yes'), 'sample, gm1 with white floor');
    for (const axis of AXES) assert.equal(out.get(`fit.${axis}.selected`), 'gm1', `${axis}: the first order, as asked`);
    const final = await canvasStats(page, '#view-identify');
    assert.ok(final.length >= 11 && final.every((c) => c.coloured > 200), `every chart drawn after recomputing (${final.length})`);
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

test('the Identification view before any log invites to load one and computes nothing', { timeout: 60000 }, async () => {
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.getByRole('tab', { name: 'Identification' }).click();
    assert.match(await page.locator('#view-identify').innerText(), /No log yet/);
    assert.equal(await page.locator('#view-identify .uplot').count(), 0);
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

// ------------------------------------------------------------------ real logs

test('a mixed-rate log (10 Hz RMC, 1 Hz GGA heights): each axis identified and simulated at its own interval, equal to gpsnoise analyze --json', { timeout: 300000 }, async () => {
  const file = path.join(ROOT, 'tests', 'data', 'logs', 'sim_10hz_rmc_1hz_gga.nmea');
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.getByRole('tab', { name: 'Identification' }).click();
    assert.equal(await openLogIn(page, 'identify', file), 'done');
    const out = await outputs(page);
    // Everything shown is the page's core's, exactly (its own run in node) ...
    checkAgainstCli(out, await analyzeWasm(file), 'mixed-rate (the page\'s core)', { strict: true });
    // ... and the CLI's to the wasm/native tolerance: the fixture's first-order models are
    // determined (65–200 time constants). Its second-order fits are not (the data are first
    // order): on their flat objective the native and wasm searches stop at different points, so
    // they are compared with the page's own core above only.
    const c = analyzeCli(file);
    for (const axis of AXES) {
      const g2 = c.fits[axis]?.gm2;
      if (g2 && GM2_PARAMS.some((k) => undetermined(g2[k], g2[`${k}_se`]))) delete c.fits[axis].gm2;
    }
    checkAgainstCli(out, c, 'mixed-rate', { rel: REL_FIT });
    for (const axis of AXES) {
      const p = JSON.parse(cli(['psd', file, '--axis', axis, '--json']));
      assert.equal(out.get(`sim.${axis}.dt_s`), p.dt_s, `${axis}: simulated at the axis' own interval`);
      assert.equal(out.get(`sim.${axis}.n`), p.n_samples, `${axis}: over the axis' grid`);
    }
    assert.equal(out.get('sim.up.dt_s'), 1, 'the heights every second');
    assert.equal(out.get('sim.north.dt_s'), 0.1, 'the horizontal positions every 0.1 s');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

test('a real log (u-blox F9K, 29 min at 1 Hz): results and their warnings as the CLI gives them; every committed log opens without error', { timeout: 400000 }, async () => {
  const dir = path.join(ROOT, 'tests', 'data', 'logs');
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.getByRole('tab', { name: 'Identification' }).click();
    const real = path.join(dir, 'google_MTV_ublox-F9K_20200206.nmea');
    assert.equal(await openLogIn(page, 'identify', real), 'done');
    const out = await outputs(page);
    const cliReal = analyzeCli(real);
    checkAgainstCli(out, cliReal, 'F9K');
    for (const axis of AXES) {
      assert.ok(cliReal.fits[axis], `the CLI fits ${axis}`);
      assert.ok(out.get(`fit.${axis}.n_warnings`) > 0, `${axis}: a 29-minute log gets warnings`);
      assert.equal(await page.locator(`#view-identify .id-axis[data-axis="${axis}"] .id-warnings li`).count(), cliReal.fits[axis].warnings.length);
    }
    assert.ok((await canvasStats(page, '#view-identify [data-chart="psd-north"]'))[0].coloured > 500, 'its PSD is drawn');

    // Every committed log: done, never an error state; each axis the CLI has is shown with its
    // selected model and its warnings, or its error.
    let fitted = 0;
    for (const name of readdirSync(dir).sort()) {
      const f = path.join(dir, name);
      const state = await openLogIn(page, 'identify', f);
      const text = await page.locator('#view-identify').innerText();
      assert.equal(state, 'done', `${name}: ${text.slice(0, 400)}`);
      if (/Nothing to identify/.test(text)) continue;
      const o = await outputs(page);
      // Most of these fits sit on bounds or on flat objectives, where the native and the wasm build
      // stop at different points (and can then choose another model): every number and warning
      // against the page's own core run here; against the CLI, the first-order fit's warnings
      // (numbers masked; see sameWarnings), taken from that core run, which equals the page's and
      // says which fit each warning is about.
      const w = await analyzeWasm(f);
      checkAgainstCli(o, w, name, { strict: true });
      const c = analyzeCli(f);
      for (const axis of AXES) {
        if (c.fits[axis]) {
          assert.ok(o.has(`fit.${axis}.selected`), `${name} ${axis}: shown`);
          if (o.get(`fit.${axis}.selected`) === (c.fits[axis].selected ?? '')) {
            sameWarnings(w.fits[axis].warnings, c.fits[axis].warnings, `${name} ${axis}`, { loose: true });
          }
          if (w.fits[axis]?.selected) fitted++;
        } else if (c.errors[axis]) {
          assert.equal(o.get(`errors.${axis}`), c.errors[axis], `${name} ${axis}: the error is shown`);
        }
      }
    }
    assert.ok(fitted >= 10, `models were fitted on several committed logs (${fitted} axes)`);
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});
