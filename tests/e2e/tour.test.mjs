// A tour of the page as a first-time user takes it (issue 11): the sample, then every view, at a
// desktop width (1400 px) and a phone width (390 px). In every view: no sideways scrolling of the
// page, an export control, no serious or critical accessibility violation (axe-core's WCAG 2 A/AA
// rules), no console error and no request outside the origin.
//
// axe-core is injected into the page by Playwright, which needs the context to bypass the page's
// CSP for that one script (the CSP itself is checked by page.test.mjs); requests are watched all
// the same.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { ROOT, startSiteAndBrowser, browser, baseUrl, waitForView } from './harness.mjs';

startSiteAndBrowser();

const require = createRequire(import.meta.url);
const AXE = require.resolve('axe-core/axe.min.js', { paths: [ROOT] });
const VIEWS = [['Log', 'log'], ['Spectra', 'spectra'], ['Planner', 'planner'], ['Identification', 'identify'], ['Filter', 'filter'], ['Teaching', 'teaching']];

for (const width of [1400, 390]) {
  test(`a tour of every view with the sample at ${width} px: no sideways scroll, an export, no serious accessibility violation, no console error, no foreign request`, { timeout: 600000 }, async () => {
    const context = await browser.newContext({ viewport: { width, height: 900 }, bypassCSP: true });
    const page = await context.newPage();
    const problems = [];
    const foreign = [];
    const origin = new URL(baseUrl).origin;
    page.on('console', (m) => { if (m.type() === 'error') problems.push(`console.error: ${m.text()}`); });
    page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
    context.on('request', (r) => { const u = r.url(); if (!u.startsWith(`${origin}/`) && !u.startsWith('blob:') && !u.startsWith('data:')) foreign.push(u); });
    try {
      await page.goto(baseUrl);
      await page.waitForFunction(() => document.body.dataset.engine === 'ready', null, { timeout: 30000 });
      await page.click('#sample-btn');
      await page.waitForFunction(() => document.body.dataset.state === 'done', null, { timeout: 120000 });
      await page.addScriptTag({ path: AXE });
      const report = [];
      for (const [label, view] of VIEWS) {
        await page.getByRole('tab', { name: label }).click();
        if (view !== 'log') assert.equal(await waitForView(page, view, 300000), 'done', `${view} computed`);
        const { sw, cw } = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, cw: document.documentElement.clientWidth }));
        assert.ok(sw <= cw, `${view} at ${width} px: the page scrolls sideways (${sw} > ${cw})`);
        const exports = await page.locator(`#view-${view} [data-export]`).count();
        assert.ok(exports > 0, `${view}: an export control`);
        const violations = await page.evaluate(async (sel) => {
          // eslint-disable-next-line no-undef
          const r = await axe.run(sel, { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa'] } });
          return r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical')
            .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(' | ')}`);
        }, `#view-${view}`);
        report.push(...violations.map((v) => `${view}: ${v}`));
      }
      assert.deepEqual(report, [], 'no serious or critical accessibility violation');
      assert.deepEqual(problems, [], 'no console error or page error');
      assert.deepEqual(foreign, [], 'no request outside the origin');
    } finally {
      await context.close();
    }
  });
}
