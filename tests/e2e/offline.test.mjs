// Offline use (issue 11): after one visit the service worker (www/sw.js) serves the whole site, so
// that with no network at all the page reloads, tries the sample and every view computes; a changed
// build is installed during the next visit and runs on the one after; no request leaves the origin.
//
// The site is served from a copy (startSiteAndBrowser's `root`) that this test takes away (the
// server then answers 404 to everything) and changes (a new build, its sw.js rewritten by
// scripts/sw-manifest.mjs as build-site.sh does).

import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { ROOT, baseUrl, startSiteAndBrowser, openPage, assertClean, waitForView, outputs } from './harness.mjs';

const dir = mkdtempSync(path.join(tmpdir(), 'gpsnoise-offline-'));
const served = path.join(dir, 'site');
const away = path.join(dir, 'away');
startSiteAndBrowser({ root: served });
after(() => rmSync(dir, { recursive: true, force: true }));

const version = (site) => JSON.parse(/const BUILD = (\{.*\});/.exec(readFileSync(path.join(site, 'sw.js'), 'utf8'))[1]).version;
const cacheKeys = (page) => page.evaluate(() => caches.keys());

/** Reload and wait for the core; the navigation's response. */
async function reload(page) {
  const response = await page.reload();
  await page.waitForFunction(() => ['ready', 'failed'].includes(document.body.dataset.engine), null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => document.body.dataset.engine), 'ready', await page.locator('#alerts').innerText());
  return response;
}

test('after one visit the page works with no network: reload, the sample, Log, Spectra and Teaching', { timeout: 300000 }, async () => {
  const ctx = await openPage();
  const { context, page } = ctx;
  try {
    // First visit: the worker installs this build's cache and takes control of the page.
    await page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 30000 });
    const v1 = version(served);
    assert.deepEqual(await cacheKeys(page), [`gpsnoise-${v1}`], 'one cache, named by the build');
    const files = JSON.parse(/const BUILD = (\{.*\});/.exec(readFileSync(path.join(served, 'sw.js'), 'utf8'))[1]).files;
    for (const f of ['index.html', 'app.js', 'worker.js', 'pkg/gpsnoise.js', 'pkg/gpsnoise_bg.wasm', 'vendor/uPlot.esm.js', 'views/spectra.js']) {
      assert.ok(files.includes(f), `${f} is cached`);
    }

    // No network, and nothing on the server either.
    await context.setOffline(true);
    renameSync(served, away);
    const response = await reload(page);
    assert.ok(response.fromServiceWorker(), 'the page came from the service worker');
    await page.evaluate(() => { delete document.body.dataset.state; });
    await page.getByRole('button', { name: 'Try the sample' }).click();
    await page.waitForFunction(() => ['done', 'error'].includes(document.body.dataset.state), null, { timeout: 200000 });
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'done', await page.locator('#alerts').innerText());
    assert.equal(await page.getAttribute('[data-field="fixed_epochs"]', 'data-value'), '86400', 'Log: the sample\'s 86 400 fixed epochs');

    await page.getByRole('tab', { name: 'Spectra' }).click();
    assert.equal(await waitForView(page, 'spectra'), 'done', await page.locator('#view-spectra').innerText());
    const psd = (k) => spectra.get(`psd.north_m.${k}`);
    const spectra = await outputs(page, 'spectra');
    assert.equal(psd('n_runs'), 1, 'Spectra: the sample has no gaps');
    assert.equal(psd('n_samples_used'), (psd('n_segments') - 1) * (psd('nperseg') - psd('noverlap')) + psd('nperseg'), 'Spectra: the samples its segments cover');

    await page.getByRole('tab', { name: 'Teaching' }).click();
    assert.equal(await waitForView(page, 'teaching'), 'done', await page.locator('#view-teaching').innerText());
    assert.equal(JSON.parse((await outputs(page, 'teaching')).get('kf.options')).seed, 1, 'Teaching: the paper\'s simulation ran');
    assertClean(ctx);
  } finally {
    if (existsSync(away)) renameSync(away, served);
    await context.setOffline(false);
    await context.close();
  }
});

test('a changed build is installed during the next visit and runs on the one after; the old cache is deleted', { timeout: 120000 }, async () => {
  const ctx = await openPage();
  const { page } = ctx;
  try {
    await page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 30000 });
    const v1 = version(served);
    assert.deepEqual(await cacheKeys(page), [`gpsnoise-${v1}`]);

    // A new build: a changed index.html, and sw.js rewritten as build-site.sh writes it.
    const index = path.join(served, 'index.html');
    writeFileSync(index, readFileSync(index, 'utf8').replace('<title>GPS Noise Lab</title>', '<title>GPS Noise Lab, new build</title>'));
    const v2 = execFileSync(process.execPath, [path.join(ROOT, 'scripts', 'sw-manifest.mjs'), served], { encoding: 'utf8' }).trim();
    assert.notEqual(v2, v1, 'a changed file changes the version');
    assert.equal(version(served), v2);

    // The next visit still runs the cached build, finds the new worker, which takes over and
    // deletes the old cache; the page says a reload runs the new version.
    await reload(page);
    assert.equal(await page.title(), 'GPS Noise Lab');
    await page.waitForFunction(async (key) => JSON.stringify(await caches.keys()) === JSON.stringify([key]), `gpsnoise-${v2}`, { timeout: 30000 });
    await page.getByText('A new version of GPS Noise Lab is ready').waitFor({ timeout: 10000 });

    await reload(page);
    assert.equal(await page.title(), 'GPS Noise Lab, new build', 'the visit after runs the new build');
    assertClean(ctx);
  } finally {
    await ctx.context.close();
  }
});

test('the service worker is allowed by the unchanged CSP and leaves other origins alone', () => {
  const csp = JSON.parse(readFileSync(path.join(ROOT, 'pkg-config', 'headers.json'), 'utf8'))['Content-Security-Policy'];
  assert.match(csp, /(^|; )worker-src 'self'(;|$)/, 'worker-src \'self\' allows /sw.js');
  assert.match(csp, /(^|; )default-src 'self'(;|$)/);
  assert.ok(baseUrl.startsWith('http://127.0.0.1:'), 'served on localhost: a secure context, where service workers run');
});
