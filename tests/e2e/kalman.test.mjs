// Browser tests of the Teaching and Filter views (issue 5): node --test tests/e2e/
//
// Same needs as page.test.mjs: site/ assembled by scripts/build-site.sh (run here first unless
// SKIP_BUILD=1), playwright-core from node_modules and a system Chromium (`command -v chromium`,
// or CHROMIUM=/path). Never downloads a browser.
//
// What is checked against what: the page's numbers (data-out / data-value) against the core's
// paperSim() and filterLog() called here, in Node, on pkg/ (the same wasm the page loads), with
// the options the page reports it used; the χ² verdicts against the band the core gives; the
// agreement of the hybrid, Bryson–Henrikson and augmented filters as the table shows it.

import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { ROOT, startSiteAndBrowser, openPage, assertClean, waitForView, recompute, outputs, canvasStats } from './harness.mjs';

const METHODS = ['hybrid', 'bryson-henrikson', 'augmented', 'naive', 'hybrid-printed', 'rts'];
const CORRECT = ['hybrid', 'bryson-henrikson', 'augmented', 'rts'];
const SAMPLE = { hours: 24, rate_hz: 1, seed: 1 }; // app.js's SAMPLE_PARAMS

let core; // pkg/gpsnoise.js, initialised

startSiteAndBrowser();

before(async () => {
  // The core in Node, from the site's own copy of the package (what the page runs).
  core = await import(pathToFileURL(path.join(ROOT, 'site', 'pkg', 'gpsnoise.js')).href);
  await core.default({ module_or_path: readFileSync(path.join(ROOT, 'site', 'pkg', 'gpsnoise_bg.wasm')) });
});

const shownText = (page, view, key) => page.locator(`#view-${view} [data-out="${key}"]`).innerText();

function same(got, want, what, rel = 1e-12) {
  if (want == null || (typeof want === 'number' && !Number.isFinite(want))) { assert.equal(got, '', `${what}: shown empty for ${want}`); return; }
  assert.ok(typeof got === 'number' && Number.isFinite(got), `${what}: shown ${JSON.stringify(got)}, core ${want}`);
  assert.ok(got === want || Math.abs(got - want) <= rel * Math.abs(want), `${what}: shown ${got}, core ${want}`);
}

/** The Teaching view's numbers against paperSim(options) computed here. */
function checkAgainstCore(out) {
  const options = JSON.parse(out.get('kf.options'));
  const s = core.paperSim(options);
  same(out.get('kf.nees_band95.low'), s.nees_band95[0], 'NEES band low');
  same(out.get('kf.nees_band95.high'), s.nees_band95[1], 'NEES band high');
  same(out.get('kf.mean_nees_band.low'), s.mean_nees_band95[0], 'mean-NEES band low');
  same(out.get('kf.mean_nees_band.high'), s.mean_nees_band95[1], 'mean-NEES band high');
  same(out.get('kf.nis_mean_band.low'), s.mean_nis_band95[0], 'mean-NIS band low');
  same(out.get('kf.nis_mean_band.high'), s.mean_nis_band95[1], 'mean-NIS band high');
  const byMethod = Object.fromEntries(s.runs.map((r) => [r.method, r]));
  assert.deepEqual(Object.keys(byMethod).sort(), [...METHODS].sort(), 'the core ran every filter and the smoother');
  const [lo, hi] = s.nees_band95;
  for (const m of METHODS) {
    const r = byMethod[m];
    const b = `kf.${m}`;
    for (const k of ['rms_p_m', 'rms_v_mps', 'rms_a_mps2', 'mean_nees', 'mean_nis', 'max_cond_innov']) same(out.get(`${b}.${k}`), r[k], `${b}.${k}`);
    same(out.get(`${b}.final_sd_p_m`), Math.sqrt(r.var_p[r.var_p.length - 1]), `${b}.final_sd_p_m`);
    let inside = 0;
    for (const v of r.nees) if (v >= lo && v <= hi) inside++;
    same(out.get(`${b}.nees_inside`), inside / r.nees.length, `${b}.nees_inside`);
    // The verdicts are the core's bands applied to the core's means.
    const [mlo, mhi] = s.mean_nees_band95;
    assert.equal(out.get(`${b}.nees_ok`), m === 'rts' ? '' : String(r.mean_nees >= mlo && r.mean_nees <= mhi), `${b}.nees_ok`);
    if (m !== 'hybrid') {
      const h = byMethod.hybrid;
      let mx = 0;
      for (let k = 0; k < h.p.length; k++) mx = Math.max(mx, Math.abs(r.p[k] - h.p[k]) / Math.sqrt(h.var_p[k]));
      same(out.get(`${b}.dev_p_sigma`), mx, `${b}.dev_p_sigma`, 1e-9);
    }
  }
  return { options, s, byMethod };
}

// ------------------------------------------------------------------ Teaching

test('the Teaching view: the paper\'s simulation with every filter, numbers equal to paperSim(), χ² verdicts, re-runs on a change, charts and the explanation', { timeout: 400000 }, async () => {
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.evaluate(() => { delete document.body.dataset.state; });
    await page.getByRole('tab', { name: 'Teaching' }).click();
    assert.equal(await waitForView(page, 'teaching'), 'done', await page.locator('#view-teaching .spectra-status').innerText());

    let out = await outputs(page, 'teaching');
    const { options, byMethod } = checkAgainstCore(out);
    // The defaults are the paper's section 4.
    assert.equal(options.seed, 1);
    assert.equal(options.steps, 20000);
    assert.equal(options.dt_s, 0.05);
    same(options.q, 0.001 ** 2, 'q = 0.001²', 1e-12);
    same(options.d, 0.01 ** 2, 'D = 0.01²', 1e-12);
    same(options.v, 0.03 ** 2, 'V = 0.03²', 1e-12);
    assert.equal(options.psi, 0.999925);

    // RMS and NEES/NIS for every method.
    for (const m of METHODS) {
      for (const k of ['rms_p_m', 'rms_v_mps', 'rms_a_mps2', 'mean_nees']) assert.ok(out.get(`kf.${m}.${k}`) > 0, `kf.${m}.${k} shown`);
      if (m !== 'rts') assert.ok(out.get(`kf.${m}.mean_nis`) > 0, `kf.${m}.mean_nis shown`);
    }
    // Hybrid = Bryson–Henrikson = augmented, to the precision shown.
    for (const k of ['rms_p_m', 'rms_v_mps', 'rms_a_mps2', 'mean_nees', 'mean_nis', 'final_sd_p_m']) {
      const texts = await Promise.all(['hybrid', 'bryson-henrikson', 'augmented'].map((m) => shownText(page, 'teaching', `kf.${m}.${k}`)));
      assert.ok(texts[0].length > 0 && texts.every((t) => t === texts[0]), `${k}: hybrid, Bryson–Henrikson and augmented show the same ${JSON.stringify(texts)}`);
    }
    assert.ok(out.get('kf.bryson-henrikson.dev_p_sigma') < 1e-6, 'Bryson–Henrikson equals the hybrid');
    assert.ok(out.get('kf.augmented.dev_p_sigma') < 1e-4, 'augmentation (ε small) equals the hybrid');
    // The χ² band: naive far outside, the correct filters inside, as shown and as the verdict says.
    const lo = out.get('kf.nees_band95.low'), hi = out.get('kf.nees_band95.high');
    assert.ok(lo > 0.2 && lo < 0.25 && hi > 9 && hi < 10, `χ²(3) 95 % band ${lo} – ${hi}`);
    const naive = out.get('kf.naive.mean_nees');
    assert.ok(naive > 10 * hi, `naive mean NEES ${naive} far above the band's upper end ${hi}`);
    assert.equal(out.get('kf.naive.nees_ok'), 'false');
    assert.equal((await shownText(page, 'teaching', 'kf.naive.nees_ok')).toLowerCase(), 'outside', 'the naive row says outside');
    // The band of a mean over the run (Monte Carlo of the exact filter) holds the exact filter's
    // expectation 3 and is far wider than χ²(3N)/N of N independent values (≈ 3 ± 0.04 here):
    // successive NEES values are correlated.
    const mlo = out.get('kf.mean_nees_band.low'), mhi = out.get('kf.mean_nees_band.high');
    assert.ok(mlo < 3 && mhi > 3 && mhi - mlo > 1, `mean-NEES band ${mlo} – ${mhi}`);
    for (const m of CORRECT) {
      const v = out.get(`kf.${m}.mean_nees`);
      assert.ok(v >= lo && v <= hi, `${m}: mean NEES ${v} inside ${lo} – ${hi}`);
      assert.ok(v >= mlo && v <= mhi, `${m}: mean NEES ${v} inside the band of a mean ${mlo} – ${mhi}`);
      assert.equal(out.get(`kf.${m}.nees_ok`), m === 'rts' ? '' : 'true', `${m} verdict (the smoother has none: the band is the filter's)`);
      assert.ok(out.get(`kf.${m}.nees_inside`) > 0.85, `${m}: most steps inside the band`);
    }
    assert.ok(out.get('kf.naive.nees_inside') < 0.05, 'naive: almost no step inside the band');
    // The printed R/S: the mean NIS is outside the band of a mean of N white χ²(2) values, the
    // hybrid's is inside; its estimate is off by a visible fraction of σ.
    const nlo = out.get('kf.nis_mean_band.low'), nhi = out.get('kf.nis_mean_band.high');
    assert.ok(nlo < 2 && nhi > 2 && nhi - nlo < 0.1, `mean-NIS band ${nlo} – ${nhi}`);
    assert.equal(out.get('kf.hybrid.nis_ok'), 'true');
    assert.equal(out.get('kf.hybrid-printed.nis_ok'), 'false');
    assert.ok(byMethod['hybrid-printed'].mean_nis < nlo, 'the printed equations\' mean NIS is below the band');
    assert.ok(out.get('kf.hybrid-printed.dev_p_sigma') > 0.05, 'the printed equations move the estimate');

    // Charts: Fig. 4 (3), errors (3), gains (3), NEES (1), all drawn.
    await page.waitForTimeout(300);
    const canvases = await canvasStats(page, '#view-teaching');
    assert.equal(canvases.length, 10, 'ten charts');
    for (const [i, c] of canvases.entries()) {
      assert.ok(c.width > 200 && c.height > 150, `chart ${i} has a size`);
      assert.ok(c.coloured > 300, `chart ${i} has drawn curves (${c.coloured} coloured pixels)`);
    }
    // Showing a hidden filter in the charts does not re-run anything.
    await page.locator('#view-teaching input[name="tv-method"][value="augmented"]').check();
    assert.equal(await page.evaluate(() => document.querySelector('#view-teaching').dataset.state), 'done');

    // The explanation, with the errata.
    const text = await page.locator('#view-teaching').innerText();
    for (const s of ['y(k) = [z', 'H = C', 'A Q', 'diag(0, D)', '(51) must read', 'HS + S', 'T²/2', 'zero-order-hold', 'counted twice', 'k = 0', 'ordinary update']) {
      assert.ok(text.includes(s), `the explanation mentions ${JSON.stringify(s)}`);
    }
    assert.equal(await page.locator('#view-teaching .mat').count() >= 3, true, 'matrices drawn in HTML');

    // A new seed re-runs in the worker and changes the numbers, still equal to paperSim().
    const before = out.get('kf.hybrid.rms_p_m');
    await recompute(page, 'teaching', () => page.locator('#tv-seed').fill('2'));
    out = await outputs(page, 'teaching');
    assert.equal(JSON.parse(out.get('kf.options')).seed, 2);
    assert.notEqual(out.get('kf.hybrid.rms_p_m'), before, 'the numbers changed');
    checkAgainstCore(out);

    // V by its number field, then Δt by its slider (β kept, Ψ moves).
    await recompute(page, 'teaching', () => page.locator('#tv-v').fill('0.0004'));
    out = await outputs(page, 'teaching');
    assert.equal(JSON.parse(out.get('kf.options')).v, 0.0004);
    checkAgainstCore(out);
    await recompute(page, 'teaching', () => page.locator('#tv-steps').fill('4000'));
    out = await outputs(page, 'teaching');
    assert.equal(JSON.parse(out.get('kf.options')).steps, 4000);
    checkAgainstCore(out);
    await recompute(page, 'teaching', () => page.locator('#tv-dt-range').evaluate((el) => {
      el.value = '-1';
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }));
    out = await outputs(page, 'teaching');
    const o = JSON.parse(out.get('kf.options'));
    assert.equal(o.dt_s, 0.1);
    same(-Math.log(o.psi) / o.dt_s, -Math.log(0.999925) / 0.05, 'β kept when Δt moves', 1e-9);
    checkAgainstCore(out);

    // Ψ = 0: a white error; β is not left at its old value, and the line under the form says so.
    await recompute(page, 'teaching', () => page.locator('#tv-psi').fill('0'));
    assert.equal(await page.locator('#tv-beta').inputValue(), '', 'β is empty for Ψ = 0 (β = ∞)');
    assert.match(await page.locator('#tv-derived').innerText(), /Ψ = 0: β = ∞, the position error is white/);
    checkAgainstCore(await outputs(page, 'teaching'));

    // No filter ticked: the charts say why they show no filter.
    const boxes = page.locator('#view-teaching input[name="tv-method"]');
    assert.ok(await page.locator('#view-teaching .tv-none-shown').isHidden());
    for (let i = 0; i < await boxes.count(); i++) await boxes.nth(i).uncheck();
    assert.ok(await page.locator('#view-teaching .tv-none-shown').isVisible(), 'the notice shows with every filter unticked');
    await boxes.first().check();
    assert.ok(await page.locator('#view-teaching .tv-none-shown').isHidden());

    // A bad value: an error shown, nothing run.
    await page.locator('#tv-psi').fill('1.5');
    assert.match(await page.locator('#tv-error').innerText(), /Ψ must be/);
    await page.getByRole('button', { name: 'The paper\u2019s values' }).click();
    await waitForView(page, 'teaching');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

// ------------------------------------------------------------------ Filter

test('the Filter view on the sample: filtered and smoothed estimates with bands, the model used, RMS about the mean, equal to filterLog()', { timeout: 400000 }, async (t) => {
  if (typeof core.filterLog !== 'function') { t.skip('this build of the core has no filterLog() yet'); return; }
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.evaluate(() => { delete document.body.dataset.state; });
    await page.getByRole('button', { name: 'Try the sample' }).click();
    await page.waitForFunction(() => ['done', 'error'].includes(document.body.dataset.state), null, { timeout: 200000 });
    await page.getByRole('tab', { name: 'Filter' }).click();
    assert.equal(await waitForView(page, 'filter', 300000), 'done', await page.locator('#view-filter').innerText());
    const out = await outputs(page, 'filter');

    const bytes = core.simulateLog(SAMPLE);
    const r = core.filterLog(bytes, { ignore_checksums: false });
    const get = (o, k) => (o instanceof Map ? o.get(k) : o?.[k]);
    let axes = 0;
    for (const axis of ['north', 'east', 'up']) {
      const a = get(r.axes, axis);
      if (!a) { assert.equal(out.has(`filter.${axis}.model.sigma_m`), false, `${axis}: not shown`); continue; }
      axes++;
      const model = get(a, 'model');
      for (const k of ['sigma_m', 'beta_per_s', 'psi']) same(out.get(`filter.${axis}.model.${k}`), get(model, k), `${axis} model ${k}`);
      assert.equal(out.get(`filter.${axis}.model.source`), get(model, 'source'));
      const rms = get(a, 'rms');
      for (const [k, v] of rms instanceof Map ? rms.entries() : Object.entries(rms)) same(out.get(`filter.${axis}.rms.${k}`), v, `${axis} rms ${k}`, 1e-12);
    }
    assert.ok(axes >= 2, 'the sample has north and east at least');
    await page.waitForTimeout(300);
    const canvases = await canvasStats(page, '#view-filter');
    assert.ok(canvases.length >= axes, 'a chart per axis');
    for (const [i, c] of canvases.entries()) assert.ok(c.coloured > 300, `chart ${i} drawn (${c.coloured})`);
    assert.ok(await page.locator('#view-filter .xy-legend', { hasText: '\u00b1\u03c3' }).count() >= axes, 'the ±σ bands are in the keys');

    // An entered model re-runs and is reported as given.
    await recompute(page, 'filter', async () => {
      await page.locator('#fv-north-sigma').fill('4');
      await page.locator('#fv-north-beta').fill('0.002');
      await page.getByRole('button', { name: 'Filter with these values' }).click();
    });
    const o2 = await outputs(page, 'filter');
    same(o2.get('filter.north.model.sigma_m'), 4, 'entered σ');
    same(o2.get('filter.north.model.beta_per_s'), 0.002, 'entered β');
    assert.notEqual(o2.get('filter.north.model.source'), out.get('filter.north.model.source'));

    // A real log chosen as a file: the worker reads the File again for filterLog().
    const LOG = path.join(ROOT, 'tests', 'data', 'logs', 'gpsd_telit-he910.log');
    await page.evaluate(() => { delete document.body.dataset.state; });
    await page.setInputFiles('#file-input', LOG);
    await page.waitForFunction(() => ['done', 'error'].includes(document.body.dataset.state), null, { timeout: 120000 });
    assert.equal(await waitForView(page, 'filter'), 'done', await page.locator('#view-filter').innerText());
    const o3 = await outputs(page, 'filter');
    const rf = core.filterLog(new Uint8Array(readFileSync(LOG)), { ignore_checksums: false });
    let shown = 0;
    for (const axis of ['north', 'east', 'up']) {
      const a = get(rf.axes, axis);
      if (!a) continue;
      shown++;
      same(o3.get(`filter.${axis}.model.sigma_m`), get(get(a, 'model'), 'sigma_m'), `telit ${axis} σ`);
      same(o3.get(`filter.${axis}.rms.filtered_m`), get(get(a, 'rms'), 'filtered_m'), `telit ${axis} filtered RMS`);
      // The core's warnings, by code and message, in order (never matched by their text).
      const shownWarnings = await page.$$eval(`#view-filter [data-out^="filter.${axis}.warnings."]`, (els) => els.map((e) => ({ code: e.dataset.code, message: e.dataset.value })));
      assert.deepEqual(shownWarnings, Array.from(get(a, 'warnings') || [], (w) => ({ code: get(w, 'code'), message: get(w, 'message') })), `telit ${axis}: the warnings shown`);
    }
    assert.ok(shown >= 1, 'the telit log has a filtered axis');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});
