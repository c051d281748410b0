// Bounded memory in the page (issue 14): node --test tests/e2e/
//
// Same needs as page.test.mjs (site/ from scripts/build-site.sh unless SKIP_BUILD=1,
// playwright-core, a system Chromium).
//
// What is checked against what:
// - a log larger than the page's limit (a sparse file: its size is real, its bytes cost nothing)
//   is refused before any byte is read, with a message naming its size, the limit and the
//   command line; the page then reads the next file;
// - a failure of the core that leaves it unusable (a panic, and the path a failed allocation
//   takes: both trap in wasm; triggered by the worker's `testFault` message, which the page never
//   sends) shows a message, the worker is replaced (the wasm loaded again) and the next file is
//   read as before, with the same summary.

import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, openSync, ftruncateSync, closeSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { ROOT, startSiteAndBrowser, openPage } from './harness.mjs';

startSiteAndBrowser();

const LOG = path.join(ROOT, 'tests', 'data', 'logs', 'gpsd_quectel-l76k-nmea.log');
const MAX_LOG_BYTES = 500e6; // www/worker.js
const dir = mkdtempSync(path.join(tmpdir(), 'gpsnoise-memory-'));
after(() => rmSync(dir, { recursive: true, force: true }));

async function openLog(page, file) {
  await page.evaluate(() => { delete document.body.dataset.state; });
  await page.setInputFiles('#file-input', file);
  await page.waitForFunction(() => ['done', 'error'].includes(document.body.dataset.state), null, { timeout: 120000 });
  return page.evaluate(() => document.body.dataset.state);
}

const alertsText = (page) => page.locator('#alerts').innerText();
const fixedEpochs = (page) => page.locator('#view-log [data-field="fixed_epochs"]').first().getAttribute('data-value');

test('a log too large for the page is refused before reading, naming its size, the limit and the CLI', async () => {
  const big = path.join(dir, 'huge.nmea');
  const fd = openSync(big, 'w');
  ftruncateSync(fd, MAX_LOG_BYTES + 50e6);
  closeSync(fd);
  const p = await openPage();
  const progress = [];
  await p.page.exposeFunction('__progressSeen', (t) => progress.push(t));
  await p.page.evaluate(() => new MutationObserver(() => {
    const l = document.querySelector('#progress-label')?.textContent || '';
    if (/\d+ %/.test(l)) window.__progressSeen(l);
  }).observe(document.body, { subtree: true, childList: true, characterData: true }));
  const t0 = Date.now();
  assert.equal(await openLog(p.page, big), 'error');
  assert.ok(Date.now() - t0 < 5000, 'refused at once');
  const text = await alertsText(p.page);
  assert.match(text, /huge\.nmea is 550 MB, more than the 500 MB/, text);
  assert.match(text, /gpsnoise summary FILE/, text);
  assert.deepEqual(progress.filter((l) => !/ 0 %/.test(l)), [], 'no byte was read');
  // The next file is read.
  assert.equal(await openLog(p.page, LOG), 'done');
  assert.deepEqual(p.problems, []);
  await p.context.close();
});

for (const [kind, what] of [['panic', 'a panic'], ['alloc', 'a failed allocation']]) {
  test(`after ${what} in the core the worker is replaced and the page reads the next file`, async () => {
    const p = await openPage();
    assert.equal(await openLog(p.page, LOG), 'done');
    const before = await fixedEpochs(p.page);
    const worker = p.page.workers().find((w) => w.url().endsWith('/worker.js'));
    assert.ok(worker, 'the page has its worker');
    await worker.evaluate((k) => self.dispatchEvent(new MessageEvent('message', { data: { type: 'testFault', id: -1, kind: k } })), kind);
    await p.page.waitForFunction(() => document.querySelector('[data-alert-id="engine-restart"]'), null, { timeout: 30000 });
    const text = await alertsText(p.page);
    assert.match(text, /The analysis engine failed and was restarted/, text);
    assert.match(text, /Internal error in the WebAssembly core/, text);
    await p.page.waitForFunction(() => document.body.dataset.engine === 'ready', null, { timeout: 30000 });
    assert.equal(p.page.workers().filter((w) => w.url().endsWith('/worker.js')).length, 1, 'one worker: the broken one is gone');
    assert.equal(await openLog(p.page, LOG), 'done');
    assert.equal(await fixedEpochs(p.page), before, 'the same summary as before the failure');
    // The only errors are the core's own report of what it was made to do.
    assert.deepEqual(p.problems.filter((m) => !/testFault|memory allocation of|unreachable/.test(m)), []);
    await p.context.close();
  });
}
