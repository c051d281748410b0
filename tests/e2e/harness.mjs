// The scaffolding the browser tests share (node --test runs only *.test.mjs, so not this file):
// the site served by scripts/serve.mjs, a system Chromium driven by playwright-core, a page that
// records console errors and every request, and the helpers that read the page's data-out values.
//
// Needs: site/ assembled by scripts/build-site.sh (run here first unless SKIP_BUILD=1; it needs
// pkg/ from `wasm-pack build --target web`), playwright-core from node_modules and a system
// Chromium (`command -v chromium`, or CHROMIUM=/path). Never downloads a browser.

import { before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { cpSync, existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';
import { chromium } from 'playwright-core';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');

/** The native CLI (target/release/gpsnoise, built from the same sources as pkg/): its stdout of `args`, or an error with its stderr. */
export function cli(args) {
  const r = spawnSync(path.join(ROOT, 'target', 'release', 'gpsnoise'), args, { maxBuffer: 1 << 30 });
  if (r.status !== 0) throw new Error(`gpsnoise ${args.join(' ')} failed (${r.status}): ${r.stderr}`);
  return r.stdout;
}

/** The served site's URL and the browser: set by the `before` hook that startSiteAndBrowser() registers. */
export let baseUrl;
export let browser;
let server;

function findChromium() {
  if (process.env.CHROMIUM) return process.env.CHROMIUM;
  const r = spawnSync('sh', ['-c', 'command -v chromium || command -v chromium-browser'], { encoding: 'utf8' });
  const found = r.stdout.trim().split('\n')[0];
  if (!found) throw new Error('No Chromium found (command -v chromium). Install the distribution\'s chromium package or set CHROMIUM=/path/to/chromium.');
  return found;
}

function startServer(root) {
  return new Promise((resolve, reject) => {
    const child = spawn(process.execPath, [path.join(ROOT, 'scripts', 'serve.mjs'), '--port', '0', ...(root ? ['--root', root] : [])], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    const timer = setTimeout(() => reject(new Error(`serve.mjs did not report its URL within 10 s.\nstdout: ${out}\nstderr: ${err}`)), 10000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = /^Serving GPS Noise Lab at (http:\/\/127\.0\.0\.1:\d+\/)$/m.exec(out);
      if (m) { clearTimeout(timer); resolve({ child, url: m[1] }); }
    });
    child.stderr.on('data', (d) => { err += d; });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`serve.mjs exited with ${code}.\n${err}`)); });
  });
}

/**
 * Register the file's `before` and `after` hooks: (re)build site/ unless SKIP_BUILD, serve it on a
 * free port, launch Chromium; then close the browser and stop the server. A test file calls this
 * once, at its top level, before registering hooks of its own. With `root`, a copy of site/ made
 * there is served instead (for a test that changes the site it is served).
 */
export function startSiteAndBrowser({ root } = {}) {
  before(async () => {
    if (!process.env.SKIP_BUILD) {
      const r = spawnSync('bash', [path.join(ROOT, 'scripts', 'build-site.sh')], { encoding: 'utf8' });
      if (r.status !== 0) throw new Error(`scripts/build-site.sh failed:\n${r.stderr}${r.stdout}`);
    }
    if (!existsSync(path.join(ROOT, 'site', 'index.html'))) throw new Error('site/ is missing: run scripts/build-site.sh');
    if (root) cpSync(path.join(ROOT, 'site'), root, { recursive: true });
    const s = await startServer(root);
    server = s.child;
    baseUrl = s.url;
    browser = await chromium.launch({
      executablePath: findChromium(),
      headless: true,
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
        '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    });
  });

  after(async () => {
    await browser?.close();
    server?.kill();
  });
}

/**
 * A fresh context and page that records console errors, page errors, crashes and every request,
 * loaded and with the WebAssembly core ready. Every value body[data-state] takes is recorded in
 * window.__states (see recompute). Downloads are accepted (Playwright's default, said here).
 */
export async function openPage() {
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, acceptDownloads: true });
  const page = await context.newPage();
  const problems = [];
  const requests = new Set();
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console.error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('crash', () => problems.push('page crashed'));
  page.on('request', (r) => requests.add(r.url()));
  context.on('request', (r) => requests.add(r.url()));
  const response = await page.goto(baseUrl);
  assert.equal(response.status(), 200);
  await page.waitForFunction(() => ['ready', 'failed'].includes(document.body.dataset.engine), null, { timeout: 30000 });
  assert.equal(await page.evaluate(() => document.body.dataset.engine), 'ready', `the WebAssembly core did not load: ${await page.locator('#alerts').innerText()}`);
  // Record every value body[data-state] takes, to see "running" come and go.
  await page.evaluate(() => {
    window.__states = [];
    new MutationObserver(() => window.__states.push(document.body.dataset.state ?? ''))
      .observe(document.body, { attributes: true, attributeFilter: ['data-state'] });
  });
  return { context, page, problems, requests, response };
}

/** No console error, page error or crash, and no request off the page's origin. */
export function assertClean({ problems, requests }) {
  assert.deepEqual(problems, [], 'no console error, page error or crash');
  const origin = new URL(baseUrl).origin;
  const foreign = [...requests].filter((u) => !u.startsWith(`${origin}/`) && !u.startsWith('blob:') && !u.startsWith('data:'));
  assert.deepEqual(foreign, [], 'every request stays on the page\'s origin');
}

/** Wait until a view's panel (and the page) has finished computing; return the view's state. */
export async function waitForView(page, view, timeout = 120000) {
  await page.waitForFunction((v) => {
    const s = document.querySelector(`#view-${v}`)?.dataset.state;
    return (s === 'done' || s === 'error') && document.body.dataset.state !== 'running';
  }, view, { timeout });
  return page.evaluate((v) => document.querySelector(`#view-${v}`).dataset.state, view);
}

/**
 * Open `file` through the file input while `view` is shown, and wait until the view has finished
 * computing on it (its old state cleared first, so that the wait is for this log); return the
 * view's state.
 */
export async function openLogIn(page, view, file, timeout) {
  await page.evaluate((v) => { delete document.body.dataset.state; delete document.querySelector(`#view-${v}`).dataset.state; }, view);
  await page.setInputFiles('#file-input', file);
  return waitForView(page, view, timeout);
}

/**
 * Do something that makes a view recompute; check body[data-state] went running → done. When the
 * view ends in another state, the failure quotes the view's text (its first `maxText` characters).
 */
export async function recompute(page, view, action, { maxText = Infinity } = {}) {
  await page.evaluate(() => { window.__states = []; delete document.body.dataset.state; });
  await action();
  await page.waitForFunction(() => document.body.dataset.state === 'done' || document.body.dataset.state === 'error', null, { timeout: 120000 });
  const state = await waitForView(page, view);
  const states = await page.evaluate(() => window.__states);
  const run = states.indexOf('running');
  assert.ok(run >= 0 && states.indexOf('done', run) > run, `data-state went running → done (saw ${JSON.stringify(states)})`);
  if (state !== 'done') assert.fail(`#view-${view} ended in ${state}: ${(await page.locator(`#view-${view}`).innerText()).slice(0, maxText)}`);
}

/** Every [data-out] of a view: path → number (or string when not numeric, '' for none). */
export async function outputs(page, view) {
  const pairs = await page.$$eval(`#view-${view} [data-out]`, (els) => els.map((e) => [e.dataset.out, e.dataset.value]));
  const m = new Map();
  for (const [k, v] of pairs) {
    assert.ok(!m.has(k), `${k} appears once`);
    m.set(k, v !== '' && Number.isFinite(Number(v)) ? Number(v) : v);
  }
  return m;
}

/** uPlot canvases inside a root (CSS selector; the whole page without one): size and clearly coloured (series) pixels. */
export async function canvasStats(page, root = '') {
  return page.evaluate((sel) => [...document.querySelectorAll(`${sel} .uplot canvas`.trim())].map((c) => {
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    let coloured = 0;
    for (let i = 0; i < data.length; i += 4) {
      const mx = Math.max(data[i], data[i + 1], data[i + 2]), mn = Math.min(data[i], data[i + 1], data[i + 2]);
      if (data[i + 3] > 100 && mx - mn > 60) coloured++;
    }
    return { width: c.width, height: c.height, coloured };
  }), root);
}

/** Choose an option of the <select> with this id. */
export const selectIn = (page, id, value) => page.locator(`#${id}`).selectOption(String(value));

/**
 * Serious or critical WCAG 2 A/AA violations axe-core finds inside `selector` (the page's context
 * must bypass the CSP for the injected script: `browser.newContext({ bypassCSP: true })`).
 */
export async function axeViolations(page, selector) {
  await page.addScriptTag({ path: createRequire(import.meta.url).resolve('axe-core/axe.min.js', { paths: [ROOT] }) });
  return page.evaluate(async (sel) => {
    // eslint-disable-next-line no-undef
    const r = await axe.run(sel, { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa'] } });
    return r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical').map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(' | ')}`);
  }, selector);
}
