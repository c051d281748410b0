// CdfChart: the distribution of the horizontal error (share of epochs within a radius), drawn by
// uPlot, with the CEP50 and CEP95 levels marked.

import uPlot from '../vendor/uPlot.esm.js';
import { h } from '../ui/dom.js';
import { formatFixed, formatInt, formatLength } from '../ui/format.js';
import { dpr, formatTicks, baseAxis, watchWidth, haloText } from './common.js';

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
        { label: 'Error', value: (u, v) => (v == null ? '\u2014' : formatLength(v, 4)) },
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
            const label = `${name} ${formatLength(r)}`;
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
