// The Planner with a log loaded (issue 11): it starts from the log. Each axis' "This log" figures
// (the record present, the runs between gaps, the fitted β, the segments its runs hold, ε_r, the
// Cramér–Rao bound and how much more record each planner needs) equal `gpsnoise plan FILE --axis A
// --json` on the same log (a log with gaps: the F9K drive in tests/data, and the 24 h sample); the
// SR point defaults to where |SR| is larger, which for issue 11's underdamped second order is the
// peak (4.09 h, not the 3.6 min at ω = 0); the two planners' β are one; and the accuracy planner
// shows the discrete Cramér–Rao record beside its Δt → 0 limit, so the formula shown is the result
// shown.
//
// Needs site/ (scripts/build-site.sh), Chromium, and target/release/gpsnoise from the same sources.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { ROOT, startSiteAndBrowser, openPage, assertClean, openLogIn, outputs, recompute, selectIn, waitForView } from './harness.mjs';

startSiteAndBrowser();

const CLI = path.join(ROOT, 'target', 'release', 'gpsnoise');
const DRIVE = path.join(ROOT, 'tests', 'data', 'logs', 'google_MTV_ublox-F9K_20200206.nmea');
const AXES = [['north', 'north_m'], ['east', 'east_m'], ['up', 'up_m']];

function cli(args) {
  const r = spawnSync(CLI, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`gpsnoise ${args.join(' ')} failed (${r.status}): ${r.stderr}`);
  return r.stdout;
}

const close = (a, b, tol, what) => assert.ok(Math.abs(a - b) <= tol * Math.max(1, Math.abs(b)), `${what}: page ${a}, CLI ${b}`);

/** The page's "This log" figures of every axis against the CLI's. */
async function checkAgainstCli(page, file) {
  const out = await outputs(page, 'planner');
  for (const [axis, key] of AXES) {
    const want = JSON.parse(cli(['plan', file, '--axis', axis, '--json']));
    const got = (field) => out.get(`log.${key}.${field}`);
    for (const field of ['n_runs', 'n_segments_log']) assert.equal(got(field), want[field], `${axis} ${field}`);
    for (const field of ['present_s', 'longest_run_s', 'more_gap_free_s']) close(got(field), want[field], 1e-12, `${axis} ${field}`);
    // The fitted β: wasm and native fits agree to about 1e-8; a difference of records (T − present) amplifies it.
    for (const field of ['beta_per_s', 'beta_rel_sd_bound']) close(got(field), want[field], 1e-7, `${axis} ${field}`);
    assert.ok(Math.abs(got('beta_more_s') - want.beta_more_s) <= 1e-7 * want.beta.record_s, `${axis} beta_more_s: page ${got('beta_more_s')}, CLI ${want.beta_more_s}`);
    close(got('psd.segment_s'), want.psd.segment_s, 1e-7, `${axis} segment (∝ 1/β)`);
    if (Number.isFinite(want.eps_r_log)) close(got('eps_r_log'), want.eps_r_log, 1e-12, `${axis} ε_r`);
    else assert.equal(got('eps_r_log'), '', `${axis}: no whole segment, no ε_r`);
  }
  return out;
}

test('Planner: with a log loaded it starts from the log, and every figure equals gpsnoise plan FILE --json', { timeout: 300000 }, async () => {
  const tmp = mkdtempSync(path.join(os.tmpdir(), 'gpsnoise-planner-'));
  const s = await openPage();
  const { page } = s;
  try {
    await page.getByRole('tab', { name: 'Planner' }).click();
    assert.equal(await waitForView(page, 'planner'), 'done');
    assert.ok(await page.locator('#view-planner .card', { hasText: 'This log' }).isHidden(), 'no log card without a log');

    // The drive has gaps (6 of them): runs between gaps are counted, segments never straddle one.
    assert.equal(await openLogIn(page, 'planner', DRIVE), 'done');
    const out = await checkAgainstCli(page, DRIVE);
    assert.ok(out.get('log.north_m.n_runs') > 1, 'the drive has several runs between gaps');

    // The 24 h sample, as a file: no gaps, ten 2.34 h segments on north.
    const sample = path.join(tmp, 'sample.nmea');
    writeFileSync(sample, cli(['simulate']));
    assert.equal(await openLogIn(page, 'planner', sample), 'done');
    const o2 = await checkAgainstCli(page, sample);
    assert.equal(o2.get('log.north_m.n_runs'), 1);
    assert.match(await page.locator('#view-planner').innerText(), /without gaps/);

    // "Plan with the north β" puts the log's β into both planners.
    await recompute(page, 'planner', () => page.getByRole('button', { name: 'Plan with the north β' }).click());
    const beta = o2.get('log.north_m.beta_per_s');
    close(Number(await page.locator('#pl-beta').inputValue()), beta, 1e-5, 'PSD planner β');
    close(Number(await page.locator('#pa-beta').inputValue()), beta, 1e-5, 'β planner β');
    assertClean(s);
  } finally {
    await s.context.close();
    rmSync(tmp, { recursive: true, force: true });
  }
});

test('Planner: SR where |SR| is larger by default (the peak for an underdamped second order), one β for both planners, the formula shown is the result shown', { timeout: 120000 }, async () => {
  const s = await openPage();
  const { page } = s;
  try {
    await page.getByRole('tab', { name: 'Planner' }).click();
    assert.equal(await waitForView(page, 'planner'), 'done');
    assert.equal(await page.locator('#pl-at').inputValue(), 'largest');

    // Issue 11: ζ 0.707, ω_n 0.051: 3.6 min at ω = 0, 4.09 h at the peak; the default takes the peak.
    await selectIn(page, 'pl-model', 'gm2');
    await page.locator('#pl-zeta').fill('0.707');
    await recompute(page, 'planner', () => page.locator('#pl-wn').fill('0.051'));
    let out = await outputs(page, 'planner');
    const want = JSON.parse(cli(['plan', '--model', 'gm2', '--zeta', '0.707', '--omega-n', '0.051', '--eps-b', '0.01', '--eps-r', '0.2', '--json']));
    assert.equal(want.at, 'peak');
    close(out.get('plan.record_s'), want.record_s, 1e-12, 'T_r where |SR| is larger');
    assert.ok(Math.abs(out.get('plan.record_s') / 3600 - 4.09) < 0.01, `4.09 h, got ${out.get('plan.record_s') / 3600} h`);
    assert.match(await page.locator('#view-planner').innerText(), /its peak, where \|SR\| is larger/);
    await recompute(page, 'planner', () => selectIn(page, 'pl-at', 'zero'));
    out = await outputs(page, 'planner');
    assert.ok(Math.abs(out.get('plan.record_s') / 60 - 3.6) < 0.1, `3.6 min at ω = 0, got ${out.get('plan.record_s') / 60} min`);

    // One β: typing it in the β planner sets the PSD planner's (and its time constant).
    await selectIn(page, 'pl-model', 'gm1');
    await recompute(page, 'planner', () => page.locator('#pa-beta').fill('0.004'));
    assert.equal(await page.locator('#pl-beta').inputValue(), '0.004');
    assert.equal(await page.locator('#pl-tc').inputValue(), '250');

    // The β planner: the discrete Cramér–Rao record N·Δt, and beside it the Δt → 0 limit 2/(βF²).
    out = await outputs(page, 'planner');
    const F = 0.1, b = 0.004, psi = Math.exp(-b);
    close(out.get('accuracy.record_s'), (1 - psi * psi) / (F * psi * b) ** 2, 1e-9, 'T = N·Δt, N = (1 − Ψ²)/(FΨβΔt)²');
    close(out.get('accuracy.record_s_continuous'), 2 / (b * F * F), 1e-12, 'T → 2/(βF²)');
    assertClean(s);
  } finally {
    await s.context.close();
  }
});
