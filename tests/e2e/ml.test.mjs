// Browser test of maximum likelihood beside the PSD fit in the Identification view:
// node --test tests/e2e/ml.test.mjs (same needs as identify.test.mjs: site/ built, Chromium, and
// target/release/gpsnoise built from the same sources as pkg/).
//
// What is checked against what:
// - the page's ML numbers (per axis the selected kind, σ, τ_e, the white floor and the standard
//   errors, in the side-by-side table) against the wasm core's analyze() run in node on the same
//   bytes (the page's own binary: equal to 1e-12, so the page computes none of them), and against
//   `gpsnoise analyze FILE --json` (the native build): the same kind and method, σ and τ_e within
//   1e-3 of their standard error. Not 1e-9: the ML search stops within 1e-4 in its
//   log-parameters, and the native and wasm builds' exp/sin differ in the last bits, so the two
//   searches stop at nearby points of a flat maximum (measured up to 7e-6 relative on the 24 h
//   sample, 1e-8 on the fixture below);
// - the method used per axis (its code, kind and reason code) is shown, equal to the CLI's;
// - the disagreement warning is shown where the wasm core raises it, and where the CLI does when
//   the PSD fit is determined.
// Logs: the committed mixed-rate fixture (PSD determined everywhere) and, when ../shared is
// present (GPSNOISE_SHARED overrides), a SIM33 session whose PSD fit is not determined (ML used).

import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { ROOT, startSiteAndBrowser, openPage, openLogIn, assertClean, outputs } from './harness.mjs';

const CLI = path.join(ROOT, 'target', 'release', 'gpsnoise');
const SHARED = process.env.GPSNOISE_SHARED || path.join(ROOT, '..', 'shared', 'data', 'nmea');
const LOGS = [
  path.join(ROOT, 'tests', 'data', 'logs', 'sim_10hz_rmc_1hz_gga.nmea'),
  path.join(SHARED, 'static', 'sim33_roof_warm_20170525T160435.txt'),
];
const KEYS = [['sigma_m', 'sigma_m_se'], ['tau_e_s', 'tau_e_s_se']];

startSiteAndBrowser();

before(() => {
  if (!existsSync(CLI)) throw new Error(`${CLI} is missing: run bash scripts/build.sh`);
});

let wasmCore = null;
async function analyzeWasm(file) {
  if (!wasmCore) {
    wasmCore = await import(pathToFileURL(path.join(ROOT, 'site', 'pkg', 'gpsnoise.js')).href);
    wasmCore.initSync({ module: readFileSync(path.join(ROOT, 'site', 'pkg', 'gpsnoise_bg.wasm')) });
  }
  return wasmCore.analyze(readFileSync(file), { fit: { model: 'auto' }, seed: 0 });
}

function analyzeCli(file) {
  const r = spawnSync(CLI, ['analyze', file, '--json'], { encoding: 'utf8', maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`gpsnoise analyze ${file} failed: ${r.stderr}`);
  return JSON.parse(r.stdout);
}

const mlSelected = (f) => f.ml.models.find((m) => m.kind === f.ml.selected_kind);

for (const file of LOGS) {
  test(`ML beside the PSD fit on ${path.basename(file)}: the page's numbers are the core's, the method used is shown`, { skip: !existsSync(file) && 'not present', timeout: 300000 }, async () => {
    const cli = analyzeCli(file);
    const core = await analyzeWasm(file);
    const s = await openPage();
    try {
      await s.page.getByRole('tab', { name: 'Identification' }).click();
      assert.equal(await openLogIn(s.page, 'identify', file), 'done');
      const out = await outputs(s.page, 'identify');
      const se = new Map(await s.page.$$eval('#view-identify [data-out][data-se]', (els) => els.map((e) => [e.dataset.out, e.dataset.se])));
      for (const [axis, f] of Object.entries(cli.fits)) {
        const tag = `${path.basename(file)} ${axis}`;
        const want = mlSelected(f), same = mlSelected(core.fits[axis]);
        assert.equal(out.get(`ml.${axis}.kind`), want.kind, `${tag}: ML's selected kind`);
        for (const [k, kse] of KEYS) {
          const shown = out.get(`ml.${axis}.${k}`), shownSe = Number(se.get(`ml.${axis}.${k}`));
          for (const [v, w] of [[shown, same[k]], [shownSe, same[kse]]]) assert.ok(Math.abs(v - w) <= 1e-12 * Math.abs(w), `${tag} ${k}: shown ${v}, the wasm core has ${w}`);
          assert.ok(Math.abs(shown - want[k]) <= 1e-3 * want[kse], `${tag} ${k}: shown ${shown}, the CLI has ${want[k]} ± ${want[kse]}`);
          assert.ok(Math.abs(shownSe - want[kse]) <= 1e-3 * want[kse], `${tag} ${kse}: shown ${shownSe}, the CLI has ${want[kse]}`);
        }
        if (want.kind.endsWith('_white')) assert.ok(Math.abs(out.get(`ml.${axis}.white_m`) - same.white_m) <= 1e-12 * same.white_m, `${tag}: white floor`);
        // The method used, stated per axis, with its reason.
        const mu = f.method_used;
        assert.equal(out.get(`method.${axis}`), mu.method ?? 'none', `${tag}: the method in the table`);
        assert.equal(out.get(`fit.${axis}.method_used`), mu.method ?? 'none', `${tag}: the method in the card`);
        assert.equal(out.get(`fit.${axis}.method_used.why`), mu.why.code, `${tag}: the reason`);
        const block = s.page.locator(`[data-out="fit.${axis}.method_used"]`);
        assert.ok(await block.isVisible(), `${tag}: the method used is visible`);
        assert.equal(await block.getAttribute('data-kind'), mu.kind ?? '', `${tag}: the kind used`);
        assert.match(await block.innerText(), mu.method === 'ml' ? /maximum likelihood/ : mu.method === 'psd' ? /PSD fit/ : /none/, `${tag}: the method named`);
        // The disagreement warning is shown where the core raises it: the wasm core's always, the
        // CLI's where the PSD fit is determined (elsewhere its fits stop at different points of a
        // flat objective in the two builds, which may put a comparison on either side of 3 se).
        const codes = [];
        for (let i = 0; out.has(`fit.${axis}.warnings.${i}`); i++) codes.push(await s.page.locator(`[data-out="fit.${axis}.warnings.${i}"]`).getAttribute('data-code'));
        const raised = (a) => a.warnings.some((w) => w.code === 'psd_ml_disagree');
        assert.equal(codes.includes('psd_ml_disagree'), raised(core.fits[axis]), `${tag}: the disagreement warning (wasm core)`);
        if (mu.method === 'psd') assert.equal(codes.includes('psd_ml_disagree'), raised(f), `${tag}: the disagreement warning (CLI)`);
      }
      assertClean(s);
    } finally {
      await s.context.close();
    }
  });
}
