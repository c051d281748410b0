// Exports (issue 11): a view's data as CSV and JSON and its charts as PNG, named after the log and
// the view. The Teaching view's CSV is byte for byte `gpsnoise paper-sim --csv` with the same
// options (the core's writer, run again in the worker); the Planner's JSON holds the plans the
// CLI gives; every PNG is a PNG of a drawn chart.
//
// Needs site/ (scripts/build-site.sh), Chromium, and target/release/gpsnoise from the same sources.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { ROOT, startSiteAndBrowser, openPage, assertClean, waitForView } from './harness.mjs';

startSiteAndBrowser();

const CLI = path.join(ROOT, 'target', 'release', 'gpsnoise');
const cli = (args) => {
  const r = spawnSync(CLI, args, { encoding: 'utf8', maxBuffer: 1 << 30 });
  if (r.status !== 0) throw new Error(`gpsnoise ${args.join(' ')} failed (${r.status}): ${r.stderr}`);
  return r.stdout;
};

/** Click an export button of a view and collect the files it downloads: [{ name, bytes }]. */
async function exported(page, view, kind, count = 1) {
  const files = [];
  const done = new Promise((resolve) => {
    page.on('download', async function onDownload(d) {
      files.push({ name: d.suggestedFilename(), bytes: readFileSync(await d.path()) });
      if (files.length === count) { page.off('download', onDownload); resolve(); }
    });
  });
  await page.locator(`#view-${view} .export-bar [data-export="${kind}"]`).click();
  await done;
  return files;
}

const isPng = (b) => b.length > 1000 && b.subarray(0, 8).equals(Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]));

test('Teaching exports the run: CSV = gpsnoise paper-sim --csv, JSON with the bands, every chart as PNG', { timeout: 300000 }, async () => {
  const s = await openPage();
  const { page } = s;
  try {
    await page.getByRole('tab', { name: 'Teaching' }).click();
    assert.equal(await waitForView(page, 'teaching'), 'done');
    const [csv] = await exported(page, 'teaching', 'csv');
    assert.equal(csv.name, 'gpsnoise-teaching-seed1.csv');
    assert.equal(csv.bytes.toString('utf8'), cli(['paper-sim', '--csv']), 'the page\'s CSV is the CLI\'s, byte for byte');
    const [json] = await exported(page, 'teaching', 'json');
    const doc = JSON.parse(json.bytes.toString('utf8'));
    const want = JSON.parse(cli(['paper-sim', '--json']));
    assert.deepEqual(doc.mean_nees_band95, want.mean_nees_band95, 'the band of a mean NEES');
    assert.deepEqual(doc.runs.map((r) => r.mean_nees), want.runs.map((r) => r.mean_nees));
    const pngs = await exported(page, 'teaching', 'png', 10);
    assert.equal(new Set(pngs.map((f) => f.name)).size, 10, 'ten charts, ten names');
    for (const f of pngs) assert.ok(f.name.startsWith('gpsnoise-teaching-seed1-') && isPng(f.bytes), `${f.name} is a PNG`);
    assertClean(s);
  } finally {
    await s.context.close();
  }
});

test('Planner exports its answers and Fig. 1 as CSV, everything as JSON (equal to gpsnoise plan --json), the charts as PNG', { timeout: 300000 }, async () => {
  const s = await openPage();
  const { page } = s;
  try {
    await page.getByRole('tab', { name: 'Planner' }).click();
    assert.equal(await waitForView(page, 'planner'), 'done');
    const csvs = await exported(page, 'planner', 'csv', 2);
    assert.deepEqual(csvs.map((f) => f.name).sort(), ['gpsnoise-planner-answers.csv', 'gpsnoise-planner-figure1.csv']);
    const answers = csvs.find((f) => f.name.endsWith('answers.csv')).bytes.toString('utf8').trim().split('\r\n');
    assert.equal(answers[0], 'part,axis,quantity,value');
    const want = JSON.parse(cli(['plan', '--model', 'gm1', '--beta', '0.002', '--eps-b', '0.01', '--eps-r', '0.2', '--json']));
    const row = answers.find((l) => l.startsWith('psd_plan,,record_s,'));
    assert.ok(Math.abs(Number(row.split(',')[3]) / want.record_s - 1) < 1e-12, `${row} vs ${want.record_s}`);
    const fig = csvs.find((f) => f.name.endsWith('figure1.csv')).bytes.toString('utf8').trim().split('\r\n');
    assert.equal(fig[0], 'panel,curve,x_name,x,y_name,y');
    assert.ok(['a', 'b', 'c', 'd'].every((p) => fig.some((l) => l.startsWith(`${p},`))), 'all four panels');
    const [json] = await exported(page, 'planner', 'json');
    const doc = JSON.parse(json.bytes.toString('utf8'));
    assert.ok(Math.abs(doc.plan.record_s / want.record_s - 1) < 1e-12);
    assert.ok(doc.figure.a && doc.accuracy.record_s > 0);
    const pngs = await exported(page, 'planner', 'png', 4);
    for (const f of pngs) assert.ok(/^gpsnoise-planner-fig1[abcd]\.png$/.test(f.name) && isPng(f.bytes), `${f.name} is a PNG`);
    assertClean(s);
  } finally {
    await s.context.close();
  }
});
