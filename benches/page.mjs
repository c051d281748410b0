// Page benchmark: time from handing the page a file (the file input's change event, as a drop
// does) to the first results shown (body[data-state=done]), in Debian's Chromium, headless. It has
// no peer; benches/run.py runs it on the reading benchmark's log.
//   node benches/page.mjs FILE [RUNS]     (after scripts/build.sh; prints one JSON line)
import { spawn, execSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const ROOT = path.dirname(path.dirname(fileURLToPath(import.meta.url)));
const [file, runsArg] = process.argv.slice(2);
const runs = Number(runsArg ?? 5);
const child = spawn(process.execPath, [path.join(ROOT, 'scripts', 'serve.mjs'), '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
const url = await new Promise((resolve, reject) => {
  let out = '';
  child.stdout.on('data', (d) => { out += d; const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//); if (m) resolve(m[0]); });
  child.on('exit', (c) => reject(new Error(`serve.mjs exited ${c}`)));
});
const browser = await chromium.launch({
  executablePath: execSync('command -v chromium', { shell: '/bin/bash' }).toString().trim(),
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const times = [];
try {
  for (let i = 0; i < runs; i++) {
    const page = await browser.newPage();
    page.on('console', (m) => { if (m.type() === 'error') console.error('console:', m.text()); });
    page.on('pageerror', (e) => console.error('pageerror:', e.message));
    await page.goto(url);
    await page.waitForFunction(() => document.body.dataset.engine === 'ready', null, { timeout: 30000 });
    const t0 = Date.now();
    await page.setInputFiles('#file-input', file);
    await page.waitForFunction(() => document.body.dataset.state === 'done', null, { timeout: 60000 });
    times.push((Date.now() - t0) / 1000);
    await page.close();
  }
} finally {
  await browser.close();
  child.kill();
}
times.sort((a, b) => a - b);
console.log(JSON.stringify({ file: path.basename(file), runs, median_s: times[Math.floor(times.length / 2)], min_s: times[0], max_s: times[times.length - 1] }));
