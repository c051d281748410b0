#!/usr/bin/env node
// Print the Netlify / Cloudflare Pages `_headers` file equivalent to pkg-config/headers.json,
// so that the two cannot drift. Used by scripts/build-site.sh.
//   node scripts/headers.mjs            -> prints the _headers text
//   node scripts/headers.mjs --check F  -> exits 1 if file F differs from it
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const headers = JSON.parse(readFileSync(path.join(root, 'pkg-config', 'headers.json'), 'utf8'));

export function headersFile(h) {
  const lines = ['# Generated from pkg-config/headers.json by scripts/headers.mjs; do not edit by hand.', '/*'];
  for (const [name, value] of Object.entries(h)) {
    if (/[\r\n]/.test(name + value)) throw new Error(`header ${name} contains a line break`);
    lines.push(`  ${name}: ${value}`);
  }
  return `${lines.join('\n')}\n`;
}

const text = headersFile(headers);
const i = process.argv.indexOf('--check');
if (i >= 0) {
  const file = process.argv[i + 1];
  let current = '';
  try { current = readFileSync(file, 'utf8'); } catch { /* missing */ }
  if (current !== text) {
    console.error(`${file} is not in step with pkg-config/headers.json. Regenerate it with:\n  node scripts/headers.mjs > ${path.relative(process.cwd(), file)}`);
    process.exit(1);
  }
} else {
  process.stdout.write(text);
}
