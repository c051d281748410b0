// Browser tests of issue 11's last items: node --test tests/e2e/page11.test.mjs
//
// Same needs as page.test.mjs (site/ assembled, playwright-core, a system Chromium) and the CLI
// built from the same sources (target/release/gpsnoise, or GPSNOISE_BIN).
//
// What is checked against what:
// - Filter view on a real log whose filter is worse than raw (sim33, a receiver that holds its
//   position): the notice at the top names exactly the axes where the CLI's `filter --json` has a
//   filtered or smoothed RMS above the raw one, with the warnings (by code) that explain the model;
//   the legend names the filter the CLI reports (`axes.*.filter`); the drawn ±σ band stays in the
//   raw range the CLI's raw_m gives, and the caption says how far the band really reaches (the
//   CLI's largest filtered σ); the no-velocity line appears exactly on the axes with the CLI's
//   `no_velocity` code; the read-out time is h:mm:ss; q = 0 is accepted and gives the RMS of
//   `filter --q 0 --json`.
// - Keyboard: Tab from the selected tab focuses its panel, arrows move between tabs, the skip link
//   focuses the results.
// - The reference placeholders: a neutral hint before a log, the CLI summary's reference after.
// - The Identification CSV's ML columns against `analyze --json`'s fits.<axis>.ml on the
//   committed mixed-rate fixture (wasm and native ML agree to well below the 1e-4 used here) and
//   method_used.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { ROOT, startSiteAndBrowser, openPage, assertClean, openLogIn, recompute, outputs, waitForView } from './harness.mjs';

const CLI = process.env.GPSNOISE_BIN || path.join(ROOT, 'target', 'release', 'gpsnoise');
const cli = (args) => JSON.parse(execFileSync(CLI, args, { maxBuffer: 1 << 30, stdio: ['ignore', 'pipe', 'ignore'] }).toString());
const SHARED = process.env.GPSNOISE_SHARED || path.join(ROOT, '..', 'shared', 'data', 'nmea');
const SIM33 = path.join(SHARED, 'static', 'sim33_roof_warm_20170525T150420.txt');
// The committed mixed-rate fixture: small, identified everywhere.
const FIXTURE = path.join(ROOT, 'tests', 'data', 'logs', 'sim_10hz_rmc_1hz_gga.nmea');
const AXES = ['north', 'east', 'up'];

startSiteAndBrowser();

const finite = (a) => a.filter((v) => v != null && Number.isFinite(v));

test('Filter on sim33: worse than raw said at the top with model, reasons and filter; bands clipped and their reach said; no-velocity line; h:mm:ss; q = 0 accepted', { timeout: 600000, skip: !existsSync(SIM33) && `${SIM33} not found (GPSNOISE_SHARED)` }, async () => {
  const want = cli(['filter', SIM33, '--json']);
  const s = await openPage();
  const { page } = s;
  try {
    await page.getByRole('tab', { name: 'Filter' }).click();
    assert.equal(await openLogIn(page, 'filter', SIM33, 300000), 'done');
    const out = await outputs(page, 'filter');
    // Worse than raw: exactly the CLI's axes, in a notice placed before the model card.
    const worse = AXES.filter((a) => want.axes[a] && (want.axes[a].rms.filtered_m > want.axes[a].rms.raw_m || want.axes[a].rms.smoothed_m > want.axes[a].rms.raw_m));
    assert.ok(worse.length > 0, 'sim33 has an axis filtered worse than raw (the case of issue 11)');
    assert.deepEqual(AXES.filter((a) => out.has(`filter.${a}.worse_than_raw`)), worse, 'the notice names the axes where the CLI filter is worse than raw');
    const notice = page.locator('#fv-verdict .alert');
    assert.equal(await notice.count(), 1);
    assert.ok(await page.evaluate(() => {
      const v = document.querySelector('#fv-verdict'), card = document.querySelector('#view-filter .card');
      return Boolean(v.compareDocumentPosition(card) & Node.DOCUMENT_POSITION_FOLLOWING);
    }), 'the notice comes before the model card');
    for (const a of worse) {
      const codes = await page.locator(`[data-out="filter.${a}.worse_than_raw"] [data-code]`).evaluateAll((els) => els.map((e) => e.dataset.code));
      const expected = want.axes[a].warnings.map((w) => w.code).filter((c) => ['table2_used', 'gm2_preferred', 'position_held', 'receiver_moving', 'velocity_not_identified'].includes(c));
      assert.deepEqual(codes, expected, `${a}: the warnings that explain the model, by code`);
      const text = await page.locator(`[data-out="filter.${a}.worse_than_raw"]`).innerText();
      assert.match(text, new RegExp(`filter: ${want.axes[a].filter}`), `${a}: the filter that ran`);
    }
    for (const a of AXES.filter((x) => want.axes[x])) {
      const card = page.locator('#view-filter .card').filter({ hasText: `${a[0].toUpperCase()}${a.slice(1)} position` });
      // The legend names the filter the core ran.
      const legend = await card.locator('.xy-legend').first().innerText();
      assert.match(legend, new RegExp(`filtered \\(${want.axes[a].filter}\\)`), `${a}: legend`);
      assert.doesNotMatch(legend, want.axes[a].filter === 'hybrid' ? /augmented/ : /hybrid/, `${a}: legend names one filter`);
      // No-velocity line exactly where the core says no_velocity.
      const noVel = want.axes[a].warnings.some((w) => w.code === 'no_velocity');
      assert.equal(out.has(`filter.${a}.no_velocity`), noVel, `${a}: the no-velocity line`);
      // Bands: drawn inside the raw range (widened by a quarter), their reach said.
      const raw = finite(want.axes[a].raw_m);
      const [r0, r1] = [Math.min(...raw), Math.max(...raw)];
      const maxSd = Math.max(...finite(want.axes[a].filtered_sd_m));
      const clip = out.get(`filter.${a}.band_clipped`);
      if (maxSd > r1 - r0) {
        assert.ok(typeof clip === 'string' && clip, `${a}: σ up to ${maxSd} m against a raw range of ${r1 - r0} m: the band is clipped`);
        const { drawn, reach } = JSON.parse(clip);
        const pad = 0.25 * (r1 - r0);
        assert.ok(Math.abs(drawn[0] - (r0 - pad)) < 1e-6 && Math.abs(drawn[1] - (r1 + pad)) < 1e-6, `${a}: drawn ${drawn} for raw ${r0}…${r1}`);
        assert.ok(reach[1] - reach[0] > maxSd, `${a}: the band reaches ${reach}, the CLI's σ is up to ${maxSd}`);
        assert.match(await card.innerText(), /clipped/);
      }
    }
    // The read-out time is h:mm:ss, as on the Log view's axis.
    const plot = page.locator('#view-filter .chart-plot .u-over').first();
    await plot.scrollIntoViewIfNeeded();
    const box = await plot.boundingBox();
    await page.mouse.move(box.x + box.width * 0.6, box.y + box.height * 0.5);
    await page.waitForFunction(() => /t = \d+:\d\d:\d\d/.test(document.querySelector('#view-filter .chart-readout')?.textContent || ''), null, { timeout: 10000 });
    // q = 0 is accepted where it is typed and gives the CLI's numbers.
    const want0 = cli(['filter', SIM33, '--json', '--q', '0']);
    await recompute(page, 'filter', async () => { await page.fill('#fv-q', '0'); await page.locator('#view-filter form.fv-form button[type=submit]').click(); });
    assert.equal(await page.locator('#fv-error').innerText(), '');
    const out0 = await outputs(page, 'filter');
    for (const a of AXES.filter((x) => want0.axes[x])) {
      for (const [k, v] of Object.entries(want0.axes[a].rms)) {
        const got = out0.get(`filter.${a}.rms.${k}`);
        // 1e-5, not the 1e-8 of the default q: with q = 0 the kinematic covariance shrinks as the
        // path is learnt, and wasm's and glibc's last bits drift apart more (measured 2.7e-6 on east).
        assert.ok(Math.abs(got - v) <= 1e-5 * Math.abs(v) + 1e-9, `q = 0, ${a} rms ${k}: page ${got}, CLI ${v}`);
      }
    }
    await page.fill('#fv-q', '-1');
    await page.locator('#view-filter form.fv-form button[type=submit]').click();
    await page.waitForFunction(() => /0 or more/.test(document.querySelector('#fv-error').textContent), null, { timeout: 10000 });
    assert.equal(await page.locator('#fv-q').getAttribute('aria-invalid'), 'true', 'q < 0 is refused where it is typed');
    assertClean(s);
  } finally {
    await s.context.close();
  }
});

test('keyboard: Tab from the tab bar goes into the selected panel, arrows move between tabs, the skip link focuses the results; placeholders follow the log', { timeout: 300000 }, async () => {
  const s = await openPage();
  const { page } = s;
  try {
    // Before a log: a neutral hint, not a fixed place.
    const ph = () => page.evaluate(() => ['#ref-lat', '#ref-lon', '#ref-height'].map((q) => document.querySelector(q).placeholder));
    assert.deepEqual(await ph(), ['lat', 'lon', 'height']);
    await page.setInputFiles('#file-input', FIXTURE);
    await page.waitForFunction(() => document.body.dataset.state === 'done', null, { timeout: 120000 });
    // After: the summary's reference (the mean position), as the CLI gives it.
    const { reference: ref } = cli(['summary', FIXTURE, '--json']);
    assert.deepEqual(await ph(), [ref.lat_deg.toFixed(7), ref.lon_deg.toFixed(7), ref.height_m.toFixed(3)]);
    // Roving tabindex: one tab in the Tab order; Tab from it focuses the selected panel.
    await page.getByRole('tab', { name: 'Log' }).focus();
    assert.deepEqual(await page.$$eval('[role=tab]:not([hidden])', (t) => t.map((e) => e.tabIndex)), [0, -1, -1, -1, -1, -1]);
    await page.keyboard.press('ArrowRight');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'tab-spectra');
    await page.keyboard.press('Enter');
    await waitForView(page, 'spectra', 300000);
    await page.getByRole('tab', { name: 'Spectra' }).focus();
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'view-spectra', 'Tab goes into the selected panel');
    await page.keyboard.press('Tab');
    assert.ok(await page.evaluate(() => document.querySelector('#view-spectra').contains(document.activeElement)), 'the next Tab stays in the panel');
    // The skip link: the first stop of the page, and it moves focus to the results.
    assert.equal(await page.evaluate(() => document.querySelector('a[href], button, input, select, [tabindex="0"]').id), 'skip-link', 'the skip link comes first');
    await page.focus('#skip-link');
    assert.equal(await page.locator('#skip-link').innerText(), 'Skip to results');
    await page.keyboard.press('Enter');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'view-spectra', 'the skip link focuses the selected view');
    assertClean(s);
  } finally {
    await s.context.close();
  }
});

test('the Identification CSV has the ML columns of every axis and model, equal to analyze --json', { timeout: 600000 }, async () => {
  const s = await openPage();
  const { page } = s;
  try {
    await page.getByRole('tab', { name: 'Identification' }).click();
    assert.equal(await openLogIn(page, 'identify', FIXTURE, 300000), 'done');
    const want = cli(['analyze', FIXTURE, '--json']);
    const file = await new Promise((resolve) => {
      page.once('download', async (d) => resolve(readFileSync(await d.path(), 'utf8')));
      page.locator('#view-identify .export-bar [data-export="csv"]').click();
    });
    const [head, ...rows] = file.trim().split('\r\n').map((l) => l.split(','));
    const col = (row, name) => { const i = head.indexOf(name); assert.ok(i >= 0, `column ${name}`); return row[i]; };
    for (const kind of ['gm1', 'gm1_white', 'gm2', 'gm2_white']) {
      for (const p of ['sigma_m', 'white_m', 'tau_e_s', 'aicc', 'selected', ...(kind.startsWith('gm1') ? ['beta_per_s', 'beta_per_s_se'] : ['zeta', 'omega_n_rad_s_se', 'a', 'b'])]) assert.ok(head.includes(`ml_${kind}_${p}`), `ml_${kind}_${p}`);
    }
    for (const row of rows) {
      const axis = col(row, 'axis');
      const f = want.fits[axis];
      assert.equal(col(row, 'method_used'), f.method_used.method ?? '', `${axis}: method_used`);
      assert.equal(col(row, 'method_used_why'), f.method_used.why.code, `${axis}: why`);
      assert.equal(col(row, 'ml_selected'), f.ml.selected ?? '', `${axis}: ML selected`);
      for (const m of f.ml.models) {
        if (m.warnings.length) continue; // a model ML does not determine: native and wasm stop apart on a flat likelihood
        assert.equal(col(row, `ml_${m.kind}_selected`), String(m.kind === f.ml.selected), `${axis} ${m.kind} selected`);
        for (const p of ['sigma_m', 'tau_e_s', 'aicc']) {
          const got = Number(col(row, `ml_${m.kind}_${p}`));
          assert.ok(Math.abs(got - m[p]) <= 1e-4 * Math.abs(m[p]), `${axis} ${m.kind} ${p}: CSV ${got}, CLI ${m[p]}`);
        }
      }
    }
    assertClean(s);
  } finally {
    await s.context.close();
  }
});
