// Memory benchmark, the page's side (issue 14): hands the page a log (the file input's change
// event, as a drop does) in Debian's Chromium, headless, and samples the memory of the whole
// Chromium process tree (browser, renderer, GPU/utility processes) every 50 ms from /proc until
// the Log view is drawn (body[data-state=done], then two animation frames) and 2 s after that.
// It reports the time to the Log view drawn, to the run's result reaching the page and the
// worker's own time for it (meta.ms), the peak of the summed RSS (what `ps` shows; shared pages count once per process)
// and of the summed PSS (shared pages split between the processes sharing them), idle (the page
// loaded, the core ready) and peak. MEMORY_BY_PROCESS=1 prints each process' PSS at the end.
// benches/memory.py drives it.
//   node benches/memory.mjs FILE [RUNS]     (after scripts/build.sh; one JSON line per run)
import { spawn, execSync } from 'node:child_process';
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const ROOT = path.dirname(path.dirname(fileURLToPath(import.meta.url)));
const [file, runsArg] = process.argv.slice(2);
const runs = Number(runsArg ?? 1);
const SAMPLE_MS = 50;
const AFTER_MS = 2000;

/** The pids of `root` and all its descendants (from /proc/PID/stat's ppid). */
function tree(root) {
  const children = new Map();
  for (const d of readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try {
      const stat = readFileSync(`/proc/${d}/stat`, 'utf8');
      const ppid = Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]);
      if (!children.has(ppid)) children.set(ppid, []);
      children.get(ppid).push(Number(d));
    } catch { /* gone */ }
  }
  const out = [];
  const todo = [root];
  while (todo.length) {
    const p = todo.pop();
    out.push(p);
    todo.push(...(children.get(p) || []));
  }
  return out;
}

/** Summed Rss and Pss (bytes) of the processes. */
function memory(pids) {
  let rss = 0, pss = 0;
  for (const p of pids) {
    try {
      const t = readFileSync(`/proc/${p}/smaps_rollup`, 'utf8');
      rss += 1024 * Number(/^Rss:\s+(\d+)/m.exec(t)?.[1] ?? 0);
      pss += 1024 * Number(/^Pss:\s+(\d+)/m.exec(t)?.[1] ?? 0);
    } catch { /* gone */ }
  }
  return { rss, pss };
}

const child = spawn(process.execPath, [path.join(ROOT, 'scripts', 'serve.mjs'), '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
const url = await new Promise((resolve, reject) => {
  let out = '';
  child.stdout.on('data', (d) => { out += d; const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//); if (m) resolve(m[0]); });
  child.on('exit', (c) => reject(new Error(`serve.mjs exited ${c}`)));
});
try {
  for (let i = 0; i < runs; i++) {
    // A fresh browser per run, so that one run's memory does not carry into the next.
    const browser = await chromium.launch({
      executablePath: execSync('command -v chromium', { shell: '/bin/bash' }).toString().trim(),
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
        '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    });
    try {
      const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
      page.on('pageerror', (e) => console.error('pageerror:', e.message));
      // When the run's result reaches the page (the worker's part), and the worker's own time.
      await page.addInitScript(() => {
        const W = window.Worker;
        window.Worker = class extends W {
          constructor(...args) {
            super(...args);
            this.addEventListener('message', (e) => {
              if (e.data?.type === 'result' && e.data.summary) window.__result = { at: performance.now(), worker_ms: e.data.meta?.ms };
            });
          }
        };
      });
      await page.goto(url);
      await page.waitForFunction(() => document.body.dataset.engine === 'ready', null, { timeout: 30000 });
      // Chromium's processes: this script's descendants but the server.
      const chromiumPids = () => tree(process.pid).filter((p) => p !== process.pid && p !== child.pid);
      const idle = memory(chromiumPids());
      let peak = { ...idle };
      const timer = setInterval(() => {
        const m = memory(chromiumPids());
        peak = { rss: Math.max(peak.rss, m.rss), pss: Math.max(peak.pss, m.pss) };
      }, SAMPLE_MS);
      const t0 = Date.now();
      await page.evaluate(() => { window.__t0 = performance.now(); });
      await page.setInputFiles('#file-input', file);
      await page.waitForFunction(() => document.body.dataset.state === 'done' || document.body.dataset.state === 'error', null, { timeout: 120000, polling: 20 });
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      const logViewS = (Date.now() - t0) / 1000;
      const state = await page.evaluate(() => document.body.dataset.state);
      const r = await page.evaluate(() => ({ result_s: (window.__result.at - window.__t0) / 1000, worker_s: window.__result.worker_ms / 1000 }));
      await new Promise((r) => setTimeout(r, AFTER_MS));
      clearInterval(timer);
      const settled = memory(chromiumPids());
      if (process.env.MEMORY_BY_PROCESS) {
        for (const pid of chromiumPids()) {
          const type = /--type=([a-z-]+)/.exec(readFileSync(`/proc/${pid}/cmdline`, 'utf8').replaceAll('\0', ' '))?.[1] ?? 'browser';
          console.error(pid, type, Math.round(memory([pid]).pss / 1e6), 'MB PSS');
        }
      }
      const mb = (b) => Math.round(b / 1e6);
      console.log(JSON.stringify({
        file: path.basename(file), state, log_view_s: logViewS, result_in_page_s: r.result_s, worker_s: r.worker_s,
        peak_rss_mb: mb(peak.rss), peak_pss_mb: mb(peak.pss), idle_rss_mb: mb(idle.rss), idle_pss_mb: mb(idle.pss), settled_rss_mb: mb(settled.rss), settled_pss_mb: mb(settled.pss),
      }));
    } finally {
      await browser.close();
    }
  }
} finally {
  child.kill();
}
