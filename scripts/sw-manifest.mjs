#!/usr/bin/env node
// Writes SITE/sw.js from www/sw.js with its BUILD line filled in: every file of SITE (but sw.js
// and the host's _headers) and a version, the first 16 hex digits of a SHA-256 over their paths
// and contents and the worker's own source, so that any changed build gives a changed sw.js (the
// browser's cue to install the new build). Prints the version. Used by scripts/build-site.sh.
//   node scripts/sw-manifest.mjs SITE
import { createHash } from 'node:crypto';
import { readFileSync, readdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const site = process.argv[2];
if (!site) { console.error('usage: node scripts/sw-manifest.mjs SITE'); process.exit(2); }

const PLACEHOLDER = "const BUILD = { version: 'unbuilt', files: [] };";
const template = readFileSync(path.join(root, 'www', 'sw.js'), 'utf8');
if (template.split(PLACEHOLDER).length !== 2) throw new Error(`www/sw.js must hold the line ${PLACEHOLDER} once`);

const files = readdirSync(site, { recursive: true, withFileTypes: true })
  .filter((e) => e.isFile())
  .map((e) => path.relative(site, path.join(e.parentPath ?? e.path, e.name)).split(path.sep).join('/'))
  .filter((f) => f !== 'sw.js' && f !== '_headers')
  .sort();
const hash = createHash('sha256').update(template);
for (const f of files) hash.update(`\0${f}\0`).update(readFileSync(path.join(site, f)));
const version = hash.digest('hex').slice(0, 16);

writeFileSync(path.join(site, 'sw.js'), template.replace(PLACEHOLDER, `const BUILD = ${JSON.stringify({ version, files })};`));
console.log(version);
