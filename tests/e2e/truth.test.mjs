// A ground truth beside the log (issue 12): the u-blox F9K drive with its NovAtel SPAN truth
// (NMEA, so marked by the user or added through "Add a ground truth…"), and a simulated drive
// with its truth as a CSV (told by the core from its content when both are chosen at once). The
// page's matched/unmatched, CEP50/95 and offsets are the CLI's `gpsnoise summary LOG --truth
// TRUTH --json` (the core through wasm against the native build); the track canvas is drawn; every
// view's title says "against truth"; removing the truth gives back the log alone (`gpsnoise
// summary LOG --json`); no request leaves the origin; axe-core finds nothing serious and the page
// does not scroll sideways at 1400 and 390 px.
//
// Needs site/ (scripts/build-site.sh), Chromium, and target/release/gpsnoise from the same sources.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { ROOT, cli, startSiteAndBrowser, openPage, assertClean, waitForView, axeViolations, browser, baseUrl } from './harness.mjs';

startSiteAndBrowser();

const summary = (...args) => JSON.parse(cli(['summary', ...args, '--json']).toString());

const DATA = path.join(ROOT, 'tests', 'data', 'logs');
const F9K = path.join(DATA, 'google_MTV_ublox-F9K_20200206.nmea');
const SPAN = path.join(DATA, 'google_MTV_SPAN_reference_20200206.gga');

// A simulated drive and its truth, the truth rewritten as the plain CSV (t_utc,lat_deg,lon_deg,height_m)
// from `gpsnoise series` of it (its positions at full precision).
const dir = mkdtempSync(path.join(os.tmpdir(), 'gpsnoise-truth-'));
const DRIVE = path.join(dir, 'drive.nmea');
const DRIVE_GGA = path.join(dir, 'drive-truth.gga');
const DRIVE_CSV = path.join(dir, 'drive-truth.csv');
writeFileSync(DRIVE, cli(['simulate', '--drive', '--truth-out', DRIVE_GGA, '--seed', '3']));
{
  const rows = cli(['series', DRIVE_GGA]).toString().trim().split('\n');
  const head = rows[0].split(',');
  const col = ['utc', 'lat_deg', 'lon_deg', 'height_m'].map((c) => head.indexOf(c));
  writeFileSync(DRIVE_CSV, ['t_utc,lat_deg,lon_deg,height_m', ...rows.slice(1).map((r) => { const f = r.split(','); return col.map((i) => f[i]).join(','); })].join('\n') + '\n');
}
process.on('exit', () => rmSync(dir, { recursive: true, force: true }));

/** data-field values of the Log view: { path: string }. */
const fields = (page) => page.$$eval('#view-log [data-field]', (els) => Object.fromEntries(els.map((e) => [e.dataset.field, e.dataset.value])));

const close = (got, want, what) => {
  if (want == null) { assert.ok(got == null || got === '', `${what}: ${got} against none`); return; }
  if (typeof want !== 'number') { assert.equal(String(got), String(want), what); return; }
  const g = Number(got);
  // wasm's and the native build's trigonometry may differ in the last bits.
  assert.ok(Math.abs(g - want) <= 1e-6 * Math.max(1, Math.abs(want)), `${what}: page ${got}, CLI ${want}`);
};

/** The page's truth block and statistics against the CLI's summary with that truth. */
function sameAsCli(got, want) {
  for (const k of ['fixed_epochs', 'position.cep50_m', 'position.cep95_m', 'position.north.std_m', 'position.east.std_m']) {
    close(got[k], k.split('.').reduce((o, p) => o?.[p], want), k);
  }
  const t = want.truth;
  for (const k of ['format', 'epochs', 'matched', 'unmatched', 'interpolation']) close(got[`truth.${k}`], t[k], `truth.${k}`);
  for (const k of ['along_track_m', 'cross_track_m', 'time_s', 'n', 'removed']) close(got[`truth.offsets.${k}`], t.offsets[k], `truth.offsets.${k}`);
  for (const [kind, e] of Object.entries(t.fix_kinds)) {
    for (const k of ['n', 'cep50_m', 'cep95_m']) close(got[`truth.fix_kinds.${kind}.${k}`], e[k], `truth.fix_kinds.${kind}.${k}`);
  }
}

/** Wait for the run started by `action` to finish (body[data-state] cleared first). */
async function run(page, action) {
  await page.evaluate(() => { delete document.body.dataset.state; });
  await action();
  await page.waitForFunction(() => document.body.dataset.state === 'done' || document.body.dataset.state === 'error', null, { timeout: 120000 });
  assert.equal(await page.evaluate(() => document.body.dataset.state), 'done', await page.locator('#alerts').innerText());
}

/** Coloured (clearly not grey) pixels of the track canvas. */
const trackPixels = (page) => page.evaluate(() => {
  const c = document.querySelector('#view-log canvas.track-canvas');
  if (!c) return -1;
  const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
  let n = 0;
  for (let i = 0; i < data.length; i += 4) if (data[i + 3] > 100 && Math.max(data[i], data[i + 1], data[i + 2]) - Math.min(data[i], data[i + 1], data[i + 2]) > 60) n++;
  return n;
});

test('F9K drive: the moving-log notice offers a truth; against SPAN the page is the CLI\'s summary --truth; × gives back the log alone', { timeout: 600000 }, async () => {
  const alone = summary(F9K);
  const want = summary(F9K, '--truth', SPAN);
  const s = await openPage();
  const { page } = s;
  try {
    await run(page, () => page.setInputFiles('#file-input', F9K));
    // Without a truth, the moving receiver's notice and its button.
    assert.equal(await page.getAttribute('#view-log [data-out="receiver-state"]', 'data-value'), 'moving');
    const offer = page.locator('#view-log [data-out="add-truth"]');
    assert.match(await offer.innerText(), /Add a ground truth/);
    assert.equal(await page.locator('#view-log canvas.track-canvas').count(), 0, 'no track without a truth');

    // The button opens the truth's file chooser.
    const chooser = page.waitForEvent('filechooser');
    await offer.click();
    await run(page, async () => (await chooser).setFiles(SPAN));
    const got = await fields(page);
    sameAsCli(got, want);
    assert.equal(await page.getAttribute('#truth-chip [data-out="truth.file"]', 'data-value'), path.basename(SPAN));
    // The missing velocity: the core's warning, and the option that gives it named.
    assert.match(await page.locator('#alerts').innerText(), /no velocity of its own[\s\S]*Ignore the truth\u2019s checksums/);
    assert.ok(await trackPixels(page) > 2000, 'the track canvas is drawn');
    assert.equal(Number(await page.getAttribute('#view-log [data-out="track.points"]', 'data-value')), want.truth.matched);
    const logTitles = await page.$$eval('#view-log h2', (els) => els.map((e) => e.textContent));
    assert.ok(logTitles.some((t) => /^Position error against truth$/.test(t)), `Log view titles: ${logTitles.join(' | ')}`);
    assert.ok(logTitles.some((t) => /against truth/.test(t) && /google_MTV_ublox/.test(t)), 'the Log view\'s title names the truth');

    // Every view says so.
    for (const [view, title] of [['spectra', /^Spectra of .* against truth$/], ['identify', /^Error models of .* against truth$/], ['filter', /^Kalman filter of .* against truth$/], ['planner', /against truth/]]) {
      await page.locator(`#tab-${view}`).click();
      assert.equal(await waitForView(page, view, 300000), 'done', `${view}: ${(await page.locator(`#view-${view}`).innerText()).slice(0, 400)}`);
      const titles = await page.$$eval(`#view-${view} h2`, (els) => els.filter((e) => e.offsetParent !== null).map((e) => e.textContent));
      assert.ok(titles.some((t) => title.test(t)), `${view} titles: ${titles.join(' | ')}`);
    }
    const spectraCharts = await page.$$eval('#view-spectra h3', (els) => els.map((e) => e.textContent));
    assert.ok(spectraCharts.some((t) => /^Position error against truth/.test(t)), 'Spectra\'s charts say against truth');
    await page.locator('#tab-log').click();

    // Keep offsets: the CLI's --keep-offsets.
    const kept = summary(F9K, '--truth', SPAN, '--keep-offsets');
    await run(page, () => page.locator('#truth-keep-offsets').check());
    sameAsCli(await fields(page), kept);
    await run(page, () => page.locator('#truth-keep-offsets').uncheck());

    // × removes the truth: the log alone again.
    await run(page, () => page.locator('#truth-chip .chip-remove').click());
    const back = await fields(page);
    assert.equal(await page.locator('#truth-chip [data-out="truth.file"]').count(), 0);
    assert.equal(back['truth.matched'], undefined, 'no truth block');
    for (const k of ['fixed_epochs', 'position.cep50_m', 'position.cep95_m']) close(back[k], k.split('.').reduce((o, p) => o?.[p], alone), `alone ${k}`);
    assert.equal(await page.locator('#view-log canvas.track-canvas').count(), 0, 'no track once the truth is removed');
    assertClean(s);
  } finally {
    await s.context.close();
  }
});

test('two files at once: an NMEA truth marked in the role choice, a CSV truth told by its content', { timeout: 600000 }, async () => {
  const s = await openPage();
  const { page } = s;
  try {
    // Both NMEA: nothing tells them apart, so the page asks; marking SPAN as the truth runs F9K against it.
    await run(page, () => page.setInputFiles('#file-input', [F9K, SPAN]));
    const roles = page.locator('#roles');
    await roles.waitFor({ state: 'visible' });
    await run(page, () => page.locator(`#roles .role-row[data-file="${path.basename(SPAN)}"] input[value="truth"]`).check());
    sameAsCli(await fields(page), summary(F9K, '--truth', SPAN));

    // A CSV chosen with its log (the path a drop takes too): the truth without asking.
    await run(page, () => page.setInputFiles('#file-input', [DRIVE, DRIVE_CSV]));
    assert.equal(await roles.isVisible(), false, 'no role choice: the CSV is a truth');
    const want = summary(DRIVE, '--truth', DRIVE_CSV);
    assert.equal(want.truth.format, 'csv');
    sameAsCli(await fields(page), want);
    assert.ok(await trackPixels(page) > 2000, 'the drive\'s track is drawn');
    assertClean(s);
  } finally {
    await s.context.close();
  }
});

for (const width of [1400, 390]) {
  test(`a log with its truth at ${width} px: no sideways scroll, no serious accessibility violation`, { timeout: 600000 }, async () => {
    // axe-core is injected by Playwright, which needs the CSP bypassed for that one script (tour.test.mjs).
    const context = await browser.newContext({ viewport: { width, height: 900 }, bypassCSP: true });
    const page = await context.newPage();
    try {
      await page.goto(baseUrl);
      await page.waitForFunction(() => document.body.dataset.engine === 'ready', null, { timeout: 30000 });
      await run(page, () => page.setInputFiles('#file-input', F9K));
      await run(page, () => page.setInputFiles('#truth-input', SPAN));
      assert.ok(await trackPixels(page) > 500, 'the track canvas is drawn');
      const { sw, cw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, cw: document.documentElement.clientWidth }));
      assert.ok(sw <= cw, `the page scrolls sideways (${sw} > ${cw})`);
      // The input (the truth's chip, options and roles), the alerts and the Log view with its truth.
      assert.deepEqual(await axeViolations(page, '#main'), []);
    } finally {
      await context.close();
    }
  });
}
