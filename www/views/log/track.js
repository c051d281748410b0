// The Log view's track against a ground truth (issue 12): the log's fixes in local East/North
// metres (the core's `track`, LogReader.finish() against a truth) on a canvas, each coloured by
// its horizontal error against the truth on a colour-blind-safe scale (viridis) from 0 to the
// log's CEP95, with the truth's path drawn under them; equal scales, no map tiles, no request.

import { h } from '../../ui/dom.js';
import { formatFixed, formatInt, lengthUnit } from '../../ui/format.js';
import { watchWidth } from '../../charts/common.js';

// Viridis (matplotlib), its darkest tenth left out so that the points stay visible on a dark page.
const STOPS = ['#46327e', '#365c8d', '#277f8e', '#1fa187', '#4ac16d', '#a0da39', '#fde725']
  .map((c) => [1, 3, 5].map((i) => parseInt(c.slice(i, i + 2), 16)));
const PAD = 44; // px for the axis labels, left and bottom
const MAX_HEIGHT = 560;

/** The scale's colour at `f` in [0, 1]. */
function colourAt(f) {
  const x = Math.min(1, Math.max(0, f)) * (STOPS.length - 1);
  const i = Math.min(STOPS.length - 2, Math.floor(x));
  const t = x - i;
  const c = STOPS[i].map((v, k) => Math.round(v + t * (STOPS[i + 1][k] - v)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

/** A round step for about `n` ticks over `span`. */
function niceStep(span, n) {
  const raw = span / n;
  const p = 10 ** Math.floor(Math.log10(raw));
  return [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw) ?? 10 * p;
}

/** The extent of the finite points, widened by 5 %, as [min, max] per axis. */
function extent(xs, ys) {
  let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
  for (let i = 0; i < xs.length; i++) {
    if (!Number.isFinite(xs[i]) || !Number.isFinite(ys[i])) continue;
    x0 = Math.min(x0, xs[i]); x1 = Math.max(x1, xs[i]); y0 = Math.min(y0, ys[i]); y1 = Math.max(y1, ys[i]);
  }
  const m = 0.05 * Math.max(x1 - x0, y1 - y0, 1);
  return [[x0 - m, x1 + m], [y0 - m, y1 + m]];
}

/**
 * Draws `track` ({north_m, east_m, horizontal_error_m, truth_north_m, truth_east_m}) into
 * `host`; `scaleMax_m` is the top of the colour scale (the CEP95). Returns { destroy() }.
 */
export function trackChart(host, { track, scaleMax_m, theme, describe }) {
  const canvas = h('canvas', { class: 'track-canvas', attrs: { role: 'img', 'aria-label': describe } });
  const ticks = Array.from({ length: 5 }, (_, i) => (i / 4) * scaleMax_m);
  const { k: inUnit, unit } = lengthUnit(scaleMax_m, 'm');
  const tickDecimals = Math.max(0, 2 - Math.floor(Math.log10(scaleMax_m * inUnit)));
  const bar = h('span', { class: 'track-scale-bar' });
  bar.style.backgroundImage = `linear-gradient(to right, ${Array.from({ length: 11 }, (_, i) => colourAt(i / 10)).join(', ')})`;
  const legend = h('div', { class: 'track-legend', dataset: { out: 'track.scale_max_m', value: String(scaleMax_m) } },
    h('span', { class: 'track-legend-title', text: `Horizontal error against truth (${unit}; the top is the CEP95)` }),
    h('span', { class: 'track-scale' }, bar,
      h('span', { class: 'track-scale-ticks' }, ticks.map((v, i) => h('span', { text: `${i === 4 ? '\u2265 ' : ''}${formatFixed(v * inUnit, i === 0 ? 0 : tickDecimals)}` })))),
    h('span', { class: 'track-truth-key' }, h('span', { class: 'key track-truth-swatch' }), 'the truth\u2019s path'));
  host.append(canvas, legend, h('p', { class: 'chart-note', dataset: { out: 'track.points', value: String(track.north_m.length) },
    text: `${formatInt(track.north_m.length)} matched fixes over ${formatInt(track.truth_north_m.length)} truth epochs; East/North metres from the reference (the mean of the truth\u2019s matched positions).` }));

  const [[x0, x1], [y0, y1]] = extent(track.east_m, track.north_m);
  // Small errors first, so that the large ones are drawn on top.
  const order = Array.from(track.north_m.keys()).sort((a, b) => (track.horizontal_error_m[a] || 0) - (track.horizontal_error_m[b] || 0));

  function draw(width) {
    const k = window.devicePixelRatio || 1;
    const spanX = x1 - x0, spanY = y1 - y0;
    const plotW = Math.max(100, width - PAD);
    const metresPerPx = Math.max(spanX / plotW, spanY / (MAX_HEIGHT - PAD));
    const plotH = Math.ceil(spanY / metresPerPx);
    const cssH = plotH + PAD;
    canvas.style.width = `${width}px`;
    canvas.style.height = `${cssH}px`;
    canvas.width = Math.round(width * k);
    canvas.height = Math.round(cssH * k);
    const ctx = canvas.getContext('2d');
    ctx.scale(k, k);
    // Centre the extent in the plot area (equal scales leave room on one axis).
    const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    const px = (e) => PAD + plotW / 2 + (e - cx) / metresPerPx;
    const py = (n) => plotH / 2 - (n - cy) / metresPerPx;
    ctx.save();
    ctx.beginPath();
    ctx.rect(PAD, 0, plotW, plotH);
    ctx.clip();
    // Grid.
    const step = niceStep(Math.max(spanX, spanY), 6);
    ctx.strokeStyle = theme.grid;
    ctx.lineWidth = 1;
    ctx.beginPath();
    const left = cx - (plotW / 2) * metresPerPx, right = cx + (plotW / 2) * metresPerPx;
    for (let e = Math.ceil(left / step) * step; e <= right; e += step) { ctx.moveTo(px(e), 0); ctx.lineTo(px(e), plotH); }
    for (let n = Math.ceil(y0 / step) * step; n <= y1; n += step) { ctx.moveTo(PAD, py(n)); ctx.lineTo(PAD + plotW, py(n)); }
    ctx.stroke();
    // The truth's path, thinned to about one point per pixel.
    ctx.strokeStyle = theme.muted;
    ctx.globalAlpha = 0.55;
    ctx.lineWidth = 4;
    ctx.lineJoin = 'round';
    ctx.beginPath();
    let lx = NaN, ly = NaN;
    for (let i = 0; i < track.truth_east_m.length; i++) {
      const x = px(track.truth_east_m[i]), y = py(track.truth_north_m[i]);
      if (!Number.isFinite(x) || !Number.isFinite(y)) { lx = NaN; continue; }
      if (Number.isNaN(lx)) ctx.moveTo(x, y);
      else if (Math.abs(x - lx) + Math.abs(y - ly) < 1) continue;
      else ctx.lineTo(x, y);
      lx = x; ly = y;
    }
    ctx.stroke();
    ctx.globalAlpha = 1;
    // The fixes, coloured by error.
    const r = 2.2;
    for (const i of order) {
      const e = track.horizontal_error_m[i];
      const x = px(track.east_m[i]), y = py(track.north_m[i]);
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      ctx.fillStyle = Number.isFinite(e) ? colourAt(e / scaleMax_m) : theme.muted;
      ctx.beginPath();
      ctx.arc(x, y, r, 0, 2 * Math.PI);
      ctx.fill();
    }
    ctx.restore();
    // Axes and labels.
    ctx.strokeStyle = theme.axis;
    ctx.strokeRect(PAD + 0.5, 0.5, plotW - 1, plotH - 1);
    ctx.fillStyle = theme.text;
    ctx.font = theme.font;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    const dec = Math.max(0, -Math.floor(Math.log10(step)));
    const tick = (v) => (Math.abs(v) < step / 2 ? '0' : v.toFixed(dec).replace('-', '\u2212'));
    for (let e = Math.ceil(left / step) * step; e <= right; e += step) ctx.fillText(tick(e), px(e), plotH + 4);
    ctx.fillText('East (m)', PAD + plotW / 2, plotH + 22);
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (let n = Math.ceil(y0 / step) * step; n <= y1; n += step) ctx.fillText(tick(n), PAD - 4, py(n));
    ctx.save();
    ctx.translate(10, plotH / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText('North (m)', 0, 0);
    ctx.restore();
  }

  draw(host.clientWidth || 600);
  const unwatch = watchWidth(host, draw);
  return { destroy() { unwatch(); } };
}
