// XYChart: a uPlot chart of several curves against one x (log or linear axes), each curve optionally
// with a shaded band between a lower and an upper curve (confidence intervals), curves grouped so
// that a group (an axis: north, east, up) can be shown or hidden at once. Curves on different x
// grids (a periodogram and its log-binned version) are merged onto one x. Drag to zoom, double-click
// to reset; the read-out under the chart gives the values at the cursor.
//
// Used by the Spectra view (PSD, Allan deviation, autocorrelation) and the Planner (Fig. 1).

import uPlot from '../vendor/uPlot.esm.js';
import { h } from '../ui/dom.js';
import { formatSci, superscript } from '../ui/format.js';
import { baseAxis, axisSize, formatTicks, watchWidth } from './common.js';

/** "#0072b2" / "rgb(0, 114, 178)" with an alpha. */
export function withAlpha(color, a) {
  const c = String(color).trim();
  let m = /^#([0-9a-f]{6})$/i.exec(c);
  if (m) {
    const n = parseInt(m[1], 16);
    return `rgba(${(n >> 16) & 255}, ${(n >> 8) & 255}, ${n & 255}, ${a})`;
  }
  m = /^#([0-9a-f]{3})$/i.exec(c);
  if (m) {
    const [r, g, b] = m[1].split('').map((d) => parseInt(d + d, 16));
    return `rgba(${r}, ${g}, ${b}, ${a})`;
  }
  m = /^rgba?\(([^,]+),([^,]+),([^,)]+)/i.exec(c);
  if (m) return `rgba(${m[1].trim()}, ${m[2].trim()}, ${m[3].trim()}, ${a})`;
  return c;
}

/** Tick labels of a log axis: 0.01, 0.1, 1, 10, 100, 1000, else 10⁻⁵ or 2×10⁻⁵. */
export function logTicks(splits) {
  return splits.map((v) => {
    if (v == null || !(v > 0)) return '';
    const e = Math.floor(Math.log10(v) + 1e-9);
    const m = Math.round(v / 10 ** e);
    if (e >= -2 && e <= 3) return String(Number((m * 10 ** e).toPrecision(3)));
    return m === 1 ? `10${superscript(e)}` : `${m}\u00d710${superscript(e)}`;
  });
}

/** Merge several ascending x arrays into one ascending x without repeats; returns { x, index }. */
function mergeX(xs) {
  const all = [];
  for (const x of xs) for (let i = 0; i < x.length; i++) if (Number.isFinite(x[i])) all.push(x[i]);
  all.sort((a, b) => a - b);
  const x = [];
  for (const v of all) if (!x.length || v !== x[x.length - 1]) x.push(v);
  const pos = new Map(x.map((v, i) => [v, i]));
  return { x, index: (v) => pos.get(v) };
}

/**
 * opts: {
 *   xLabel, yLabel, xLog = true, yLog = true, theme, describe, height,
 *   traces: [{ label, group, color, x, y, lo?, hi?, bandColor?, bandTrue?: { lo, hi }, style: 'line'|'thin'|'bold'|'points'|'dash', unit? }],
 *   formatX(v) → string, formatY(v) → string (read-out), hint?, note?,
 *   xAxis? (uPlot axis options replacing the x axis' ticks and labels, e.g. charts/time-chart's elapsedAxis)
 * }
 * x, y, lo, hi: arrays (or Float64Arrays) of one length per trace; non-finite values (and, on a log
 * axis, values ≤ 0) are not drawn. bandTrue: the band's real edges when lo/hi are clipped for
 * drawing (the read-out gives these).
 */
export class XYChart {
  constructor(host, opts) {
    this.opts = opts;
    this.host = host;
    this.hidden = new Set();
    this.plotEl = h('div', { class: 'chart-plot', attrs: { role: 'img', 'aria-label': opts.describe || '' } });
    this.readout = h('p', { class: 'chart-readout mono', text: '' });
    this.resetBtn = h('button', {
      type: 'button', class: 'btn btn-small', text: 'Reset zoom', disabled: true,
      on: { click: () => this.resetZoom() },
    });
    this.build();
    host.append(
      h('div', { class: 'chart-toolbar' }, h('p', { class: 'chart-hint', text: opts.hint || 'Drag to zoom \u00b7 double-click to reset' }), this.resetBtn),
      ...[this.plotEl, this.legend(), this.readout, opts.note ? h('p', { class: 'chart-note', text: opts.note }) : null].filter(Boolean),
    );
    this.width = Math.max(260, host.clientWidth || 560);
    this.u = new uPlot(this.options(), this.data, this.plotEl);
    this.idleReadout();
    this.unwatch = watchWidth(host, (w) => { this.width = w; this.u.setSize({ width: w, height: this.height() }); });
  }

  /** A static key of the curves (uPlot's own legend is off: band edges would crowd it). */
  legend() {
    this.keys = new Map();
    const items = this.main.map(({ trace }) => {
      const swatch = h('span', { class: ['xy-swatch', `xy-swatch-${trace.style || 'line'}`], attrs: { 'aria-hidden': 'true' } });
      swatch.style.color = trace.color; // CSSOM, allowed by the CSP
      const li = h('li', { class: 'xy-key', dataset: { group: trace.group ?? '' } }, swatch, trace.label);
      return li;
    });
    if (this.bands.length && this.opts.bandLabel !== false) {
      const sw = h('span', { class: 'xy-swatch xy-swatch-band', attrs: { 'aria-hidden': 'true' } });
      items.push(h('li', { class: 'xy-key' }, sw, this.opts.bandLabel || 'shaded: confidence band'));
    }
    this.legendEl = h('ul', { class: 'xy-legend' }, items);
    return this.legendEl;
  }

  height() { return this.opts.height || Math.round(Math.min(400, Math.max(240, this.width * 0.55))); }

  /** uPlot series and data from the traces. */
  build() {
    const { traces, xLog = true, yLog = true } = this.opts;
    const ok = (v, log) => v != null && Number.isFinite(v) && (!log || v > 0);
    const merged = mergeX(traces.map((t) => Array.from(t.x).filter((v) => ok(v, xLog))));
    const n = merged.x.length;
    const column = (t, arr) => {
      const out = new Array(n).fill(null);
      for (let i = 0; i < t.x.length; i++) {
        if (!ok(t.x[i], xLog)) continue;
        const v = arr[i];
        if (ok(v, yLog)) out[merged.index(t.x[i])] = v;
      }
      return out;
    };
    this.x = merged.x;
    this.data = [merged.x];
    this.series = [{ label: 'x' }];
    this.bands = [];
    this.main = []; // { si, trace }
    const spanGaps = true; // curves on merged grids have nulls where another curve has a point
    for (const t of traces) {
      if (t.lo && t.hi) {
        const hiIdx = this.series.length;
        const edge = { stroke: 'rgba(0,0,0,0)', width: 0, points: { show: false }, spanGaps, group: t.group, band: true };
        this.series.push({ ...edge, label: `${t.label} upper` });
        this.data.push(column(t, t.hi));
        this.series.push({ ...edge, label: `${t.label} lower` });
        this.data.push(column(t, t.lo));
        const read = t.bandTrue ? { hi: column(t, t.bandTrue.hi), lo: column(t, t.bandTrue.lo) } : null;
        this.bands.push({ series: [hiIdx, hiIdx + 1], fill: t.bandColor || withAlpha(t.color, 0.16), read });
      }
      const style = t.style || 'line';
      const s = {
        label: t.label,
        stroke: style === 'thin' ? withAlpha(t.color, 0.55) : t.color,
        width: style === 'bold' ? 2.25 : style === 'thin' ? 1 : 1.5,
        dash: style === 'dash' ? [6, 4] : undefined,
        spanGaps,
        group: t.group,
        points: style === 'points' || style === 'bold'
          ? { show: true, size: 5, width: 1, fill: t.color, stroke: t.color }
          : { show: false },
      };
      this.main.push({ si: this.series.length, trace: t });
      this.series.push(s);
      this.data.push(column(t, t.y));
    }
  }

  options() {
    const { theme, xLabel, yLabel, xLog = true, yLog = true } = this.opts;
    const vals = (log) => (u, splits, ai, space, incr) => (log ? logTicks(splits) : formatTicks(splits, incr));
    return {
      width: this.width,
      height: this.height(),
      class: 'gn-uplot',
      legend: { show: false },
      cursor: { drag: { x: true, y: false, setScale: true }, points: { show: false } },
      scales: {
        x: { time: false, distr: xLog ? 3 : 1, log: 10 },
        y: { distr: yLog ? 3 : 1, log: 10 },
      },
      axes: [
        { ...baseAxis(theme), label: xLabel, labelSize: 18, space: 60, values: vals(xLog), ...this.opts.xAxis },
        { ...baseAxis(theme), label: yLabel, labelSize: 18, size: axisSize, values: vals(yLog) },
      ],
      series: this.series,
      bands: this.bands,
      hooks: {
        ready: [(u) => { this.home = { min: u.scales.x.min, max: u.scales.x.max }; }],
        setCursor: [(u) => this.onCursor(u)],
        setScale: [(u, key) => { if (key === 'x') this.onScale(u); }],
      },
    };
  }

  onScale(u) {
    if (!this.home) return; // the first (automatic) scale
    const { min, max } = u.scales.x;
    const near = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(Math.abs(a), Math.abs(b), 1e-300);
    this.resetBtn.disabled = near(min, this.home.min) && near(max, this.home.max);
  }

  resetZoom() {
    if (this.home) this.u.setScale('x', { ...this.home });
  }

  idleReadout() {
    this.readout.textContent = 'Point at the chart to read values.';
  }

  onCursor(u) {
    const i = u.cursor.idx;
    if (i == null || u.cursor.left == null || u.cursor.left < 0) { this.idleReadout(); return; }
    const fx = this.opts.formatX || ((v) => formatSci(v, 4));
    const fy = this.opts.formatY || ((v) => formatSci(v, 4));
    const parts = [`${this.opts.xName || 'x'} = ${fx(this.x[i])}`];
    for (const { si, trace } of this.main) {
      if (!u.series[si].show || trace.readout === false) continue;
      const col = this.data[si];
      // The nearest drawn point of this curve (curves on other grids have gaps here).
      let j = i;
      for (let d = 0; d < 40; d++) {
        if (col[i + d] != null) { j = i + d; break; }
        if (col[i - d] != null) { j = i - d; break; }
        j = -1;
      }
      if (j < 0 || col[j] == null) continue;
      let text = `${trace.label} ${fy(col[j])}`;
      if (j !== i) text += ` (at ${fx(this.x[j])})`;
      const band = this.bands.find((b) => b.series[1] + 1 === si);
      if (band) {
        const hi = (band.read?.hi ?? this.data[band.series[0]])[j], lo = (band.read?.lo ?? this.data[band.series[1]])[j];
        if (hi != null && lo != null) text += ` [${fy(lo)}, ${fy(hi)}]`;
      }
      parts.push(text);
    }
    this.readout.textContent = parts.join(' \u00b7 ');
  }

  /** Show or hide every curve (and band) of a group. */
  setGroupVisible(group, on) {
    if (on) this.hidden.delete(group); else this.hidden.add(group);
    this.legendEl?.querySelectorAll('.xy-key').forEach((li) => { if (li.dataset.group === group) li.hidden = !on; });
    this.u.batch(() => {
      this.series.forEach((s, si) => {
        if (si > 0 && s.group === group && this.u.series[si].show !== on) this.u.setSeries(si, { show: on });
      });
    });
  }

  destroy() {
    this.unwatch?.();
    this.u?.destroy();
  }
}
