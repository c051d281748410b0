#!/usr/bin/env node
// Static server for the assembled site (site/), for local use and the browser tests.
// Node 20, no dependencies. Listens on 127.0.0.1 only.
//
//   node scripts/serve.mjs [--port N] [--root DIR]     (PORT env also works; default 8080; 0 = any free port)
//
// Prints exactly one line once listening:  Serving GPS Noise Lab at http://127.0.0.1:PORT/
// Every response carries the headers of pkg-config/headers.json (CSP, COOP/COEP, ...).

import http from 'node:http';
import { createReadStream, readFileSync } from 'node:fs';
import { stat } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '..');

function arg(name) {
  const argv = process.argv.slice(2);
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === `--${name}`) return argv[i + 1];
    if (argv[i].startsWith(`--${name}=`)) return argv[i].slice(name.length + 3);
  }
  return undefined;
}

const portText = arg('port') ?? process.env.PORT ?? '8080';
const port = Number(portText);
if (!Number.isInteger(port) || port < 0 || port > 65535) {
  console.error(`serve: invalid port ${JSON.stringify(portText)}`);
  process.exit(2);
}
const root = path.resolve(arg('root') ?? path.join(repo, 'site'));

try {
  readFileSync(path.join(root, 'index.html'));
} catch {
  console.error(`serve: ${path.join(root, 'index.html')} not found. Assemble the site first: scripts/build-site.sh`);
  process.exit(2);
}

let headers;
try {
  headers = JSON.parse(readFileSync(path.join(repo, 'pkg-config', 'headers.json'), 'utf8'));
} catch (e) {
  console.error(`serve: cannot read pkg-config/headers.json: ${e.message}`);
  process.exit(2);
}

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.ts': 'text/plain; charset=utf-8',
};

function send(res, status, body, extra = {}) {
  res.writeHead(status, { ...headers, 'Content-Type': 'text/plain; charset=utf-8', 'Cache-Control': 'no-store', ...extra });
  res.end(body);
}

const server = http.createServer(async (req, res) => {
  try {
    if (req.method !== 'GET' && req.method !== 'HEAD') {
      send(res, 405, 'Method not allowed\n', { Allow: 'GET, HEAD' });
      return;
    }
    let pathname;
    try {
      pathname = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
    } catch {
      send(res, 400, 'Bad request\n');
      return;
    }
    if (pathname.includes('\0')) { send(res, 400, 'Bad request\n'); return; }
    if (pathname.endsWith('/')) pathname += 'index.html';
    const file = path.resolve(root, `.${path.posix.normalize(pathname)}`);
    if (file !== root && !file.startsWith(root + path.sep)) { send(res, 403, 'Forbidden\n'); return; }
    if (path.basename(file).startsWith('.')) { send(res, 404, 'Not found\n'); return; }
    let st;
    try { st = await stat(file); } catch { st = null; }
    if (st?.isDirectory()) {
      res.writeHead(301, { ...headers, Location: `${pathname}/` });
      res.end();
      return;
    }
    if (!st?.isFile()) { send(res, 404, 'Not found\n'); return; }
    const type = MIME[path.extname(file).toLowerCase()] ?? 'application/octet-stream';
    res.writeHead(200, {
      ...headers,
      'Content-Type': type,
      'Content-Length': st.size,
      'Cache-Control': 'no-cache',
      'Cross-Origin-Resource-Policy': 'same-origin',
    });
    if (req.method === 'HEAD') { res.end(); return; }
    createReadStream(file).on('error', () => res.destroy()).pipe(res);
  } catch (e) {
    if (!res.headersSent) send(res, 500, 'Internal error\n');
    else res.destroy();
  }
});

server.on('error', (e) => {
  console.error(`serve: ${e.code === 'EADDRINUSE' ? `port ${port} is already in use` : e.message}`);
  process.exit(1);
});

server.listen(port, '127.0.0.1', () => {
  const { port: actual } = server.address();
  process.stdout.write(`Serving GPS Noise Lab at http://127.0.0.1:${actual}/\n`);
});

for (const sig of ['SIGINT', 'SIGTERM']) {
  process.on(sig, () => { server.close(() => process.exit(0)); server.closeAllConnections(); });
}
