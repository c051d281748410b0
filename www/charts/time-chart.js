// Interactive charts, all drawn by uPlot (vendored, same origin):
// - TimeChart: several quantities against time since the first epoch, with min/max decimation
//   recomputed for the visible window, drag-to-zoom (linked across a ZoomGroup), double-click or the
//   "Reset zoom" button to reset, and uPlot's live legend as the cursor read-out.
// - ScatterChart: north against east with equal metres per pixel on both axes, CEP50/CEP95 circles
//   drawn in a uPlot draw hook, rectangle zoom that keeps the aspect, nearest-point read-out.

import uPlot from '../vendor/uPlot.esm.js';
import { h } from '../ui/dom.js';
import { formatFixed, formatInt } from '../ui/format.js';
import { decimateMinMax, thinScatter, lowerBound } from './series.js';

export const dpr = () => window.devicePixelRatio || 1;

// Nice tick steps for elapsed seconds.
const TIME_INCRS = [
  0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 15, 30,
  60, 120, 300, 600, 900, 1800, 3600, 7200, 10800, 14400, 21600, 43200, 86400,
  172800, 432000, 864000, 2592000,
];

/** Elapsed seconds as h:mm:ss (with decimals when the tick step needs them), or "12.5 s" for short spans. */
export function formatElapsed(t, incr = 1, span = Infinity) {
  if (t == null || !Number.isFinite(t)) return '';
  const dec = incr < 1 ? Math.min(3, Math.ceil(-Math.log10(incr) - 1e-9)) : 0;
  if (span < 60) return `${t.toFixed(dec)} s`;
  const neg = t < 0;
  let s = Math.abs(t);
  if (span >= 2 * 86400 && incr >= 3600) { // several days: "3 d 12:00"
    const d = Math.floor(s / 86400 + 1e-9);
    const rest = s - d * 86400;
    const hh = Math.floor(rest / 3600 + 1e-9), mm = Math.round((rest - hh * 3600) / 60);
    return `${neg ? '\u2212' : ''}${d} d${rest > 1 ? ` ${hh}:${String(mm).padStart(2, '0')}` : ''}`;
  }
  const hh = Math.floor(s / 3600); s -= hh * 3600;
  const mm = Math.floor(s / 60); s -= mm * 60;
  let ss = s.toFixed(dec);
  if (parseFloat(ss) >= 60) ss = (0).toFixed(dec); // rounding edge; cosmetic only
  const secs = ss.length === 1 || ss.indexOf('.') === 1 ? `0${ss}` : ss;
  return `${neg ? '\u2212' : ''}${hh}:${String(mm).padStart(2, '0')}:${secs}`;
}

/** UTC time of day for an elapsed time, given the time of day (s) of the first epoch. */
function clockOf(t, startTod) {
  if (startTod == null || !Number.isFinite(t)) return '';
  let s = (((startTod + t) % 86400) + 86400) % 86400;
  const hh = Math.floor(s / 3600); s -= hh * 3600;
  const mm = Math.floor(s / 60); s -= mm * 60;
  const sec = Math.abs(s - Math.round(s)) < 5e-4 ? String(Math.round(s)).padStart(2, '0') : s.toFixed(3).padStart(6, '0');
  return `${String(hh).padStart(2, '0')}:${String(mm).padStart(2, '0')}:${sec} UTC`;
}

/** Parse the time of day (seconds) out of "YYYY-MM-DDThh:mm:ss.sssZ" or "hh:mm:ss.sssZ". */
export function timeOfDay(iso) {
  const m = /(\d{2}):(\d{2}):(\d{2}(?:\.\d+)?)Z?$/.exec(iso || '');
  return m ? (+m[1]) * 3600 + (+m[2]) * 60 + parseFloat(m[3]) : null;
}

const tickFormats = new Map();
/** Tick labels with as many decimals as the tick step needs (2.5 -> 1, 0.02 -> 2, 100 -> 0). */
export function formatTicks(splits, incr) {
  let dec = 0; // the fewest decimals that write the step exactly (2.5 -> 1, 0.25 -> 2, 5 -> 0)
  while (dec < 9 && Math.abs(Math.round(incr * 10 ** dec) - incr * 10 ** dec) > 1e-6 * incr * 10 ** dec) dec++;
  let f = tickFormats.get(dec);
  if (!f) tickFormats.set(dec, (f = new Intl.NumberFormat(undefined, { minimumFractionDigits: dec, maximumFractionDigits: dec })));
  return splits.map((v) => (v == null ? '' : f.format(Math.abs(v) < incr * 1e-9 ? 0 : v).replace('-', '\u2212')));
}

/** Width of a value axis from its longest tick label. */
export function axisSize(u, values, axisIdx, cycleNum) {
  const axis = u.axes[axisIdx];
  if (cycleNum > 1) return axis._size;
  let size = axis.ticks.size + axis.gap;
  const longest = (values ?? []).reduce((acc, v) => (String(v).length > acc.length ? String(v) : acc), '');
  if (longest !== '') {
    u.ctx.font = axis.font[0];
    size += u.ctx.measureText(longest).width / dpr();
  }
  return Math.ceil(size) + (axis.label != null ? axis.labelSize : 0);
}

export function baseAxis(theme) {
  return {
    stroke: theme.axis,
    font: theme.font,
    labelFont: theme.font,
    grid: { stroke: theme.grid, width: 1 },
    ticks: { stroke: theme.grid, width: 1, size: 4 },
  };
}

export function watchWidth(el, fn) {
  let last = el.clientWidth, frame = 0;
  const ro = new ResizeObserver(() => {
    cancelAnimationFrame(frame);
    frame = requestAnimationFrame(() => {
      const w = el.clientWidth;
      if (w > 0 && w !== last) { last = w; fn(w); }
    });
  });
  ro.observe(el);
  return () => { cancelAnimationFrame(frame); ro.disconnect(); };
}

/** Canvas text with a halo in the background colour, readable over dense points. */
function haloText(ctx, text, x, y, color, halo, k) {
  ctx.textBaseline = 'bottom';
  ctx.lineJoin = 'round';
  ctx.lineWidth = 3 * k;
  ctx.strokeStyle = halo;
  ctx.strokeText(text, x, y);
  ctx.fillStyle = color;
  ctx.fillText(text, x, y);
}

/** Links the x (time) zoom of several TimeCharts. */
export class ZoomGroup {
  constructor(key) { this.key = key; this.members = new Set(); }
  add(chart) { this.members.add(chart); }
  remove(chart) { this.members.delete(chart); }
  zoom(win) { for (const c of this.members) c.setWindow(win); }
}

export class TimeChart {
  /**
   * opts: { title, unit, decimals, yLabel, columns: [{label, color}], prepared (from prepareTimeSeries),
   *         theme, group (ZoomGroup), startTod (s), height, describe (aria text) }
   */
  constructor(host, opts) {
    this.opts = opts;
    this.prepared = opts.prepared;
    this.window = null;
    this.group = opts.group;
    const { x } = this.prepared;
    this.fullRange = x.length ? [x[0], x[x.length - 1]] : [0, 1];
    if (this.fullRange[1] - this.fullRange[0] <= 0) this.fullRange = [this.fullRange[0] - 0.5, this.fullRange[0] + 0.5];

    this.note = h('p', { class: 'chart-note', attrs: { 'aria-live': 'polite' } });
    this.resetBtn = h('button', {
      type: 'button', class: 'btn btn-small', text: 'Reset zoom', disabled: true,
      on: { click: () => this.group ? this.group.zoom(null) : this.setWindow(null) },
    });
    this.plotEl = h('div', { class: 'chart-plot', attrs: { role: 'img', 'aria-label': opts.describe || opts.title } });
    host.append(
      h('div', { class: 'chart-toolbar' }, h('p', { class: 'chart-hint', text: 'Drag to zoom \u00b7 double-click or \u201cReset zoom\u201d to reset' }), this.resetBtn),
      this.plotEl,
      this.note,
    );
    this.host = host;
    this.width = Math.max(280, host.clientWidth || 600);
    this.u = new uPlot(this.options(), this.dataFor(null).data, this.plotEl);
    this.updateNote(this.last);
    this.group?.add(this);
    this.unwatch = watchWidth(host, (w) => this.resize(w));
  }

  height() { return this.opts.height ?? (this.width < 560 ? 220 : 280); }

  plotWidth() {
    // Bucket count: one per CSS pixel column of the plotting area.
    if (this.u) return Math.max(50, Math.round(this.u.bbox.width / dpr()));
    return Math.max(50, this.width - 80);
  }

  dataFor(win) {
    const [x0, x1] = win ?? this.fullRange;
    const { x, ys } = this.prepared;
    this.last = decimateMinMax(x, ys, x0, x1, this.plotWidth());
    return this.last;
  }

  options() {
    const { theme, unit, decimals, columns, startTod, interval } = this.opts;
    const span = this.fullRange[1] - this.fullRange[0];
    // Read-out precision follows the epoch interval: whole seconds at 1 Hz, tenths at 10 Hz, ...
    const readIncr = interval > 0 && interval < 1 ? interval : 1;
    return {
      width: this.width,
      height: this.height(),
      class: 'gn-uplot',
      cursor: {
        sync: this.group ? { key: this.group.key } : undefined,
        drag: { x: true, y: false, setScale: false },
        bind: {
          dblclick: () => () => { this.group ? this.group.zoom(null) : this.setWindow(null); return null; },
        },
      },
      legend: { live: true },
      scales: { x: { time: false } },
      axes: [
        {
          ...baseAxis(theme),
          label: 'Time since first epoch',
          labelSize: 18,
          incrs: TIME_INCRS,
          space: 70,
          values: (u, splits, ai, space, incr) => splits.map((v) => formatElapsed(v, incr, span)),
        },
        {
          ...baseAxis(theme),
          label: `${this.opts.yLabel} (${unit})`,
          labelSize: 18,
          size: axisSize,
          values: (u, splits, ai, space, incr) => formatTicks(splits, incr),
        },
      ],
      series: [
        {
          label: 'Time',
          value: (u, v) => (v == null ? '\u2014' : `${formatElapsed(v, readIncr, span)}${startTod != null ? ` (${clockOf(v, startTod)})` : ''}`),
        },
        ...columns.map((c) => ({
          label: c.label,
          stroke: c.color,
          width: 1.25,
          spanGaps: false,
          value: (u, v) => (v == null ? '\u2014' : `${formatFixed(v, decimals)} ${unit}`),
        })),
      ],
      hooks: {
        setSelect: [(u) => this.onSelect(u)],
      },
    };
  }

  onSelect(u) {
    const { left, width } = u.select;
    if (!(width > 2)) return;
    const t0 = u.posToVal(left, 'x');
    const t1 = u.posToVal(left + width, 'x');
    u.setSelect({ left: 0, top: 0, width: 0, height: 0 }, false);
    const win = [Math.max(t0, this.fullRange[0]), Math.min(t1, this.fullRange[1])];
    if (!(win[1] > win[0])) return;
    if (this.group) this.group.zoom(win); else this.setWindow(win);
  }

  setWindow(win) {
    this.window = win;
    const dec = this.dataFor(win);
    const [min, max] = win ?? this.fullRange;
    this.u.batch(() => {
      this.u.setData(dec.data, false);
      this.u.setScale('x', { min, max });
    });
    this.resetBtn.disabled = win == null;
    this.updateNote(dec);
  }

  updateNote(dec) {
    const { points, sorted, breaks, breakX } = this.prepared;
    const [x0, x1] = this.window ?? this.fullRange;
    // Epochs in view: the window's points minus the inserted gap breaks.
    const epochs = dec.inWindow - (lowerBound(breakX, x1 + 1e-9) - lowerBound(breakX, x0));
    const parts = [];
    if (dec.decimated) {
      parts.push(`Showing ${formatInt(dec.shown)} points for ${formatInt(epochs)} epochs in view (minimum and maximum per pixel column, so no spike is hidden); zoom in to see every epoch.`);
    } else {
      parts.push(`All ${formatInt(epochs)} epochs in view are drawn (${formatInt(points)} in total).`);
    }
    if (breaks) parts.push(`Lines are broken at ${formatInt(breaks)} gap${breaks === 1 ? '' : 's'}.`);
    if (sorted) parts.push('Time went backwards in the log; epochs are drawn in time order.');
    this.note.textContent = parts.join(' ');
  }

  resize(w) {
    this.width = w;
    this.u.setSize({ width: w, height: this.height() });
    this.setWindow(this.window);
  }

  destroy() {
    this.unwatch?.();
    this.group?.remove(this);
    this.u?.destroy();
  }
}

export class ScatterChart {
  /** opts: { prepared (from prepareScatter), cep50, cep95, theme, describe } */
  constructor(host, opts) {
    this.opts = opts;
    this.p = opts.prepared;
    this.view = null; // null = home; else { cx, cy, m } (m = metres per CSS pixel)
    this.readout = h('p', { class: 'chart-readout mono', text: 'Point at the chart to read a position.' });
    this.note = h('p', { class: 'chart-note', attrs: { 'aria-live': 'polite' } });
    this.resetBtn = h('button', {
      type: 'button', class: 'btn btn-small', text: 'Reset zoom', disabled: true,
      on: { click: () => this.setView(null) },
    });
    this.plotEl = h('div', { class: 'chart-plot', attrs: { role: 'img', 'aria-label': opts.describe } });
    host.append(
      h('div', { class: 'chart-toolbar' }, h('p', { class: 'chart-hint', text: 'Drag a rectangle to zoom \u00b7 double-click to reset' }), this.resetBtn),
      this.plotEl, this.readout, this.note,
    );
    this.host = host;
    this.size = this.sizeFor(host.clientWidth || 480);
    this.shown = { data: [[], []], shown: 0, inView: 0, thinned: false };
    this.u = new uPlot(this.options(), [[], []], this.plotEl);
    this.apply();
    this.unwatch = watchWidth(host, (w) => {
      this.size = this.sizeFor(w);
      this.u.setSize({ width: this.size.width, height: this.size.height });
      this.apply();
    });
  }

  sizeFor(w) {
    const width = Math.max(260, Math.min(w, 620));
    // Axis sizes are fixed (below) so the plotting area is exactly (width - 72) x (height - 46).
    return { width, height: Math.round(width - 72 + 46) };
  }

  plotDims() {
    const W = this.u ? this.u.bbox.width / dpr() : this.size.width - 72;
    const H = this.u ? this.u.bbox.height / dpr() : this.size.height - 46;
    return { W: Math.max(10, W), H: Math.max(10, H) };
  }

  homeView() {
    const { W, H } = this.plotDims();
    const { minX, maxX, minY, maxY } = this.p.bounds;
    const r = Number.isFinite(this.opts.cep95) ? this.opts.cep95 : 0;
    const x0 = Math.min(minX, -r, 0), x1 = Math.max(maxX, r, 0);
    const y0 = Math.min(minY, -r, 0), y1 = Math.max(maxY, r, 0);
    const sx = Number.isFinite(x1 - x0) && x1 > x0 ? x1 - x0 : 1;
    const sy = Number.isFinite(y1 - y0) && y1 > y0 ? y1 - y0 : 1;
    const m = Math.max(sx / W, sy / H) * 1.1;
    return { cx: Number.isFinite(x0) ? (x0 + x1) / 2 : 0, cy: Number.isFinite(y0) ? (y0 + y1) / 2 : 0, m };
  }

  ranges() {
    const v = this.view ?? this.homeView();
    const { W, H } = this.plotDims();
    return { x0: v.cx - (v.m * W) / 2, x1: v.cx + (v.m * W) / 2, y0: v.cy - (v.m * H) / 2, y1: v.cy + (v.m * H) / 2, m: v.m };
  }

  options() {
    const { theme } = this.opts;
    const axisVals = (u, splits, ai, space, incr) => formatTicks(splits, incr);
    return {
      width: this.size.width,
      height: this.size.height,
      class: 'gn-scatter',
      legend: { show: false },
      cursor: {
        drag: { x: true, y: true, setScale: false, uni: 10 },
        points: { size: 10, width: 2, stroke: theme.text, fill: 'transparent' },
        dataIdx: (u, si, closestIdx) => (si === 0 ? closestIdx : this.nearest(u)),
        bind: { dblclick: () => () => { this.setView(null); return null; } },
      },
      scales: {
        x: { time: false, auto: false, range: () => { const r = this.ranges(); return [r.x0, r.x1]; } },
        y: { auto: false, range: () => { const r = this.ranges(); return [r.y0, r.y1]; } },
      },
      axes: [
        { ...baseAxis(theme), label: 'East (m)', labelSize: 18, size: 46, space: 60, values: axisVals },
        { ...baseAxis(theme), label: 'North (m)', labelSize: 18, size: 72, space: 40, values: axisVals },
      ],
      series: [
        { label: 'East' },
        {
          label: 'North',
          stroke: theme.points,
          fill: theme.points,
          paths: () => null,
          points: { show: true, size: this.p.count > 3000 ? 3 : 5, width: 0, fill: theme.points, stroke: theme.points },
        },
      ],
      hooks: {
        setSelect: [(u) => this.onSelect(u)],
        setCursor: [(u) => this.onCursor(u)],
        draw: [(u) => this.drawCircles(u)],
        setSize: [() => queueMicrotask(() => this.apply())],
      },
    };
  }

  /** Index of the displayed point nearest to the cursor (within 12 px), or null. */
  nearest(u) {
    const { left, top } = u.cursor;
    if (left == null || left < 0 || top == null || top < 0) return null;
    const [X, Y] = this.shown.data;
    if (!X.length) return null;
    const xv = u.posToVal(left, 'x'), yv = u.posToVal(top, 'y');
    const m = this.ranges().m, lim = 12 * m;
    let best = null, bestD = lim * lim;
    for (let i = lowerBound(X, xv - lim); i < X.length && X[i] <= xv + lim; i++) {
      const d = (X[i] - xv) ** 2 + (Y[i] - yv) ** 2;
      if (d <= bestD) { bestD = d; best = i; }
    }
    return best;
  }

  onCursor(u) {
    const { left, top, idxs } = u.cursor;
    if (left == null || left < 0) { this.readout.textContent = 'Point at the chart to read a position.'; return; }
    const i = idxs?.[1];
    const [X, Y] = this.shown.data;
    let e, n, what;
    if (i != null && X[i] != null) { e = X[i]; n = Y[i]; what = 'Point'; } else { e = u.posToVal(left, 'x'); n = u.posToVal(top, 'y'); what = 'Cursor'; }
    this.readout.textContent = `${what}: East ${formatFixed(e, 3)} m, North ${formatFixed(n, 3)} m, distance ${formatFixed(Math.hypot(e, n), 3)} m`;
  }

  onSelect(u) {
    const { left, top, width, height } = u.select;
    u.setSelect({ left: 0, top: 0, width: 0, height: 0 }, false);
    if (!(width > 3 || height > 3)) return;
    const { W, H } = this.plotDims();
    const cur = this.ranges();
    const cx = u.posToVal(left + width / 2, 'x');
    const cy = u.posToVal(top + height / 2, 'y');
    const m = Math.max(1e-5, Math.max(width / W, height / H) * cur.m);
    this.setView({ cx, cy, m });
  }

  setView(view) {
    this.view = view;
    this.resetBtn.disabled = view == null;
    this.apply();
  }

  /** Re-thin the points for the current view and set both scales (equal metres per pixel). */
  apply() {
    if (!this.u) return;
    const r = this.ranges();
    this.shown = thinScatter(this.p.ex, this.p.ny, r, r.m);
    this.u.batch(() => {
      this.u.setData(this.shown.data, false);
      this.u.setScale('x', { min: r.x0, max: r.x1 });
      this.u.setScale('y', { min: r.y0, max: r.y1 });
    });
    const { shown, inView, thinned } = this.shown;
    this.note.textContent = thinned
      ? `Showing ${formatInt(shown)} of ${formatInt(inView)} points in view (one per pixel); zoom in for every point. Both axes use the same scale.`
      : `All ${formatInt(inView)} points in view are drawn (${formatInt(this.p.count)} in total). Both axes use the same scale.`;
  }

  drawCircles(u) {
    const { theme, cep50, cep95 } = this.opts;
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    const ox = u.valToPos(0, 'x', true), oy = u.valToPos(0, 'y', true);
    const k = dpr();
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, width, height);
    ctx.clip();
    // Reference mark.
    ctx.strokeStyle = theme.text;
    ctx.lineWidth = 1.5 * k;
    ctx.beginPath();
    ctx.moveTo(ox - 6 * k, oy); ctx.lineTo(ox + 6 * k, oy);
    ctx.moveTo(ox, oy - 6 * k); ctx.lineTo(ox, oy + 6 * k);
    ctx.stroke();
    ctx.font = `${11 * k}px ${theme.font.replace(/^\d+px\s*/, '')}`;
    for (const [name, r, color, dash] of [['CEP50', cep50, theme.cep50, [6, 4]], ['CEP95', cep95, theme.cep95, []]]) {
      if (!(r > 0)) continue;
      const rx = Math.abs(u.valToPos(r, 'x', true) - ox);
      const ry = Math.abs(u.valToPos(r, 'y', true) - oy);
      ctx.strokeStyle = color;
      ctx.lineWidth = 2 * k;
      ctx.setLineDash(dash.map((d) => d * k));
      ctx.beginPath();
      ctx.ellipse(ox, oy, rx, ry, 0, 0, Math.PI * 2);
      ctx.stroke();
      ctx.setLineDash([]);
      const a = -Math.PI / 4;
      haloText(ctx, `${name} ${formatFixed(r, 2)} m`, ox + rx * Math.cos(a) + 4 * k, oy + ry * Math.sin(a) - 2 * k, color, theme.surface, k);
    }
    ctx.restore();
  }

  destroy() {
    this.unwatch?.();
    this.u?.destroy();
  }
}

export class CdfChart {
  /** opts: { cdf (from radialCdf), cep50, cep95, theme, describe } */
  constructor(host, opts) {
    this.opts = opts;
    this.plotEl = h('div', { class: 'chart-plot', attrs: { role: 'img', 'aria-label': opts.describe } });
    this.note = h('p', { class: 'chart-note' });
    host.append(h('div', { class: 'chart-toolbar' }, h('p', { class: 'chart-hint', text: 'Drag to zoom \u00b7 double-click to reset' })), this.plotEl, this.note);
    const { cdf } = opts;
    this.note.textContent = cdf.shown < cdf.count
      ? `The curve is drawn through ${formatInt(cdf.shown)} of the ${formatInt(cdf.count)} sorted errors, evenly by rank.`
      : `All ${formatInt(cdf.count)} errors are drawn.`;
    this.width = Math.max(260, host.clientWidth || 480);
    this.u = new uPlot(this.options(), cdf.data, this.plotEl);
    this.unwatch = watchWidth(host, (w) => { this.width = w; this.u.setSize({ width: w, height: this.height() }); });
  }

  height() { return Math.round(Math.min(420, Math.max(240, this.width * 0.7))); }

  options() {
    const { theme, cep50, cep95 } = this.opts;
    return {
      width: this.width,
      height: this.height(),
      class: 'gn-uplot',
      legend: { live: true },
      cursor: { drag: { x: true, y: false } },
      scales: {
        x: { time: false, range: (u, min, max) => [0, max > 0 ? max : 1] },
        y: { auto: false, range: [0, 100] },
      },
      axes: [
        { ...baseAxis(theme), label: 'Horizontal error (m)', labelSize: 18, values: (u, sp, ai, space, incr) => formatTicks(sp, incr) },
        { ...baseAxis(theme), label: 'Epochs within (%)', labelSize: 18, size: 56, splits: () => [0, 25, 50, 75, 100], values: (u, sp) => sp.map((v) => `${v}`) },
      ],
      series: [
        { label: 'Error', value: (u, v) => (v == null ? '\u2014' : `${formatFixed(v, 3)} m`) },
        { label: 'Within', stroke: theme.north, width: 2, value: (u, v) => (v == null ? '\u2014' : `${v.toFixed(1)} %`) },
      ],
      hooks: {
        draw: [(u) => {
          const ctx = u.ctx, k = dpr();
          const { left, top, width, height } = u.bbox;
          ctx.save();
          ctx.beginPath(); ctx.rect(left, top, width, height); ctx.clip();
          ctx.font = `${11 * k}px ${theme.font.replace(/^\d+px\s*/, '')}`;
          for (const [name, r, p, color, dash] of [['CEP50', cep50, 50, theme.cep50, [6, 4]], ['CEP95', cep95, 95, theme.cep95, []]]) {
            if (!Number.isFinite(r)) continue;
            const x = u.valToPos(r, 'x', true), y = u.valToPos(p, 'y', true);
            ctx.strokeStyle = color; ctx.lineWidth = 1.5 * k; ctx.setLineDash(dash.map((d) => d * k));
            ctx.beginPath(); ctx.moveTo(left, y); ctx.lineTo(x, y); ctx.lineTo(x, top + height); ctx.stroke();
            ctx.setLineDash([]);
            // Above the level line and left of the vertical one: the curve never goes there.
            const label = `${name} ${formatFixed(r, 2)} m`;
            const tw = ctx.measureText(label).width;
            haloText(ctx, label, Math.max(left + 4 * k, x - 6 * k - tw), y - 3 * k, color, theme.surface, k);
          }
          ctx.restore();
        }],
      },
    };
  }

  destroy() { this.unwatch?.(); this.u?.destroy(); }
}
