// Browser test of bridged gaps (PsdOptions.bridge_gaps_s) in the Spectra and Identification views:
// node --test tests/e2e/bridge.test.mjs (same needs as spectra.test.mjs; the CLI and pkg/ built
// from the same sources, bash scripts/build.sh).
//
// What is checked against what: a simulated 2 h log (gpsnoise simulate) with 16 outages of 2–6 s
// cut out here; the page's bridged counts, segments, runs, what limited the segment length, the
// note and the PSD equal `gpsnoise psd --bridge-gaps 6 --json` (counts exactly, numbers to 1e-9:
// wasm and native differ in their maths library), and, without the option, plain `gpsnoise psd`
// (nothing filled). A negative limit is refused where it is typed; the Identification view
// passes the same option (its spectrum's note equals `gpsnoise analyze --bridge-gaps 6`'s).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { ROOT, startSiteAndBrowser, openPage, openLogIn, assertClean, waitForView, recompute, outputs } from './harness.mjs';

startSiteAndBrowser();

const CLI = path.join(ROOT, 'target', 'release', 'gpsnoise');
const run = (args) => {
  const r = spawnSync(CLI, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`gpsnoise ${args.join(' ')} failed (${r.status}): ${r.stderr} (build it: bash scripts/build.sh)`);
  return r.stdout;
};
const cliJson = (...args) => JSON.parse(run([...args, '--json']));
const REL = 1e-9;

function close(got, want, rel, what) {
  assert.ok(Number.isFinite(got), `${what}: shown ${got}`);
  assert.ok(Math.abs(got - want) <= rel * Math.abs(want), `${what}: shown ${got}, expected ${want}`);
}

/** A 2 h 1 Hz simulated log with the epochs of 16 outages (start second, length 2–6 s) removed. */
function gappyLog() {
  const outages = Array.from({ length: 16 }, (_, i) => [300 + 430 * i + 37 * (i % 5), 2 + (i % 5)]);
  const missing = new Set(outages.flatMap(([s, g]) => Array.from({ length: g }, (_, k) => s + k)));
  const second = (line) => {
    const t = line.split(',')[1] || '';
    return Number(t.slice(0, 2)) * 3600 + Number(t.slice(2, 4)) * 60 + Number(t.slice(4, 6));
  };
  const text = run(['simulate', '--hours', '2', '--seed', '5']).split('\n').filter((l) => !l || !missing.has(second(l))).join('\n');
  const file = path.join(mkdtempSync(path.join(tmpdir(), 'gpsnoise-bridge-')), 'gappy.nmea');
  writeFileSync(file, text);
  return { file, samples: missing.size };
}

test('bridged gaps: the Spectra view\'s counts, segments, note and PSD equal gpsnoise psd --bridge-gaps; a negative limit is refused where typed; the Identification view passes the option', { timeout: 400000 }, async () => {
  const { file, samples } = gappyLog();
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.getByRole('tab', { name: 'Spectra' }).click();
    assert.equal(await openLogIn(page, 'spectra', file), 'done', (await page.locator('#view-spectra').innerText()).slice(0, 400));
    const axes = { north_m: 'north', east_m: 'east', up_m: 'up' };
    const same = (out, key, p, tag) => {
      for (const k of ['nperseg', 'n_segments', 'n_runs', 'n_samples_used']) assert.equal(out.get(`psd.${key}.${k}`), p[k], `${tag}: ${k}`);
      assert.equal(out.get(`psd.${key}.nperseg_limited_by`), p.nperseg_limited_by, `${tag}: what limited the segment length`);
      for (const k of ['dof', 'integral', 'variance']) close(out.get(`psd.${key}.${k}`), p[k], REL, `${tag}: ${k}`);
      close(out.get(`psd.${key}.first_density`), p.psd[1], REL, `${tag}: S(ω₁)`);
    };
    // Without the option: nothing filled, the CLI's plain spectrum.
    let out = await outputs(page, 'spectra');
    for (const [key, axis] of Object.entries(axes)) {
      const p = cliJson('psd', file, '--axis', axis);
      assert.equal(p.bridged, undefined, `${axis}: the CLI reports no bridging without the option`);
      assert.equal(out.get(`psd.${key}.bridged_samples`), '', `${axis}: bridging off`);
      assert.equal(p.n_gap_samples, samples, `${axis}: the CLI sees the ${samples} samples cut`);
      same(out, key, p, `${axis}, gaps kept`);
    }

    await recompute(page, 'spectra', () => page.locator('#sp-bridge').fill('6'));
    out = await outputs(page, 'spectra');
    for (const [key, axis] of Object.entries(axes)) {
      const p = cliJson('psd', file, '--axis', axis, '--bridge-gaps', '6');
      const b = p.bridged;
      assert.ok(b.gaps > 0 && b.samples > 0 && b.samples <= samples, `${axis}: the CLI filled ${b.samples} samples in ${b.gaps} gaps`);
      assert.equal(out.get(`psd.${key}.bridged_samples`), b.samples, `${axis}: bridged samples`);
      same(out, key, p, `${axis}, bridged`);
      assert.equal(b.note.code, 'gaps_bridged');
      assert.equal(out.get(`psd.${key}.bridged_note`), b.note.message, `${axis}: the note shown is the core's`);
      assert.equal(await page.locator(`#view-spectra li[data-out="psd.${key}.bridged_note"]`).getAttribute('data-code'), 'gaps_bridged');
    }
    assert.match(await page.locator('#view-spectra .psd-charts').innerText(), /biased low/, 'the chart says where the bridged bins are biased low');

    // Refused where typed: nothing is asked, the view says why, the field is marked.
    await page.evaluate(() => { delete document.querySelector('#view-spectra').dataset.state; });
    await page.locator('#sp-bridge').fill('-1');
    assert.equal(await waitForView(page, 'spectra'), 'error');
    assert.equal(await page.locator('#sp-bridge').getAttribute('aria-invalid'), 'true');
    assert.match(await page.locator('#view-spectra .field-error').first().innerText(), /seconds ≥ 0/);
    await recompute(page, 'spectra', () => page.locator('#sp-bridge').fill(''));
    assert.equal(await page.locator('#sp-bridge').getAttribute('aria-invalid'), null);
    assert.equal((await outputs(page, 'spectra')).get('psd.north_m.bridged_samples'), '', 'emptied: bridging off again');

    // The Identification view passes the same option to analyze.
    await page.getByRole('tab', { name: 'Identification' }).click();
    assert.equal(await waitForView(page, 'identify', 200000), 'done');
    await recompute(page, 'identify', () => page.locator('#id-bridge').fill('6'));
    const a = cliJson('analyze', file, '--bridge-gaps', '6');
    const shown = await outputs(page, 'identify');
    for (const axis of Object.values(axes)) {
      const note = a.fits[axis]?.spectrum?.bridged?.note;
      if (note) assert.equal(shown.get(`fits.${axis}.spectrum.bridged_note`), note.message, `${axis}: analyze's note`);
      else assert.equal(shown.has(`fits.${axis}.spectrum.bridged_note`), false, `${axis}: nothing bridged, no note`);
    }
    assert.ok(Object.values(axes).some((axis) => a.fits[axis]?.spectrum?.bridged?.note), 'analyze bridged some axis');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});
