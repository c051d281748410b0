// Several logs of one receiver pooled (issue 13): three simulated logs chosen together, two 1 Hz
// sessions of one first-order model and one at 5 Hz. The core groups them by rate; the page offers
// the groups in a labelled select, and with the 1 Hz group picked the Identification view shows the
// ensemble's fits, equal to the CLI's `gpsnoise analyze A B --json` (the core through wasm against
// the native build), with the per-log block (segments, homogeneity, mean agreement, warnings by code).
//
// Needs site/ (scripts/build-site.sh), Chromium, and target/release/gpsnoise from the same sources.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { cli, startSiteAndBrowser, openPage, assertClean, browser, baseUrl, waitForView, outputs, axeViolations } from './harness.mjs';

startSiteAndBrowser();

const dir = mkdtempSync(path.join(os.tmpdir(), 'gpsnoise-ensemble-'));
const MODEL = ['--north', '2,0.01', '--east', '2,0.01', '--up', '3,0.01'];
const LOGS = {
  'session-1.nmea': ['--hours', '2', '--seed', '1', ...MODEL],
  'session-2.nmea': ['--hours', '2', '--seed', '2', ...MODEL],
  'fast-5hz.nmea': ['--hours', '0.5', '--rate', '5', '--seed', '3', ...MODEL],
};
const files = Object.entries(LOGS).map(([name, args]) => {
  const p = path.join(dir, name);
  writeFileSync(p, cli(['simulate', ...args]));
  return p;
});
process.on('exit', () => rmSync(dir, { recursive: true, force: true }));

const close = (got, want, what) => {
  assert.ok(Number.isFinite(want), `${what}: the CLI gives a number`);
  assert.ok(Math.abs(Number(got) - want) <= 1e-6 * Math.max(1, Math.abs(want)), `${what}: page ${got}, CLI ${want}`);
};

/** Choose the three files, pick the 1 Hz group, open Identification and wait for the ensemble. */
async function poolOneHz(page) {
  await page.setInputFiles('#file-input', files);
  await page.locator('#ensemble-group').waitFor({ timeout: 120000 });
  const select = page.getByLabel('Logs pooled in the Spectra and Identification views');
  const labels = await select.locator('option').allTextContents();
  const oneHz = labels.findIndex((t) => /^1 Hz.*: session-1\.nmea, session-2\.nmea$/.test(t));
  assert.ok(oneHz >= 0, `a 1 Hz group of both sessions among ${labels.join(' | ')}`);
  await select.selectOption(String(oneHz));
  await page.getByRole('tab', { name: 'Identification' }).click();
  await page.locator('#view-identify [data-out="ensemble.n_segments.north"]').waitFor({ timeout: 300000 });
  assert.equal(await waitForView(page, 'identify', 300000), 'done', (await page.locator('#view-identify').innerText()).slice(0, 600));
}

test('three logs at once: the rate groups are offered, the 1 Hz group pooled is the CLI\'s analyze of both', { timeout: 600000 }, async () => {
  const want = JSON.parse(cli(['analyze', files[0], files[1], '--json']).toString());
  const s = await openPage();
  const { page } = s;
  try {
    await poolOneHz(page);
    const options = await page.$$eval('#ensemble-group option', (os) => os.map((o) => o.textContent));
    assert.equal(options.length, 2, 'two rate groups');
    assert.match(options[1], /^5 Hz.*fast-5hz\.nmea$/);

    assert.match(await page.locator('#view-identify .result-title').innerText(), /ensemble of 2 logs/);
    const out = await outputs(page, 'identify');
    assert.equal(out.get('ensemble.logs'), 2);
    for (const axis of ['north', 'east', 'up']) {
      const f = want.fits[axis];
      assert.equal(f.selected, 'gm1', `${axis}: the CLI selects the first-order model`);
      for (const k of ['sigma_m', 'beta_per_s']) close(out.get(`fit.${axis}.gm1.${k}`), f.gm1[k], `${axis} ${k}`);
      close(out.get(`fit.${axis}.n_segments`), f.spectrum.n_segments, `${axis} n_segments`);
      close(out.get(`ensemble.n_segments.${axis}`), want.ensemble.n_segments[axis], `${axis} ensemble n_segments`);
      const perLog = want.ensemble.per_log.map((l) => l.n_segments[axis]);
      assert.equal(perLog.reduce((a, b) => a + b, 0), f.spectrum.n_segments, `${axis}: the logs' segments sum to the ensemble's`);
      want.ensemble.per_log.forEach((l, i) => {
        assert.equal(out.get(`ensemble.per_log.${i}.file`), path.basename(l.file));
        close(out.get(`ensemble.per_log.${i}.n_segments.${axis}`), l.n_segments[axis], `log ${i} ${axis} segments`);
        assert.equal(out.get(`ensemble.per_log.${i}.homogeneity.${axis}.stands_out`), String(l.homogeneity[axis].stands_out));
      });
    }
    assert.equal(out.get('ensemble.mean_agreement.agree'), String(want.ensemble.mean_agreement.agree));
    const codes = await page.$$eval('#view-identify [data-out^="ensemble.warnings."]', (els) => els.map((e) => e.dataset.code));
    assert.deepEqual(codes, want.ensemble.warnings.map((w) => w.code));

    // The Spectra view pools the same logs: its PSD table is the CLI's `psd A B --axis …`.
    await page.getByRole('tab', { name: 'Spectra' }).click();
    assert.equal(await waitForView(page, 'spectra', 300000), 'done', (await page.locator('#view-spectra').innerText()).slice(0, 600));
    assert.match(await page.locator('#view-spectra .result-title').innerText(), /ensemble of 2 logs/);
    const sp = await outputs(page, 'spectra');
    for (const axis of ['north', 'up']) {
      const p = JSON.parse(cli(['psd', files[0], files[1], '--axis', axis, '--json']).toString());
      assert.equal(p.n_runs, 2, 'a run per log');
      for (const k of ['n_segments', 'nperseg', 'dof', 'eps_r', 'variance', 'n_samples_used']) close(sp.get(`psd.${axis}_m.${k}`), p[k], `psd ${axis} ${k}`);
      assert.equal(p.n_segments, p.ensemble.per_log.reduce((a, l) => a + l.n_segments[axis], 0), `${axis}: the logs' segments sum to the ensemble's`);
    }
    assertClean(s);
  } finally {
    await s.context.close();
  }
});

for (const width of [1400, 390]) {
  test(`the ensemble at ${width} px: no sideways scroll, no serious accessibility violation`, { timeout: 600000 }, async () => {
    const context = await browser.newContext({ viewport: { width, height: 900 }, bypassCSP: true });
    const page = await context.newPage();
    try {
      await page.goto(baseUrl);
      await page.waitForFunction(() => document.body.dataset.engine === 'ready', null, { timeout: 30000 });
      await poolOneHz(page);
      const { sw, cw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, cw: document.documentElement.clientWidth }));
      assert.ok(sw <= cw, `the page scrolls sideways (${sw} > ${cw})`);
      assert.deepEqual(await axeViolations(page, '#main'), []);
      if (process.env.SHOTS) await page.screenshot({ path: path.join(process.env.SHOTS, `ensemble-${width}.png`), fullPage: true });
    } finally {
      await context.close();
    }
  });
}
