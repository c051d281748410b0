// Several logs at once (issue 13): three simulated logs chosen together (two receivers side by side
// that share an error component, with different models, and a third at another rate) make the
// Compare tab appear; its tables are the CLI's `gpsnoise compare --json` of the same files (the
// core through wasm against the native build), its charts overlay every log's PSD and Allan
// deviation, its exports download; the other views show the first log; one log hides the tab.
//
// Needs site/ (scripts/build-site.sh), Chromium, and target/release/gpsnoise from the same sources.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { ROOT, cli, startSiteAndBrowser, openPage, assertClean, browser, baseUrl } from './harness.mjs';

startSiteAndBrowser();

const dir = mkdtempSync(path.join(os.tmpdir(), 'gpsnoise-compare-'));
const SHARED = ['--shared', '7:2,0.01'];
const LOGS = {
  'roof-a.nmea': ['--hours', '1', '--seed', '11', '--north', '1.5,0.02,0.2', '--east', '1.5,0.02,0.2', '--up', '3,0.02', ...SHARED],
  'roof-b.nmea': ['--hours', '1', '--seed', '12', '--north', '1,0.05,0.3', '--east', '1,0.05,0.3', '--up', '2,0.04', ...SHARED],
  'fast-c.nmea': ['--hours', '0.5', '--rate', '5', '--seed', '13', '--north', '2,0.03', '--east', '2,0.03', '--up', '4,0.03'],
};
const files = Object.entries(LOGS).map(([name, args]) => {
  const p = path.join(dir, name);
  writeFileSync(p, cli(['simulate', ...args]));
  return p;
});
process.on('exit', () => rmSync(dir, { recursive: true, force: true }));

/** data-out values of the Compare view: { path: number | string }. */
const outs = (page) => page.$$eval('#view-compare [data-out]', (els) => Object.fromEntries(els.map((e) => [e.dataset.out, e.dataset.value])));

const close = (got, want, what) => {
  if (want == null) { assert.ok(got == null || got === '', `${what}: ${got} against none`); return; }
  if (typeof want === 'string') { assert.equal(got, want, what); return; }
  const g = Number(got);
  assert.ok(Math.abs(g - want) <= 1e-6 * Math.max(1, Math.abs(want)), `${what}: page ${got}, CLI ${want}`);
};

test('three logs at once: the Compare view is the CLI\'s compare, its charts overlay every log', { timeout: 600000 }, async () => {
  const want = JSON.parse(cli(['compare', ...files, '--json']).toString());
  const s = await openPage();
  const { page } = s;
  try {
    const tab = page.getByRole('tab', { name: 'Compare' });
    assert.equal(await tab.isVisible(), false, 'no Compare tab before several logs');
    await page.setInputFiles('#file-input', files);
    await page.waitForFunction(() => document.querySelector('#view-compare')?.dataset.state === 'done' || document.querySelector('#view-compare')?.dataset.state === 'error', null, { timeout: 300000 });
    assert.equal(await page.evaluate(() => document.querySelector('#view-compare').dataset.state), 'done', await page.locator('#alerts').innerText());
    assert.ok(await tab.isVisible(), 'the Compare tab appears');
    // The other views show the first log, and say so.
    assert.match(await page.locator('#alerts').innerText(), /3 logs loaded[\s\S]*roof-a\.nmea/);
    assert.equal(Number(await page.locator('#view-log [data-field="fixed_epochs"]').first().getAttribute('data-value')), 3600);
    await tab.click();
    assert.match(await page.locator('#view-compare [data-out="compare.first_note"]').innerText(), /roof-a\.nmea/);

    const got = await outs(page);
    want.logs.forEach((r, i) => {
      assert.equal(r.file, files[i]);
      for (const k of ['duration_s', 'fixed_epochs', 'cep50_m', 'cep95_m', 'vertical95_m']) close(got[`compare.logs.${i}.${k}`], r[k], `log ${i} ${k}`);
      close(got[`compare.logs.${i}.rate_hz`], r.receiver.rate_hz, `log ${i} rate`);
      close(got[`compare.logs.${i}.state`], r.receiver.state, `log ${i} state`);
      for (const [axis, a] of Object.entries(r.axes)) {
        for (const k of ['sigma_m', 'beta_per_s', 'tau_e_s', 'white_m']) close(got[`compare.logs.${i}.axes.${axis}.${k}`], a[k], `log ${i} ${axis} ${k}`);
        close(got[`compare.logs.${i}.axes.${axis}.kind`], a.kind ?? '', `log ${i} ${axis} kind`);
      }
    });
    assert.deepEqual(want.logs.map((r) => r.receiver.rate_hz), [1, 1, 5], 'a log at another rate');
    // Every pair overlaps in time (the 5 Hz log's first half hour); the first two share errors.
    assert.deepEqual(want.pairs.map((p) => [p.a, p.b, p.common_epochs]), [[0, 1, 3600], [0, 2, 1800], [1, 2, 1800]]);
    want.pairs.forEach((p, k) => {
      for (const [axis, d] of Object.entries(p.differences)) {
        for (const f of ['mean_m', 'std_m', 'rms_m']) close(got[`compare.pairs.${k}.differences.${axis}.${f}`], d[f], `pair ${k} ${axis} ${f}`);
        const c = p.correlation[axis];
        for (const f of ['r', 'ci_low', 'n_eff']) close(got[`compare.pairs.${k}.correlation.${axis}.${f}`], c[f], `pair ${k} ${axis} ${f}`);
      }
    });
    assert.ok(want.pairs[0].correlation.north.ci_low > 0, 'the shared component correlates the receivers side by side');

    // One PSD and one Allan chart, each with a curve per log; then another axis.
    const legends = () => page.$$eval('#view-compare .chart-block', (bs) => bs.map((b) => b.querySelectorAll('.uplot').length));
    assert.deepEqual(await legends(), [1, 1]);
    const labels = await page.locator('#view-compare .chart-block').first().innerText();
    for (const f of Object.keys(LOGS)) assert.ok(labels.includes(f), `${f} in the PSD chart's legend`);
    await page.selectOption('#cmp-axis', 'up');
    assert.deepEqual(await page.$$eval('#view-compare .chart-block', (bs) => bs.map((b) => b.dataset.chart)), ['psd-up', 'allan-up']);

    // Exports: the rows and the pairs as CSV, everything as JSON, the charts as PNG.
    const downloads = [];
    page.on('download', async (d) => downloads.push({ name: d.suggestedFilename(), text: readFileSync(await d.path()) }));
    await page.locator('#view-compare .export-bar [data-export="csv"]').click();
    await page.locator('#view-compare .export-bar [data-export="json"]').click();
    await page.locator('#view-compare .export-bar [data-export="png"]').click();
    const deadline = Date.now() + 20000;
    while (downloads.length < 5 && Date.now() < deadline) await new Promise((r) => setTimeout(r, 100));
    const names = downloads.map((d) => d.name).sort();
    assert.deepEqual(names, ['roof-a-and-2-more-compare-allan-up.png', 'roof-a-and-2-more-compare-pairs.csv', 'roof-a-and-2-more-compare-psd-up.png', 'roof-a-and-2-more-compare.csv', 'roof-a-and-2-more-compare.json']);
    const csv = downloads.find((d) => d.name === 'roof-a-and-2-more-compare.csv').text.toString('utf8').split('\r\n');
    assert.equal(csv.length, 5, 'a header, three rows and the final line end');
    assert.ok(csv[0].startsWith('file,talkers,sentence_types,rate_hz,state'));
    const doc = JSON.parse(downloads.find((d) => d.name.endsWith('.json')).text.toString('utf8'));
    assert.equal(doc.pairs.length, 3);
    assert.equal(doc.spectra.length, 3);

    // One log again: the tab goes away.
    await page.setInputFiles('#file-input', files[0]);
    await page.waitForFunction(() => document.querySelector('#tab-compare').hidden && document.body.dataset.state === 'done', null, { timeout: 60000 });
    assert.equal(await page.getByRole('tab', { name: 'Log' }).getAttribute('aria-selected'), 'true', 'the Log view is shown again');
    assertClean(s);
  } finally {
    await s.context.close();
  }
});

const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js', { paths: [ROOT] });

for (const width of [1400, 390]) {
  test(`the Compare view at ${width} px: no sideways scroll, no serious accessibility violation`, { timeout: 600000 }, async () => {
    // axe-core is injected by Playwright, which needs the CSP bypassed for that one script (tour.test.mjs).
    const context = await browser.newContext({ viewport: { width, height: 900 }, bypassCSP: true });
    const page = await context.newPage();
    try {
      await page.goto(baseUrl);
      await page.waitForFunction(() => document.body.dataset.engine === 'ready', null, { timeout: 30000 });
      await page.setInputFiles('#file-input', files);
      await page.waitForFunction(() => document.querySelector('#view-compare')?.dataset.state === 'done', null, { timeout: 300000 });
      await page.getByRole('tab', { name: 'Compare' }).click();
      const { sw, cw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, cw: document.documentElement.clientWidth }));
      assert.ok(sw <= cw, `the page scrolls sideways (${sw} > ${cw})`);
      await page.addScriptTag({ path: AXE });
      const violations = await page.evaluate(async () => {
        // eslint-disable-next-line no-undef
        const r = await axe.run('#view-compare', { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa'] } });
        return r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical').map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(' | ')}`);
      });
      assert.deepEqual(violations, []);
    } finally {
      await context.close();
    }
  });
}
