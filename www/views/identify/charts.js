// The charts of the Identification view: per axis the log-binned PSD with the fitted model spectra
// and their bands, the error beside its simulated model with both autocorrelations (Fig. 2d), and
// the Bode diagrams of the selected models.
//
// Conventions (../shared/paper/NOTES.md): S(ω) two-sided per rad/s (m²·s); P(f) = 2·S(2πf) one-sided
// per Hz. The core's bins hold y = ln S (bias-corrected) and s, its sd in log units: the band is
// exp(y ± 1.96 s). The curves' bands are ±1.96 se of the fitted ln S (delta method, in the core).

import { h, clear } from '../../ui/dom.js';
import { kv, kvTable } from '../../ui/widgets.js';
import { formatInt, formatSci, outCell } from '../../ui/format.js';
import { chartTheme } from '../../ui/theme.js';
import { XYChart, withAlpha } from '../../charts/xy-chart.js';
import { TimeChart } from '../../charts/time-chart.js';
import { prepareTimeSeries, f64 } from '../../charts/series.js';
import { KIND_NAME, MODEL_NAME, sci } from './tables.js';

const TWO_PI = 2 * Math.PI;
const Z95 = 1.96;
const FLOOR = 1e-12; // the smallest density the PSD chart draws (m²·s)

/**
 * The chart's traces, and whether something was clipped: undetermined fits have bands (and
 * sometimes curves) spanning hundreds of decades, which a log axis cannot draw (uPlot's splits
 * underflow). Everything is kept within 10⁴ of the binned PSD's range, and above FLOOR (uPlot's
 * log axis cannot draw smaller numbers; a PSD that small is a constant series): curves are cut
 * there, bands clamped to it.
 */
function psdTraces(axis, f, theme, one) {
  const k = one ? 2 : 1; // P(f) = 2 S(2πf), away from DC (the bins and curves exclude it)
  const xs = (w) => (one ? w.map((v) => v / TWO_PI) : w);
  const traces = [];
  const bins = f.bins || {};
  const bx = f64(bins.omega_rad_s), by = f64(bins.y), bs = f64(bins.s);
  let lo = Infinity, hi = -Infinity;
  for (const v of by || []) if (Number.isFinite(v)) { lo = Math.min(lo, k * Math.exp(v)); hi = Math.max(hi, k * Math.exp(v)); }
  const wLo = Math.max(lo < Infinity ? lo / 1e4 : FLOOR, FLOOR), wHi = hi > FLOOR ? hi * 1e4 : FLOOR;
  traces.tiny = !(hi > FLOOR);
  traces.clipped = false;
  const cut = (a) => a.map((v) => { if (v < wLo || v > wHi) { traces.clipped = true; return NaN; } return v; });
  const clamp = (a) => a.map((v) => { if (Number.isNaN(v)) return v; if (!(v >= wLo && v <= wHi)) { traces.clipped = true; return v > wHi ? wHi : wLo; } return v; });
  if (bx?.length) {
    traces.push({
      label: 'PSD, log-binned', group: 'data', color: theme[axis], style: 'points',
      x: xs(bx), y: cut(by.map((v) => k * Math.exp(v))),
      lo: clamp(by.map((v, i) => k * Math.exp(v - Z95 * bs[i]))), hi: clamp(by.map((v, i) => k * Math.exp(v + Z95 * bs[i]))),
      bandColor: withAlpha(theme[axis], 0.14),
    });
  }
  const c = f.curves || {};
  const cx = f64(c.omega_rad_s);
  for (const [m, color, name] of [['gm1', theme.cep95, 'first order'], ['gm2', theme.cep50, 'second order']]) {
    const y = f64(c[m]);
    if (!y?.length || !f[m]) continue;
    const selected = f.selected === m;
    traces.push({
      label: `${name}${selected ? ' (selected)' : ''}`, group: m, color, style: selected ? 'bold' : 'dash',
      x: xs(cx), y: cut(y.map((v) => k * v)), lo: clamp(f64(c[`${m}_low`]).map((v) => k * v)), hi: clamp(f64(c[`${m}_high`]).map((v) => k * v)),
      bandColor: withAlpha(color, selected ? 0.2 : 0.08),
    });
  }
  const mlKind = f.ml?.selected_kind;
  const ml = f64(c.ml);
  if (mlKind && ml?.length) {
    traces.push({ label: `maximum likelihood (${KIND_NAME[mlKind] || mlKind})`, group: 'ml', color: theme.text, style: 'dash', x: xs(cx), y: cut(ml.map((v) => k * v)) });
  }
  return traces;
}

/** The PSD chart of each axis into its host under `root`, S(ω) or P(f) (`one`); returns the charts. */
export function psdCharts(root, data, axes, one) {
  const theme = chartTheme();
  const out = [];
  for (const [axis, label] of axes) {
    const f = data.fits?.[axis];
    const host = root.querySelector(`[data-chart="psd-${axis}"]`);
    if (!f || !host) continue;
    clear(host);
    const lab = host.parentElement.querySelector('.density-label');
    lab.textContent = one ? 'P(f), one-sided, m\u00b2/Hz' : 'S(\u03c9), two-sided, m\u00b2/(rad/s)';
    lab.dataset.value = one ? 'one_sided_per_hz' : 'two_sided_per_rad_s';
    const traces = psdTraces(axis, f, theme, one);
    if (traces.tiny) {
      host.append(h('p', { class: 'missing', text: 'The spectrum is below 10\u207b\u00b9\u00b2 m\u00b2\u00b7s throughout: this error is constant to rounding (a receiver repeating one position), and there is nothing to draw on a log axis.' }));
      continue;
    }
    if (!traces.length) { host.append(h('p', { class: 'missing', text: 'No spectrum bins to show.' })); continue; }
    out.push(new XYChart(host, {
      theme, traces, height: 320,
      xLabel: one ? 'f (Hz)' : '\u03c9 (rad/s)', xName: one ? 'f' : '\u03c9',
      yLabel: one ? 'P(f), one-sided (m\u00b2/Hz)' : 'S(\u03c9), two-sided (m\u00b2/(rad/s))',
      formatX: (v) => `${formatSci(v, 4)} ${one ? 'Hz' : 'rad/s'}`, formatY: (v) => formatSci(v, 3),
      bandLabel: 'shaded: 95 % bands',
      describe: `Log-log chart of the ${label.toLowerCase()} position error's power spectral density, log-binned with its 95 % band, and the fitted first- and second-order model spectra with their 95 % bands; the selected model is drawn bold; the maximum-likelihood model's spectrum dashed.`,
      note: `Points: the log-binned PSD (bias-corrected), shaded its 95 % band exp(y \u00b1 1.96 s); lines: the sampled model spectra fitted to them, shaded \u00b11.96 se of the fit. Bold: the selected model; dashed: the other, and the spectrum of the model maximum likelihood selected (fitted to the samples, not to these bins).${traces.clipped ? ' Clipped to 10\u2074 beyond the binned PSD\u2019s range: a band (or curve) reaching the edge extends far beyond it (a parameter is not determined).' : ''}`,
    }));
  }
  return out;
}

/** Each axis' error beside its simulated model, and both autocorrelations, into their hosts under `root`; returns the charts. */
export function simulationCharts(root, data, axes) {
  const theme = chartTheme();
  const out = [];
  for (const [axis, label] of axes) {
    const f = data.fits?.[axis];
    const simHost = root.querySelector(`[data-chart="sim-${axis}"]`);
    const acfHost = root.querySelector(`[data-chart="acf-${axis}"]`);
    if (!f || !simHost) continue;
    const s = data.series?.[axis];
    if (!s || s.error) {
      simHost.append(h('p', { class: 'missing', text: `No simulation: ${s?.error || 'nothing to simulate'}.` }));
    } else {
      const prepared = prepareTimeSeries(f64(s.x), [f64(s.real), f64(s.simulated)], Infinity);
      const note = `${s.decimated ? `${formatInt(s.n)} epochs drawn as ${formatInt(s.shown)} points (minimum and maximum per bucket)` : `All ${formatInt(s.n)} epochs drawn`}; the ${s.model} model simulated by the core over the same epochs (\u0394t = ${formatSci(s.dt_s, 4)} s, the axis\u2019 own interval; n = ${formatInt(s.n)}; seed ${s.seed}) with the data\u2019s gaps.`;
      const c = new NotedTimeChart(simHost, {
        theme, prepared, unit: 'm', decimals: 2, yLabel: `${label} error`, interval: s.dt_s, height: 260,
        columns: [{ label: 'real', color: theme[axis] }, { label: 'simulated', color: theme.cep95 }],
        describe: `Chart of the ${label.toLowerCase()} position error against time and of the identified ${MODEL_NAME[s.model]} model simulated over the same epochs.`,
        noteText: note,
      });
      out.push(c);
    }
    const sim = f.simulation;
    if (!sim?.lag_s?.length) {
      acfHost.append(h('p', { class: 'missing', text: 'No autocorrelation (no model was selected, or the record is too short).' }));
      continue;
    }
    const x = f64(sim.lag_s);
    out.push(new XYChart(acfHost, {
      theme, xLog: false, yLog: false, height: 260,
      traces: [
        { label: 'real', group: 'real', color: theme[axis], x, y: f64(sim.acf_data), style: 'line' },
        { label: `simulated (${sim.model}, seed ${sim.seed})`, group: 'sim', color: theme.cep95, x, y: f64(sim.acf_simulated), style: 'dash' },
      ],
      xLabel: 'Lag (s)', xName: 'lag', yLabel: 'Autocorrelation',
      formatX: (v) => `${formatSci(v, 4)} s`, formatY: (v) => formatSci(v, 3),
      describe: `Chart of the autocorrelation of the ${label.toLowerCase()} error and of its simulated model against lag.`,
    }));
    const drawn = s && !s.error ? [
      kv('Grid interval \u0394t', outCell(`sim.${axis}.dt_s`, s.dt_s, `${formatSci(s.dt_s, 4)} s`)),
      kv('Epochs on the grid', outCell(`sim.${axis}.n`, s.n, formatInt(s.n))),
    ] : [];
    acfHost.append(kvTable('id-kv', null, [
      ...drawn,
      kv('Standard deviation, real', outCell(`sim.${axis}.sd_data`, sim.sd_data, `${sci(sim.sd_data)} m`)),
      kv('Standard deviation, simulated', outCell(`sim.${axis}.sd_simulated`, sim.sd_simulated, `${sci(sim.sd_simulated)} m`)),
      kv('Seed', outCell(`sim.${axis}.seed`, sim.seed, String(sim.seed))),
    ]));
  }
  return out;
}

/** The Bode diagrams (magnitude, phase) of each axis' selected model into `host`; returns the charts. */
export function bodeCharts(host, data, axes) {
  const theme = chartTheme();
  const out = [];
  const mag = [], phase = [];
  for (const [axis, label] of axes) {
    const f = data.fits?.[axis];
    const b = f?.bode;
    const x = f64(b?.omega_rad_s);
    if (!f?.selected || !x?.length) continue;
    const name = `${label} (${f.selected === 'gm1' ? 'first' : 'second'} order)`;
    mag.push({ label: name, group: axis, color: theme[axis], x, y: f64(b.magnitude_db) });
    phase.push({ label: name, group: axis, color: theme[axis], x, y: f64(b.phase_deg) });
  }
  const magHost = h('div', { class: 'chart-host', dataset: { chart: 'bode-magnitude' } });
  const phaseHost = h('div', { class: 'chart-host', dataset: { chart: 'bode-phase' } });
  host.append(
    h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title', text: 'Magnitude |G(j\u03c9)|, dB' }), magHost),
    h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title', text: 'Phase \u2220G(j\u03c9), degrees' }), phaseHost));
  if (!mag.length) {
    for (const el of [magHost, phaseHost]) el.append(h('p', { class: 'missing', text: 'No model was selected on any axis.' }));
    return out;
  }
  const common = { theme, yLog: false, height: 280, xLabel: '\u03c9 (rad/s)', xName: '\u03c9', formatX: (v) => `${formatSci(v, 4)} rad/s` };
  out.push(new XYChart(magHost, { ...common, traces: mag, yLabel: '20 log\u2081\u2080|G| (dB)', formatY: (v) => `${formatSci(v, 4)} dB`,
    describe: 'Log-frequency chart of the magnitude in decibels of each axis\u2019 selected model transfer function.' }));
  out.push(new XYChart(phaseHost, { ...common, traces: phase, yLabel: 'Phase (\u00b0)', formatY: (v) => `${formatSci(v, 4)}\u00b0`,
    describe: 'Log-frequency chart of the phase in degrees of each axis\u2019 selected model transfer function.' }));
  return out;
}

/** A TimeChart whose note says what was drawn (the worker decimated the series already). */
class NotedTimeChart extends TimeChart {
  updateNote() {
    if (this.note) this.note.textContent = this.opts.noteText || '';
  }
}
