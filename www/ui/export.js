// What every view exports: its data as CSV and as JSON, and each of its charts as PNG. File names
// carry the log's name (or "sample", or "gpsnoise" without a log) and the view:
// "<log>-<view>[-<part>].<ext>". CSV is RFC 4180 (CRLF, quoted where needed), units in the column
// names; JSON has null where a number is not finite (JSON has no NaN).

import { h } from './dom.js';
import { downloadBlob } from './widgets.js';

/** A plain copy with non-finite numbers as null and typed arrays as arrays. */
export function jsonable(v) {
  if (v == null) return null;
  if (typeof v === 'number') return Number.isFinite(v) ? v : null;
  if (ArrayBuffer.isView(v)) return Array.from(v, (x) => (Number.isFinite(x) ? x : null));
  if (Array.isArray(v)) return v.map(jsonable);
  if (typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, jsonable(x)]));
  return v;
}

export function csvCell(v) {
  if (v == null) return '';
  if (typeof v === 'number') return Number.isFinite(v) ? String(v) : '';
  const s = String(v);
  return /[",\n\r]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

/** CSV text: a header and rows (arrays of cells). */
export function csvText(header, rows) {
  const lines = [header.map(csvCell).join(',')];
  for (const row of rows) lines.push(row.map(csvCell).join(','));
  return `${lines.join('\r\n')}\r\n`;
}

/** The file-name stem of a view's export: "<log>-<view>", the log's name without its extension. */
export function fileStem(meta, view) {
  const base = !meta ? 'gpsnoise' : meta.kind === 'sample' ? 'sample' : String(meta.name || 'log').replace(/\.[^.]*$/, '');
  return `${base.replace(/[^\w.-]+/g, '_')}-${view}`;
}

export function downloadCsvText(name, text) {
  downloadBlob(`${name}.csv`, new Blob([text], { type: 'text/csv' }));
}

export function downloadJsonDoc(name, doc) {
  downloadBlob(`${name}.json`, new Blob([`${JSON.stringify(jsonable(doc), null, 2)}\n`], { type: 'application/json' }));
}

/**
 * Every uPlot chart inside `root` as a PNG on the page's surface colour, one file per chart:
 * "<stem>-<data-chart or its number>.png". Resolves with the number of files.
 */
export async function downloadChartPngs(stem, root) {
  const plots = [...root.querySelectorAll('.uplot')].filter((u) => u.offsetParent !== null);
  const surface = getComputedStyle(document.body).getPropertyValue('--surface').trim() || '#ffffff';
  let i = 0;
  for (const u of plots) {
    const src = u.querySelector('canvas');
    if (!src) continue;
    i++;
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height;
    const ctx = c.getContext('2d');
    ctx.fillStyle = surface;
    ctx.fillRect(0, 0, c.width, c.height);
    ctx.drawImage(src, 0, 0);
    const key = u.closest('[data-chart]')?.dataset.chart || String(i);
    const blob = await new Promise((resolve) => c.toBlob(resolve, 'image/png'));
    if (blob) downloadBlob(`${stem}-${key.replace(/[^\w.-]+/g, '_')}.png`, blob);
  }
  return i;
}

/**
 * A view's export controls: "CSV", "JSON" and "Charts as PNG" buttons for the functions given
 * (csv() and json() may return a promise; a failure is shown beside the buttons). `enable(on)`
 * turns them on once there is something to export.
 */
export function exportBar({ csv, json, png, label = 'Export' }) {
  const note = h('span', { class: 'export-note', attrs: { 'aria-live': 'polite' } });
  const run = (fn) => async () => {
    note.textContent = '';
    try { await fn(); } catch (e) { note.textContent = `Could not export: ${e?.message || e}`; }
  };
  const buttons = [
    csv && h('button', { type: 'button', class: 'btn btn-small', text: 'CSV', dataset: { export: 'csv' }, on: { click: run(csv) } }),
    json && h('button', { type: 'button', class: 'btn btn-small', text: 'JSON', dataset: { export: 'json' }, on: { click: run(json) } }),
    png && h('button', { type: 'button', class: 'btn btn-small', text: 'Charts as PNG', dataset: { export: 'png' }, on: { click: run(png) } }),
  ].filter(Boolean);
  const bar = h('div', { class: 'field-row export-bar', attrs: { role: 'group', 'aria-label': label } }, h('span', { class: 'export-label', text: `${label}:` }), buttons, note);
  bar.enable = (on) => { for (const b of buttons) b.disabled = !on; };
  bar.enable(false);
  return bar;
}
