// Browser tests of the GPS Noise Lab page: node --test tests/e2e/
//
// Needs: site/ assembled by scripts/build-site.sh (run here first unless SKIP_BUILD=1; it needs
// pkg/ from `wasm-pack build --target web`), the CLI target/release/gpsnoise (`cargo build --release`;
// GPSNOISE_BIN overrides the path), playwright-core from node_modules and a system Chromium
// (`command -v chromium`, or CHROMIUM=/path). Never downloads a browser.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, readdirSync, mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { ROOT, baseUrl, browser, startSiteAndBrowser, openPage, assertClean, canvasStats } from './harness.mjs';

const LOG = path.join(ROOT, 'tests', 'data', 'logs', 'gpsd_telit-he910.log');
const CLI = process.env.GPSNOISE_BIN || path.join(ROOT, 'target', 'release', 'gpsnoise');
const HEADERS = JSON.parse(readFileSync(path.join(ROOT, 'pkg-config', 'headers.json'), 'utf8'));
const REL = 1e-9;

startSiteAndBrowser();

async function waitForResults(page, timeout = 60000) {
  await page.waitForFunction(() => ['done', 'error'].includes(document.body.dataset.state), null, { timeout });
}

// A path under a null object (e.g. velocity.up.mean_mps when velocity.up is null) reads as null.
const getPath = (obj, p) => p.split('.').reduce((o, k) => (o == null ? o : o[k]), obj);

/**
 * Numbers equal to `rel` relative. One exception: about the mean position (reference kind "mean"
 * or "mean_horizontal") each axis' mean error is zero up to rounding (~1e-9 m, different in the
 * native and wasm builds); a relative comparison of rounding noise is meaningless, so those
 * `*.mean_m` values only need to agree to 1e-6 m.
 */
function assertSameValue(field, shown, expected, { rel = REL, absMetric = 0, cli } = {}) {
  if (typeof expected === 'number') {
    const got = Number(shown);
    assert.ok(shown !== '' && Number.isFinite(got), `${field}: shown ${JSON.stringify(shown)}, expected ${expected}`);
    const tol = rel * Math.abs(expected);
    const zeroMean = /^position\.\w+\.mean_m$/.test(field) && ['mean', 'mean_horizontal'].includes(cli?.reference?.kind);
    const metric = /^(position|velocity)\./.test(field);
    const d = Math.abs(got - expected);
    const ok = got === expected || d <= tol || (zeroMean && d <= 1e-6) || (metric && d <= absMetric);
    assert.ok(ok, `${field}: shown ${got}, CLI ${expected} (relative difference ${Math.abs(got - expected) / Math.abs(expected)})`);
  } else if (typeof expected === 'boolean') {
    assert.equal(shown, String(expected), field);
  } else if (expected === null) {
    assert.equal(shown, '', `${field}: CLI has null`);
  } else if (typeof expected === 'string') {
    assert.equal(shown, expected, field);
  } else {
    assert.fail(`${field}: shown ${JSON.stringify(shown)} but the CLI summary has ${JSON.stringify(expected)} there`);
  }
}

/** The CLI's summary of a file (with extra CLI arguments). */
function cliSummary(file, extra = []) {
  if (!existsSync(CLI)) assert.fail(`The CLI ${CLI} is missing: run \`cargo build --release\` first (or set GPSNOISE_BIN).`);
  return JSON.parse(execFileSync(CLI, ['summary', file, ...extra, '--json'], { encoding: 'utf8', maxBuffer: 256 << 20 }));
}

/**
 * Compare every [data-field] on the page with the CLI summary; check that the required fields are
 * there and that the page shows no dropped-line reason the CLI does not report. Returns the fields.
 */
async function assertPageMatches(page, cli, { rel = REL, absMetric = 0, required = [] } = {}) {
  const shown = await page.$$eval('[data-field]', (els) => els.map((e) => [e.dataset.field, e.dataset.value]));
  const fields = new Map(shown);
  assert.equal(fields.size, shown.length, 'each data-field appears once');
  const need = ['epochs', 'fixed_epochs', 'lines', 'bytes', ...required,
    ...Object.keys(cli.rejected || {}).map((k) => `rejected.${k}`),
    ...Object.keys(cli.not_used || {}).map((k) => `not_used.${k}`),
    ...Object.keys(cli.sentences || {}).map((k) => `sentences.${k}`)];
  for (const f of need) assert.ok(fields.has(f), `the page shows ${f}`);
  for (const [field, value] of fields) assertSameValue(field, value, getPath(cli, field), { rel, absMetric, cli });
  for (const group of ['rejected', 'not_used']) {
    const onPage = [...fields.keys()].filter((f) => f.startsWith(`${group}.`)).map((f) => f.slice(group.length + 1)).sort();
    assert.deepEqual(onPage, Object.keys(cli[group] || {}).sort(), `${group} reasons`);
  }
  assert.equal(await page.locator('.diagnostics > li').count(), (cli.diagnostics || []).length, 'one entry per diagnostic');
  return fields;
}

/** Start a run and wait until the page has finished it (done or error). */
async function runAndWait(page, action, timeout = 60000) {
  await page.evaluate(() => { delete document.body.dataset.state; });
  await action();
  await waitForResults(page, timeout);
}

test('the served page sends the headers of pkg-config/headers.json', async () => {
  const res = await fetch(baseUrl);
  for (const [name, value] of Object.entries(HEADERS)) assert.equal(res.headers.get(name), value, name);
  const wasm = await fetch(new URL('pkg/gpsnoise_bg.wasm', baseUrl));
  assert.equal(wasm.headers.get('content-type'), 'application/wasm');
  const js = await fetch(new URL('app.js', baseUrl));
  assert.match(js.headers.get('content-type'), /^text\/javascript/);
});

test('the telit log: the page shows the numbers of `gpsnoise summary --json`, draws the charts, stays on its origin', { timeout: 120000 }, async () => {
  const cli = cliSummary(LOG);
  assert.ok(cli.fixed_epochs > 0, 'the telit log has fixed epochs');

  const ctx = await openPage();
  const { page } = ctx;
  try {
    await runAndWait(page, () => page.setInputFiles('#file-input', LOG));
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'done');

    // Every number (and string) the page labels with a summary path equals the CLI's.
    await assertPageMatches(page, cli, { required: ['position.north.std_m', 'position.cep50_m', 'position.up.rms_m'] });

    // No error region for a good log.
    assert.equal(await page.locator('#alerts .alert-error').count(), 0, 'no error shown');

    // Charts: position, scatter, distribution, velocity; drawn with series colours.
    await page.waitForTimeout(300);
    const canvases = await canvasStats(page);
    assert.ok(canvases.length >= 3, `at least 3 uPlot charts (got ${canvases.length})`);
    for (const [i, c] of canvases.entries()) {
      assert.ok(c.width > 100 && c.height > 100, `chart ${i} has a size (${c.width}x${c.height})`);
      assert.ok(c.coloured > 200, `chart ${i} has drawn series (${c.coloured} coloured pixels)`);
    }

    // Interactions: drag-zoom the first time chart, then reset with a double click.
    const over = page.locator('.uplot .u-over').first();
    await over.scrollIntoViewIfNeeded();
    const box = await over.boundingBox();
    await page.mouse.move(box.x + box.width * 0.3, box.y + box.height / 2);
    const legend = await page.locator('.uplot .u-legend').first().innerText();
    assert.match(legend, /North[\s\S]*m/, 'the legend reads out values at the cursor');
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.5, box.y + box.height / 2, { steps: 4 });
    await page.mouse.up();
    const reset = page.getByRole('button', { name: 'Reset zoom' }).first();
    assert.equal(await reset.isEnabled(), true, 'zoomed in');
    await page.mouse.dblclick(box.x + box.width * 0.4, box.y + box.height / 2);
    assert.equal(await reset.isDisabled(), true, 'zoom reset');

    assert.ok([...ctx.requests].some((u) => u.endsWith('/pkg/gpsnoise_bg.wasm')), 'the wasm was loaded (requests are being observed)');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

test('the sample button analyses a synthetic 24 h 1 Hz log: 86 400 fixed epochs, as `gpsnoise simulate | gpsnoise summary`', { timeout: 240000 }, async () => {
  const dir = mkdtempSync(path.join(tmpdir(), 'gpsnoise-e2e-'));
  let cli;
  try {
    const sim = path.join(dir, 'sample.nmea');
    if (!existsSync(CLI)) assert.fail(`The CLI ${CLI} is missing: run \`cargo build --release\` first (or set GPSNOISE_BIN).`);
    writeFileSync(sim, execFileSync(CLI, ['simulate'], { maxBuffer: 256 << 20 }));
    cli = cliSummary(sim);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  assert.equal(cli.fixed_epochs, 86400);

  const ctx = await openPage();
  const { page } = ctx;
  try {
    await runAndWait(page, () => page.getByRole('button', { name: 'Try the sample' }).click(), 200000);
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'done', await page.locator('#alerts').innerText());
    assert.equal(await page.getAttribute('[data-field="fixed_epochs"]', 'data-value'), '86400');
    assert.equal(await page.getAttribute('[data-field="epochs"]', 'data-value'), '86400');
    await assertPageMatches(page, cli, { required: ['position.north.std_m', 'position.cep50_m', 'position.up.rms_m'] });
    const canvases = await canvasStats(page);
    assert.ok(canvases.length >= 3 && canvases.every((c) => c.coloured > 200), 'charts drawn');
    assert.match(await page.locator('.chart-note').first().innerText(), /minimum and maximum per pixel column/, 'says that the series is decimated');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

test('options: ticking "Ignore checksums" and giving a reference re-run the analysis, as the CLI\'s flags do', { timeout: 120000 }, async () => {
  const file = path.join(ROOT, 'tests', 'data', 'logs', 'gpsd_firefly-II.log');
  const plain = cliSummary(file);
  assert.ok(plain.rejected?.bad_checksum > 0, 'this log has bad checksums');
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await runAndWait(page, () => page.setInputFiles('#file-input', file));
    await assertPageMatches(page, plain);

    await runAndWait(page, () => page.getByLabel('Ignore checksums').check());
    await assertPageMatches(page, cliSummary(file, ['--ignore-checksums']));

    const ref = { lat: '37.261', lon: '-121.9612', h: '56.25' };
    await page.getByLabel('Latitude (°)').fill(ref.lat);
    await page.getByLabel('Longitude (°)').fill(ref.lon);
    await runAndWait(page, async () => {
      await page.getByLabel('Height (m)').fill(ref.h);
      await page.getByLabel('Height (m)').press('Enter');
    });
    const withRef = cliSummary(file, ['--ignore-checksums', '--reference', `${ref.lat},${ref.lon},${ref.h}`]);
    assert.equal(withRef.reference.kind, 'user');
    await assertPageMatches(page, withRef);
    assert.match(await page.locator('[data-field="reference.kind"]').innerText(), /given/);

    // An incomplete reference is refused in the page, without a run.
    await page.getByLabel('Height (m)').fill('');
    await page.getByLabel('Height (m)').press('Enter');
    assert.match(await page.locator('#ref-error').innerText(), /latitude, longitude and height/);
    assert.equal(await page.getByLabel('Height (m)').getAttribute('aria-invalid'), 'true');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

// The native and wasm builds may differ in the last digits (different libm): for metre and m/s
// statistics, differences under 1 micrometre are accepted here (some logs have nanometre scatter).
test('every committed log is shown without error and matches the CLI (metres and m/s to 1e-6 absolute)', { timeout: 300000 }, async () => {
  const dir = path.join(ROOT, 'tests', 'data', 'logs');
  const ctx = await openPage();
  const { page } = ctx;
  try {
    for (const name of readdirSync(dir).sort()) {
      const file = path.join(dir, name);
      const cli = cliSummary(file);
      await runAndWait(page, () => page.setInputFiles('#file-input', file));
      assert.equal(await page.evaluate(() => document.body.dataset.state), 'done', `${name}: ${await page.locator('#alerts').innerText()}`);
      await assertPageMatches(page, cli, { absMetric: 1e-6 }).catch((e) => { e.message = `${name}: ${e.message}`; throw e; });
    }
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

test('dropping a file of garbage bytes shows the error region, and the page keeps working', { timeout: 120000 }, async () => {
  const ctx = await openPage();
  const { page } = ctx;
  try {
    // Deterministic pseudo-random bytes (no NMEA in there).
    let x = 0x2545f491;
    const bytes = Array.from({ length: 48 * 1024 }, () => { x ^= x << 13; x ^= x >>> 17; x ^= x << 5; return x & 0xff; });
    const dataTransfer = await page.evaluateHandle((b) => {
      const dt = new DataTransfer();
      dt.items.add(new File([new Uint8Array(b)], 'garbage.bin', { type: 'application/octet-stream' }));
      return dt;
    }, bytes);
    await page.dispatchEvent('main', 'dragenter', { dataTransfer });
    assert.equal(await page.locator('#drop-overlay').isVisible(), true, 'the drop overlay shows while dragging');
    await page.dispatchEvent('main', 'dragover', { dataTransfer });
    await runAndWait(page, () => page.dispatchEvent('main', 'drop', { dataTransfer }));

    const alert = page.locator('#alerts .alert-error');
    await alert.first().waitFor({ state: 'visible', timeout: 10000 });
    assert.match(await alert.first().innerText(), /garbage\.bin/);
    assert.equal(await page.locator('#drop-overlay').isVisible(), false, 'overlay gone');
    assert.equal(await page.getAttribute('[data-field="fixed_epochs"]', 'data-value'), '0');

    // Still alive: a real log afterwards gives results and clears the error.
    await page.setInputFiles('#file-input', LOG);
    await page.waitForFunction(() => document.querySelector('[data-field="fixed_epochs"]')?.dataset.value !== '0', null, { timeout: 60000 });
    assert.equal(await page.locator('#alerts .alert-error').count(), 0, 'error cleared by the next run');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

test('a WebAssembly load failure is shown in the page', { timeout: 60000 }, async () => {
  const context = await browser.newContext();
  try {
    await context.route('**/pkg/gpsnoise_bg.wasm', (route) => route.fulfill({ status: 404, body: 'gone' }));
    const page = await context.newPage();
    const pageErrors = [];
    page.on('pageerror', (e) => pageErrors.push(e.message));
    await page.goto(baseUrl);
    await page.waitForFunction(() => document.body.dataset.engine === 'failed', null, { timeout: 30000 });
    const alert = page.locator('#alerts .alert-error');
    await alert.first().waitFor({ state: 'visible' });
    assert.match(await alert.first().innerText(), /could not start[\s\S]*WebAssembly core could not be loaded/);
    // Trying anyway explains again instead of hanging.
    await page.getByRole('button', { name: 'Try the sample' }).click();
    assert.equal(await page.locator('#progress').isVisible(), false);
    assert.equal(await alert.count(), 1);
    assert.deepEqual(pageErrors, []);
  } finally {
    await context.close();
  }
});
