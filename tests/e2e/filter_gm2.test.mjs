// Browser test of the Filter view with a white floor and a second order (issue 15):
// node --test tests/e2e/filter_gm2.test.mjs
//
// Same needs as page.test.mjs (site/ assembled, playwright-core, a system Chromium) and the CLI
// built from the same sources (target/release/gpsnoise, or GPSNOISE_BIN).
//
// What is checked against what: the page's numbers (data-out / data-value) against the CLI's
// `filter --json` on the same log: a simulated one whose identified east model has a white
// floor (checked first in the CLI's JSON), then with a second-order north model entered in the
// view's form against `filter --model-north gm2:…`. wasm and native agree to about 1e-9
// relative, not bit for bit (ARCHITECTURE.md), hence the tolerance.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { ROOT, startSiteAndBrowser, openPage, assertClean, openLogIn, recompute, outputs } from './harness.mjs';

const CLI = process.env.GPSNOISE_BIN || path.join(ROOT, 'target', 'release', 'gpsnoise');
const cli = (args) => execFileSync(CLI, args, { maxBuffer: 512 << 20 });
const AXES = ['north', 'east', 'up'];
const GM2 = { a: 0.8, b: 0.015, zeta: 5.4, omega_n_rad_s: 0.0128, white_m: 0.2 };

startSiteAndBrowser();

// Lengths near zero (the mean of a static log's errors) agree to a nanometre.
function near(got, want, what, rel = 1e-8, abs = 0) {
  assert.ok(typeof got === 'number' && Number.isFinite(got), `${what}: shown ${JSON.stringify(got)}, CLI ${want}`);
  assert.ok(Math.abs(got - want) <= rel * Math.abs(want) + abs, `${what}: shown ${got}, CLI ${want}`);
}

/** The page's model and RMS outputs of every axis against the CLI's JSON. */
function sameAsCli(out, cliJson, what) {
  for (const axis of AXES) {
    const a = cliJson.axes[axis];
    if (!a) { assert.equal(out.has(`filter.${axis}.model.sigma_m`), false, `${what} ${axis}: not shown`); continue; }
    const m = a.model;
    const kind = m.zeta != null ? 'gm2' : 'gm1';
    assert.equal(out.get(`filter.${axis}.model.kind`), kind, `${what} ${axis}: kind`);
    assert.equal(out.get(`filter.${axis}.model.source`), m.source, `${what} ${axis}: source`);
    const keys = kind === 'gm2' ? ['sigma_m', 'a', 'b', 'zeta', 'omega_n_rad_s', 'white_m'] : ['sigma_m', 'beta_per_s', 'psi', 'white_m'];
    for (const k of keys) near(out.get(`filter.${axis}.model.${k}`), m[k] ?? 0, `${what} ${axis} model ${k}`);
    for (const [k, v] of Object.entries(a.rms)) near(out.get(`filter.${axis}.rms.${k}`), v, `${what} ${axis} rms ${k}`, 1e-8, 1e-9);
  }
}

test('the Filter view uses a white floor and a second order: its model and RMS equal filter --json', { timeout: 600000 }, async () => {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'gpsnoise-gm2-'));
  const log = path.join(dir, 'white-floor.nmea');
  writeFileSync(log, cli(['simulate', '--hours', '3', '--seed', '3', '--east', '2,0.01,1.5']));
  const want = JSON.parse(cli(['filter', log, '--json']).toString());
  const east = want.axes.east.model;
  assert.equal(east.source, 'identified');
  assert.ok(east.white_m > 1 && east.white_m < 2, `the identified east model has the white floor (${east.white_m} m)`);
  assert.ok(!want.axes.east.warnings.some((w) => w.code === 'white_floor_left_out'), 'no white floor left out');

  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.getByRole('tab', { name: 'Filter' }).click();
    assert.equal(await openLogIn(page, 'filter', log, 300000), 'done', await page.locator('#view-filter').innerText());
    const out = await outputs(page, 'filter');
    sameAsCli(out, want, 'identified');
    // The white floor is shown with its unit chosen by its size.
    const white = await page.locator('#view-filter [data-out="filter.east.model.white_m"]').innerText();
    assert.match(white, /^1\.\d+ m$/, `east white floor shown as ${white}`);

    // A second order entered in the form, north.
    await recompute(page, 'filter', async () => {
      await page.locator('#fv-north-kind').selectOption('gm2');
      for (const [k, v] of Object.entries(GM2)) await page.locator(`#fv-north-${k === 'white_m' ? 'white' : k}`).fill(String(v));
      await page.getByRole('button', { name: 'Filter with these values' }).click();
    });
    const spelled = `gm2:${GM2.a},${GM2.b},${GM2.zeta},${GM2.omega_n_rad_s},${GM2.white_m}`;
    const want2 = JSON.parse(cli(['filter', log, '--json', '--model-north', spelled]).toString());
    assert.equal(want2.axes.north.model.source, 'given');
    const o2 = await outputs(page, 'filter');
    sameAsCli(o2, want2, 'entered gm2');
    assert.ok(await page.locator('#view-filter .fv-model-table', { hasText: 'second order' }).count() === 1, 'the kind is shown');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});
