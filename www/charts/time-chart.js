// TimeChart: several quantities against time since the first epoch, drawn by uPlot (vendored, same
// origin), with min/max decimation recomputed for the visible window, drag-to-zoom (linked across a
// ZoomGroup), double-click or the "Reset zoom" button to reset, and uPlot's live legend as the
// cursor read-out. And the elapsed-time and time-of-day labels of its axis.

import uPlot from '../vendor/uPlot.esm.js';
import { h } from '../ui/dom.js';
import { formatFixed, formatInt } from '../ui/format.js';
import { decimateMinMax, lowerBound } from './series.js';
import { dpr, formatTicks, axisSize, baseAxis, watchWidth } from './common.js';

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

/**
 * The elapsed-time x axis of a chart spanning `span` seconds: tick steps and h:mm:ss labels
 * (uPlot axis options). The Log view's time charts and the Filter view's charts share it.
 */
export function elapsedAxis(span) {
  return { incrs: TIME_INCRS, space: 70, values: (u, splits, ai, space, incr) => splits.map((v) => formatElapsed(v, incr, span)) };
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
          ...elapsedAxis(span),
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
