// Browser tests of the Spectra and Planner views: node --test tests/e2e/
//
// Same needs as page.test.mjs: site/ assembled by scripts/build-site.sh (run here first unless
// SKIP_BUILD=1), playwright-core from node_modules and a system Chromium (`command -v chromium`,
// or CHROMIUM=/path). Never downloads a browser.
//
// What is checked against what (never against the page's own arithmetic):
// - segment counts, samples used, ε_r and the equivalent degrees of freedom against the
//   formulas, computed here: K = ⌊(n − L)/S⌋ + 1 per run, S = L − ⌊overlap·L⌋, ε_r = 1/√K,
//   ν = 2K²/(K + 2Σ_{m=1}^{K−1}(K − m)ρ(m)²) with ρ(m) the window's overlap correlation
//   (Percival & Walden eq. 292b, the periodic Hann window of scipy);
// - Parseval: one rectangular segment over the whole day, mean removed, integrates to
//   (n − 1)/n times the variance of the Log view's standard deviation (itself equal to the CLI's,
//   page.test.mjs);
// - the one-sided per-Hz density is twice the two-sided per-rad/s one at interior bins, at
//   f = ω/2π, and the labels say which is shown;
// - the planner against eq. 4–6 written out here, and the β planner against the Cramér–Rao bound.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { ROOT, startSiteAndBrowser, openPage, openLogIn, assertClean, waitForView, recompute, outputs, canvasStats, selectIn } from './harness.mjs';

const N_SAMPLE = 86400; // the sample: 24 h at 1 Hz, no gaps
const POSITION = ['north_m', 'east_m', 'up_m'];
const VELOCITY = ['vel_north_mps', 'vel_east_mps']; // the sample has no vertical velocity

startSiteAndBrowser();

function close(got, want, rel, what) {
  assert.ok(Number.isFinite(got), `${what}: shown ${got}`);
  assert.ok(Math.abs(got - want) <= rel * Math.abs(want), `${what}: shown ${got}, expected ${want} (relative difference ${Math.abs(got - want) / Math.abs(want)})`);
}

/** The periodic ("DFT-even") Hann window of length L, or a rectangular one. */
const windowOf = (name, L) => Float64Array.from({ length: L }, (_, n) => (name === 'hann' ? 0.5 - 0.5 * Math.cos((2 * Math.PI * n) / L) : 1));

/** Segments and equivalent degrees of freedom of Welch's average over one run of n samples. */
function welchExpect(n, L, overlap, win) {
  const noverlap = Math.floor(overlap * L);
  const step = L - noverlap;
  const K = Math.floor((n - L) / step) + 1;
  const w = windowOf(win, L);
  let ww = 0;
  for (const v of w) ww += v * v;
  let corr = 0;
  for (let m = 1; m < K; m++) {
    const shift = m * step;
    if (shift >= L) break;
    let s = 0;
    for (let i = 0; i + shift < L; i++) s += w[i] * w[i + shift];
    corr += (K - m) * (s / ww) ** 2;
  }
  return { noverlap, step, K, used: (K - 1) * step + L, dof: (2 * K * K) / (K + 2 * corr), eps_r: 1 / Math.sqrt(K) };
}

function checkSegments(out, key, { n = N_SAMPLE, overlap, win }) {
  const base = `psd.${key}`;
  const L = out.get(`${base}.nperseg`);
  assert.ok(Number.isInteger(L) && L >= 16 && L <= n, `${base}.nperseg = ${L}`);
  const e = welchExpect(n, L, overlap, win);
  assert.equal(out.get(`${base}.noverlap`), e.noverlap, `${base}.noverlap = ⌊${overlap}·${L}⌋`);
  assert.equal(out.get(`${base}.n_runs`), 1, `${base}: the sample has no gaps, one run`);
  assert.equal(out.get(`${base}.n_segments`), e.K, `${base}.n_segments = ⌊(n − L)/S⌋ + 1`);
  assert.equal(out.get(`${base}.n_samples_used`), e.used, `${base}.n_samples_used`);
  close(out.get(`${base}.eps_r`), e.eps_r, 1e-12, `${base}.eps_r = 1/√n_d`);
  close(out.get(`${base}.dof`), e.dof, 1e-9, `${base}.dof (Percival & Walden 292b)`);
  return { L, ...e };
}

// ------------------------------------------------------------------ Spectra

test('the Spectra view of the sample: PSD, Allan and autocorrelation charts; segments, dof, ε_r and Parseval as the formulas say; units; recomputation in the worker', { timeout: 400000 }, async () => {
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.evaluate(() => { delete document.body.dataset.state; });
    await page.getByRole('button', { name: 'Try the sample' }).click();
    await page.waitForFunction(() => ['done', 'error'].includes(document.body.dataset.state), null, { timeout: 200000 });
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'done', await page.locator('#alerts').innerText());
    // The Log view's standard deviations (equal to the CLI's, page.test.mjs) for Parseval below.
    const std = {};
    for (const [key, field] of [['north_m', 'position.north.std_m'], ['east_m', 'position.east.std_m'], ['up_m', 'position.up.std_m'],
      ['vel_north_mps', 'velocity.north.std_mps'], ['vel_east_mps', 'velocity.east.std_mps']]) {
      std[key] = Number(await page.getAttribute(`[data-field="${field}"]`, 'data-value'));
      assert.ok(std[key] > 0, field);
    }

    // Spectra computes when its tab is opened, in the worker.
    await page.getByRole('tab', { name: 'Spectra' }).click();
    if (await waitForView(page, 'spectra') !== 'done') assert.fail(await page.locator('#view-spectra .spectra-status').innerText());

    // Charts: PSD (position, velocity), Allan (2), autocorrelation (2), all drawn with data.
    await page.waitForTimeout(300);
    const canvases = await canvasStats(page, '#view-spectra');
    assert.ok(canvases.length >= 6, `six charts (got ${canvases.length})`);
    for (const [i, c] of canvases.entries()) {
      assert.ok(c.width > 200 && c.height > 150, `chart ${i} has a size (${c.width}x${c.height})`);
      assert.ok(c.coloured > 200, `chart ${i} has drawn curves (${c.coloured} coloured pixels)`);
    }
    const psdCanvases = await canvasStats(page, '#view-spectra .psd-charts');
    assert.ok(psdCanvases.length >= 2 && psdCanvases.every((c) => c.coloured > 1000), 'both PSD charts are drawn');

    // Default options: auto segment length (a power of two), Hann, 50 % overlap.
    let out = await outputs(page, 'spectra');
    for (const key of [...POSITION, ...VELOCITY]) {
      const { L } = checkSegments(out, key, { overlap: 0.5, win: 'hann' });
      assert.equal(L & (L - 1), 0, `${key}: auto nperseg ${L} is a power of two`);
      assert.ok(out.get(`psd.${key}.n_segments`) >= 8, `${key}: auto gives at least 8 segments`);
    }
    assert.equal(out.has('psd.vel_up_mps.n_segments'), false, 'no row for the vertical velocity the sample does not have');

    // Two-sided per rad/s, then one-sided per Hz: the labels say which; the density doubles.
    const label = (kind) => page.locator(`#view-spectra [data-out="psd.${kind}.density"]`).innerText();
    assert.equal(await label('position'), 'S(ω), two-sided, m²/(rad/s)');
    assert.equal(await label('velocity'), 'S(ω), two-sided, (m/s)²/(rad/s)');
    const two = out;
    await selectIn(page, 'sp-density', 'one');
    assert.equal(await label('position'), 'P(f), one-sided, m²/Hz');
    assert.equal(await label('velocity'), 'P(f), one-sided, (m/s)²/Hz');
    out = await outputs(page, 'spectra');
    for (const key of [...POSITION, ...VELOCITY]) {
      close(out.get(`psd.${key}.first_x`), two.get(`psd.${key}.first_x`) / (2 * Math.PI), 1e-12, `${key}: f₁ = ω₁/2π`);
      close(out.get(`psd.${key}.first_density`), 2 * two.get(`psd.${key}.first_density`), 1e-12, `${key}: P(f₁) = 2·S(ω₁)`);
      assert.equal(out.get(`psd.${key}.n_segments`), two.get(`psd.${key}.n_segments`), 'the units do not change the estimate');
    }
    assert.ok((await canvasStats(page, '#view-spectra .psd-charts')).every((c) => c.coloured > 1000), 'the PSD charts are redrawn');
    await selectIn(page, 'sp-density', 'two');

    // Rectangular window: recomputed in the worker (running → done); ρ(1) = ½ at 50 % overlap.
    await recompute(page, 'spectra', () => selectIn(page, 'sp-window', 'rect'));
    out = await outputs(page, 'spectra');
    for (const key of POSITION) checkSegments(out, key, { overlap: 0.5, win: 'rect' });

    // A fixed segment length and 25 % overlap.
    await recompute(page, 'spectra', () => selectIn(page, 'sp-nperseg', 4096));
    await recompute(page, 'spectra', () => selectIn(page, 'sp-overlap', 0.25));
    out = await outputs(page, 'spectra');
    for (const key of [...POSITION, ...VELOCITY]) {
      const { L, K } = checkSegments(out, key, { overlap: 0.25, win: 'rect' });
      assert.equal(L, 4096);
      assert.equal(K, Math.floor((N_SAMPLE - 4096) / 3072) + 1);
    }

    // Bartlett: rectangular, no overlap: independent segments, dof = 2K exactly.
    await recompute(page, 'spectra', () => selectIn(page, 'sp-overlap', 0));
    out = await outputs(page, 'spectra');
    for (const key of POSITION) {
      const { K } = checkSegments(out, key, { overlap: 0, win: 'rect' });
      assert.equal(out.get(`psd.${key}.dof`), 2 * K, `${key}: Bartlett dof = 2·n_d`);
    }

    // By number of segments: one segment over the whole day. Parseval: the integral of the
    // density is the mean square about the mean, (n − 1)/n · std².
    await recompute(page, 'spectra', () => selectIn(page, 'sp-segmode', 'count'));
    await recompute(page, 'spectra', () => page.locator('#sp-count').fill('1'));
    out = await outputs(page, 'spectra');
    for (const key of [...POSITION, ...VELOCITY]) {
      assert.equal(out.get(`psd.${key}.nperseg`), N_SAMPLE, `${key}: one segment of the whole day`);
      checkSegments(out, key, { overlap: 0, win: 'rect' });
      close(out.get(`psd.${key}.integral`), (std[key] ** 2 * (N_SAMPLE - 1)) / N_SAMPLE, 1e-9, `${key}: Parseval, ∫PSD = (n−1)/n·std²`);
    }

    // Welch (Hann, 50 %, 8 segments at least): the integral is the mean windowed segment
    // variance: below the day's variance (the lowest frequencies are cut), but most of it.
    await selectIn(page, 'sp-window', 'hann');
    await selectIn(page, 'sp-overlap', 0.5);
    await recompute(page, 'spectra', () => page.locator('#sp-count').fill('8'));
    out = await outputs(page, 'spectra');
    for (const key of [...POSITION, ...VELOCITY]) {
      const { K } = checkSegments(out, key, { overlap: 0.5, win: 'hann' });
      assert.ok(K >= 8, `${key}: at least the 8 segments asked for (${K})`);
      const ratio = out.get(`psd.${key}.integral`) / std[key] ** 2;
      assert.ok(ratio > 0.7 && ratio < 1.1, `${key}: ∫PSD / variance = ${ratio}`);
    }
    const final = await canvasStats(page, '#view-spectra');
    assert.ok(final.length >= 6 && final.every((c) => c.coloured > 200), 'charts drawn after recomputing');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

test('the Spectra view before any log invites to load one and computes nothing', { timeout: 60000 }, async () => {
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.getByRole('tab', { name: 'Spectra' }).click();
    assert.match(await page.locator('#view-spectra').innerText(), /No log yet/);
    assert.equal(await page.locator('#view-spectra .uplot').count(), 0);
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

test('every committed log opens in the Spectra view without error; gaps split the series into runs (gaps + 1)', { timeout: 300000 }, async () => {
  const dir = path.join(ROOT, 'tests', 'data', 'logs');
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.getByRole('tab', { name: 'Spectra' }).click();
    let withGaps = 0;
    for (const name of readdirSync(dir).sort()) {
      const state = await openLogIn(page, 'spectra', path.join(dir, name));
      const text = await page.locator('#view-spectra').innerText();
      assert.equal(state, 'done', `${name}: ${text.slice(0, 400)}`);
      if (/Nothing to analyse/.test(text)) continue; // a few epochs only: said so, nothing drawn
      const gaps = Number(await page.getAttribute('[data-field="gaps.count"]', 'data-value'));
      const out = await outputs(page, 'spectra');
      for (const key of ['north_m', 'east_m']) assert.equal(out.get(`psd.${key}.n_runs`), gaps + 1, `${name}: ${key} runs = gaps + 1`);
      if (gaps > 0) withGaps++;
      assert.ok((await canvasStats(page, '#view-spectra .psd-charts')).length >= 1, `${name}: a PSD chart`);
    }
    assert.ok(withGaps >= 3, `logs with gaps were among them (${withGaps})`);
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

// A log whose heights come more slowly than its horizontal positions (10 Hz RMC, 1 Hz GGA: the
// simulator's --gga-rate), as real receivers write them. Every axis is put on its own grid by the
// core (the worker calls axisOnGrid, the CLI axis_on_grid): the page's numbers equal the CLI's.
const MIXED = path.join(ROOT, 'tests', 'data', 'logs', 'sim_10hz_rmc_1hz_gga.nmea');
const CLI = path.join(ROOT, 'target', 'release', 'gpsnoise');
const cliJson = (...args) => {
  const r = spawnSync(CLI, [...args, '--json'], { encoding: 'utf8', maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`gpsnoise ${args.join(' ')} failed (${r.status}): ${r.stderr} (build it: bash scripts/build.sh)`);
  return JSON.parse(r.stdout);
};
// wasm and native agree to about 1e-9 relative (different sin/cos/exp), counts exactly.
const REL = 1e-9;

test('a mixed-rate log (10 Hz RMC, 1 Hz GGA heights): every axis\' PSD, Allan deviation and autocorrelation on its own grid, equal to gpsnoise psd/allan --json', { timeout: 300000 }, async () => {
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.getByRole('tab', { name: 'Spectra' }).click();
    assert.equal(await openLogIn(page, 'spectra', MIXED), 'done', (await page.locator('#view-spectra').innerText()).slice(0, 400));
    const out = await outputs(page, 'spectra');
    const axes = { north_m: 'north', east_m: 'east', up_m: 'up', vel_north_mps: 'vel-north', vel_east_mps: 'vel-east' };
    for (const [key, axis] of Object.entries(axes)) {
      const p = cliJson('psd', MIXED, '--axis', axis);
      const { allan: a, acf: c } = cliJson('allan', MIXED, '--axis', axis, '--acf');
      const tag = `${axis}`;
      assert.equal(out.get(`psd.${key}.dt_s`), p.dt_s, `${tag}: the PSD's grid interval`);
      for (const k of ['n_segments', 'nperseg', 'noverlap', 'n_samples_used', 'n_runs']) assert.equal(out.get(`psd.${key}.${k}`), p[k], `${tag}: psd ${k}`);
      for (const k of ['dof', 'eps_r', 'integral', 'variance']) close(out.get(`psd.${key}.${k}`), p[k], REL, `${tag}: psd ${k}`);
      close(out.get(`psd.${key}.first_density`), p.psd[1], REL, `${tag}: S(ω₁)`);
      assert.equal(out.get(`allan.${key}.dt_s`), a.dt_s, `${tag}: the Allan deviation's grid interval`);
      assert.equal(out.get(`allan.${key}.n_tau`), a.tau_s.length, `${tag}: Allan τ values`);
      close(out.get(`allan.${key}.tau_last_s`), a.tau_s.at(-1), REL, `${tag}: longest τ`);
      close(out.get(`allan.${key}.adev_first`), a.adev[0], REL, `${tag}: σ_A at the shortest τ`);
      close(out.get(`allan.${key}.adev_last`), a.adev.at(-1), REL, `${tag}: σ_A at the longest τ`);
      assert.equal(out.get(`acf.${key}.dt_s`), c.dt_s, `${tag}: the autocorrelation's lag step`);
      assert.equal(out.get(`acf.${key}.n`), c.n, `${tag}: samples in the autocorrelation`);
      assert.equal(out.get(`acf.${key}.n_lags`), c.lag_s.length, `${tag}: lags`);
      close(out.get(`acf.${key}.acf_1`), c.acf[1], REL, `${tag}: ρ at the first lag`);
      close(out.get(`acf.${key}.band95`), c.band95, REL, `${tag}: the white-noise band`);
    }
    // The heights come every second, the horizontal positions every 0.1 s.
    assert.deepEqual(['north_m', 'east_m', 'up_m'].map((k) => out.get(`psd.${k}.dt_s`)), [0.1, 0.1, 1], 'each axis on its own interval');
    assert.ok(out.get('acf.up_m.acf_1') > 0.5, `the Up error is correlated from one second to the next, not a comb (ρ₁ = ${out.get('acf.up_m.acf_1')})`);
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

// ------------------------------------------------------------------ Planner

test('the Planner: eq. 4–6 for β = 0.0023, ε_b = 0.01, ε_r = 0.2; Table 2 against the paper\'s 45 min; Fig. 1; the β planner and its Monte Carlo check', { timeout: 300000 }, async () => {
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.getByRole('tab', { name: 'Planner' }).click();
    assert.equal(await waitForView(page, 'planner'), 'done');

    const beta = 0.0023, epsB = 0.01, epsR = 0.2;
    await recompute(page, 'planner', () => page.locator('#pl-beta').fill(String(beta)));
    let out = await outputs(page, 'planner');
    // At ω = 0: SR(0) = −2/β², W = √(24 ε_b/|SR|), segment 2π/W, n_d = 1/ε_r², T_r = n_d·2π/W.
    const sr0 = 2 / beta ** 2;
    const W0 = Math.sqrt((24 * epsB) / sr0);
    close(out.get('plan.sr_s2'), -sr0, 1e-12, 'SR(0) = −2/β²');
    close(out.get('plan.W_rad_s'), W0, 1e-12, 'W = √(24ε_b/|SR(0)|)');
    close(out.get('plan.segment_s'), (2 * Math.PI) / W0, 1e-12, 'segment = 2π/W');
    assert.equal(out.get('plan.n_segments'), Math.round(1 / epsR ** 2), 'n_d = 1/ε_r² = 25');
    assert.equal(out.get('plan.n_segments'), 25);
    close(out.get('plan.record_s'), (25 * 2 * Math.PI) / W0, 1e-12, 'T_r = n_d·2π/W');
    assert.match(await page.locator('#view-planner [data-out="plan.record_s"]').innerText(), /days/, 'T_r is written in days');

    // At the peak: ω_s = √15·β/3, SR = 9/(8β²).
    await recompute(page, 'planner', () => selectIn(page, 'pl-at', 'peak'));
    out = await outputs(page, 'planner');
    const srPeak = 9 / (8 * beta ** 2);
    close(out.get('plan.omega_at_rad_s'), (Math.sqrt(15) * beta) / 3, 1e-9, 'ω_s = √15/(3T)');
    close(out.get('plan.sr_s2'), srPeak, 1e-9, 'SR(ω_s) = 9T²/8');
    close(out.get('plan.record_s'), (25 * 2 * Math.PI) / Math.sqrt((24 * epsB) / srPeak), 1e-9, 'T_r at the peak');

    // The time constant instead of β gives the same plan.
    await selectIn(page, 'pl-given', 'tc');
    await recompute(page, 'planner', () => page.locator('#pl-tc').fill(String(1 / beta)));
    close((await outputs(page, 'planner')).get('plan.record_s'), (25 * 2 * Math.PI) / Math.sqrt((24 * epsB) / srPeak), 1e-9, 'T_r from T = 1/β');

    // The paper's "45 minutes" against Table 2's β: tens of hours.
    for (const [axis, b] of [['north', 0.0023], ['east', 0.0020], ['up', 0.0016]]) {
      const tr = (25 * 2 * Math.PI) / Math.sqrt((24 * 0.01 * b * b) / 2);
      close(out.get(`paper.zero.${axis}.record_s`), tr, 1e-12, `Table 2 ${axis}: T_r at ω = 0`);
      assert.ok(tr > 40 * 3600, `${axis}: more than 40 h, not 45 min`);
    }
    assert.match(await page.locator('#view-planner').innerText(), /45 minutes does not follow/);

    // Fig. 1 (a)–(d).
    await page.waitForTimeout(300);
    const fig = await canvasStats(page, '#view-planner');
    assert.equal(fig.length, 4, 'Fig. 1 has four panels');
    for (const [i, c] of fig.entries()) assert.ok(c.coloured > 300, `Fig. 1 panel ${i} has curves (${c.coloured})`);

    // The β planner: Cramér–Rao sd(β̂)/β = √(2/(βT)) → T = 2/(β·acc²) (Δt → 0; at 1 s within 1 %).
    await page.locator('#pa-beta').fill('0.002');
    await recompute(page, 'planner', () => page.locator('#pa-acc').fill('10'));
    out = await outputs(page, 'planner');
    close(out.get('accuracy.record_s'), 2 / (0.002 * 0.01), 0.01, 'record length for 10 % on β');
    assert.equal(out.get('accuracy.bound'), 'cramer_rao');

    // Monte Carlo in the worker: its sd beside the bound (0.1 at that record length).
    await selectIn(page, 'pa-runs', 50);
    await recompute(page, 'planner', () => page.getByRole('button', { name: 'Run the Monte Carlo check' }).click());
    out = await outputs(page, 'planner');
    close(out.get('mc.bound_rel_sd'), 0.1, 1e-4, 'the bound at the planned record length (whole samples)');
    assert.equal(out.get('mc.runs'), 50);
    const sd = out.get('mc.rel_sd');
    assert.ok(sd > 0.05 && sd < 0.2, `Monte Carlo sd(β̂)/β = ${sd}, near the bound 0.1`);
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});
