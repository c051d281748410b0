// Browser tests of the Log view's receiver and quality parts: node --test tests/e2e/
//
// Same needs as page.test.mjs (site/ from scripts/build-site.sh unless SKIP_BUILD=1,
// playwright-core, a system Chromium), and target/release/gpsnoise built from the same sources.
//
// What is checked against what:
// - the receiver-state notice on a held log (gpsd_quectel-l76k-nmea.log: it repeats its position
//   at most epochs) and a moving one (aerorust_nmea1.log, a drive), both committed fixtures, and
//   on a SIM33 roof session of ../shared when present (skipped, saying so, when absent);
// - the quality charts (satellites, DOP, C/N0) drawn where the log has them;
// - the CSV export's rows equal, value for value, `gpsnoise series --csv` of the same log.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { ROOT, startSiteAndBrowser, openPage, assertClean, outputs, canvasStats } from './harness.mjs';

startSiteAndBrowser();

const LOGS = path.join(ROOT, 'tests', 'data', 'logs');
const HELD = path.join(LOGS, 'gpsd_quectel-l76k-nmea.log');
const MOVING = path.join(LOGS, 'aerorust_nmea1.log');
const SHARED = process.env.GPSNOISE_SHARED || path.join(ROOT, '..', 'shared', 'data', 'nmea');
const SIM33 = path.join(SHARED, 'static', 'sim33_roof_warm_20170525T170933.txt');
const CLI = path.join(ROOT, 'target', 'release', 'gpsnoise');

/** Open a log (the Log view computes nothing in the worker: the page's state says when it is shown). */
async function openLog(page, file) {
  await page.evaluate(() => { delete document.body.dataset.state; });
  await page.setInputFiles('#file-input', file);
  await page.waitForFunction(() => ['done', 'error'].includes(document.body.dataset.state), null, { timeout: 120000 });
  return page.evaluate(() => document.body.dataset.state);
}

async function stateOf(page, file) {
  assert.equal(await openLog(page, file), 'done');
  const out = await outputs(page, 'log');
  const notice = page.locator('#view-log .receiver-state');
  return { state: out.get('receiver-state'), role: await notice.getAttribute('role'), loud: await notice.evaluate((e) => e.classList.contains('alert-warning')) };
}

test('the receiver state is at the top, loud when it moved or held its position', async () => {
  const p = await openPage();
  const held = await stateOf(p.page, HELD);
  assert.deepEqual(held, { state: 'held', role: 'alert', loud: true });
  const moving = await stateOf(p.page, MOVING);
  assert.deepEqual(moving, { state: 'moving', role: 'alert', loud: true });
  // The warning code is shown with the notice.
  assert.equal(await p.page.locator('#view-log .receiver-state [data-code="receiver_moving"]').count(), 1);
  if (existsSync(SIM33)) {
    assert.equal((await stateOf(p.page, SIM33)).state, 'held');
  } else {
    console.log(`SKIPPED the SIM33 roof session: ${SIM33} is absent (set GPSNOISE_SHARED)`);
  }
  assertClean(p);
  await p.context.close();
});

test('quality charts are drawn and the CSV export equals gpsnoise series --csv', async () => {
  assert.ok(existsSync(CLI), `${CLI} is missing: cargo build --release --bin gpsnoise`);
  const p = await openPage();
  assert.equal(await openLog(p.page, HELD), 'done');
  for (const key of ['satellites_used', 'hdop', 'cn0_mean_dbhz']) {
    const stats = await canvasStats(p.page, `#view-log [data-out="quality-chart-${key}"]`);
    assert.ok(stats.length > 0 && stats.some((c) => c.coloured > 50), `the ${key} chart is drawn: ${JSON.stringify(stats)}`);
  }
  assert.equal(await p.page.locator('#view-log [data-out="quality-satellites_used"]').count(), 1, 'the quality table has the satellites');
  assert.equal(await p.page.locator('#view-log [data-out="gst-none"]').count(), 1, 'no GST in this log, and the view says so');

  const [dl] = await Promise.all([p.page.waitForEvent('download'), p.page.locator('#view-log [data-export="csv"]').click()]);
  assert.equal(dl.suggestedFilename(), 'gpsd_quectel-l76k-nmea-log-series.csv');
  const page = readFileSync(await dl.path(), 'utf8').trimEnd().split('\n').map((l) => l.split(','));
  const cli = spawnSync(CLI, ['series', HELD, '--csv'], { encoding: 'utf8' });
  assert.equal(cli.status, 0, cli.stderr);
  const want = cli.stdout.trimEnd().split('\n').map((l) => l.split(','));
  assert.deepEqual(page[0], want[0], 'the same columns, in order');
  assert.equal(page.length, want.length, 'one row per fixed epoch');
  for (let r = 1; r < want.length; r++) {
    for (let c = 0; c < want[0].length; c++) {
      const [a, b] = [page[r][c], want[r][c]];
      if (a === b) continue;
      // Numbers: JavaScript and Rust print the same double differently at times (-0, exponents);
      // the values must agree, metres to a micrometre (wasm's trigonometry is not glibc's: the
      // error about a mean of 6e6 m ECEF coordinates differs by nanometres).
      const [x, y] = [Number(a), Number(b)];
      assert.ok(a !== '' && b !== '' && Math.abs(x - y) <= Math.max(1e-6, 1e-9 * Math.abs(y)), `row ${r} ${want[0][c]}: page ${a}, CLI ${b}`);
    }
  }
  assertClean(p);
  await p.context.close();
});
