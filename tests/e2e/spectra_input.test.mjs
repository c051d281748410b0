// The Spectra view refuses an invalid number of segments where it is typed (issue 11: −3 became
// 10 × 8 192 in silence): the field is marked invalid, the message says why, nothing is computed;
// a valid number computes again with exactly that many segments.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startSiteAndBrowser, openPage, assertClean, outputs, recompute, selectIn, waitForView } from './harness.mjs';

startSiteAndBrowser();

test('Spectra: "Segments by number" with −3 or 2.5 is refused where typed; 4 gives 4 segments', { timeout: 300000 }, async () => {
  const s = await openPage();
  const { page } = s;
  try {
    await page.click('#sample-btn');
    await page.waitForFunction(() => document.body.dataset.state === 'done', null, { timeout: 120000 });
    await page.getByRole('tab', { name: 'Spectra' }).click();
    assert.equal(await waitForView(page, 'spectra'), 'done');
    await recompute(page, 'spectra', () => selectIn(page, 'sp-segmode', 'count'));
    for (const bad of ['-3', '2.5']) {
      await page.locator('#sp-count').fill(bad);
      await page.waitForFunction(() => document.querySelector('#view-spectra').dataset.state === 'error', null, { timeout: 30000 });
      assert.equal(await page.locator('#sp-count').getAttribute('aria-invalid'), 'true', `${bad}: the field is marked`);
      assert.match(await page.locator('#view-spectra').innerText(), /number of segments must be a whole number of at least 1/);
    }
    await recompute(page, 'spectra', () => page.locator('#sp-count').fill('4'));
    assert.equal(await page.locator('#sp-count').getAttribute('aria-invalid'), null);
    const out = await outputs(page, 'spectra');
    assert.equal(out.get('psd.north_m.n_segments'), 4, 'exactly the segments asked for');
    assertClean(s);
  } finally {
    await s.context.close();
  }
});
