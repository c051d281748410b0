// ScatterChart: north against east with equal metres per pixel on both axes, drawn by uPlot, CEP50
// and CEP95 circles in a draw hook, rectangle zoom that keeps the aspect, nearest-point read-out.

import uPlot from '../vendor/uPlot.esm.js';
import { h } from '../ui/dom.js';
import { formatFixed, formatInt, formatLength } from '../ui/format.js';
import { thinScatter, lowerBound } from './series.js';
import { dpr, formatTicks, baseAxis, watchWidth, haloText } from './common.js';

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
          points: { show: true, size: this.pointPx(), width: 0, fill: theme.points, stroke: theme.points },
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
    this.readout.textContent = `${what}: East ${formatLength(e, 4)}, North ${formatLength(n, 4)}, distance ${formatLength(Math.hypot(e, n), 4)}`;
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

  /** The drawn points' size, px. */
  pointPx() {
    return this.p.count > 3000 ? 3 : 5;
  }

  /** Re-thin the points for the current view and set both scales (equal metres per pixel). */
  apply() {
    if (!this.u) return;
    const r = this.ranges();
    // One point per cell of the drawn points' size (3 px beyond 3 000 points): a finer cell draws
    // points over each other, at the cost of one arc each.
    this.shown = thinScatter(this.p.ex, this.p.ny, r, this.pointPx() * r.m);
    this.u.batch(() => {
      this.u.setData(this.shown.data, false);
      this.u.setScale('x', { min: r.x0, max: r.x1 });
      this.u.setScale('y', { min: r.y0, max: r.y1 });
    });
    const { shown, inView, thinned } = this.shown;
    this.note.textContent = thinned
      ? `Showing ${formatInt(shown)} of ${formatInt(inView)} points in view (one per ${this.pointPx()} \u00d7 ${this.pointPx()} pixels, the points' size); zoom in for every point. Both axes use the same scale.`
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
      haloText(ctx, `${name} ${formatLength(r)}`, ox + rx * Math.cos(a) + 4 * k, oy + ry * Math.sin(a) - 2 * k, color, theme.surface, k);
    }
    ctx.restore();
  }

  destroy() {
    this.unwatch?.();
    this.u?.destroy();
  }
}
