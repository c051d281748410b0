// The "Spectra" view: power spectral densities (Welch / Bartlett, with χ² confidence bands and the
// log-binned curve), Allan deviations and autocorrelations of the north/east/up position and
// velocity errors of the analysed log. Everything is computed in the worker (on its own copy of the
// series, placed on the regular time grid with gaps kept as gaps); this module only asks and draws.
//
// Density conventions (../shared/paper/NOTES.md): the core's S(ω) is two-sided per rad/s (m²·s for
// position), variance = (1/2π)∫S(ω)dω over −∞..∞; the one-sided density per hertz is
// P(f) = 2·S(2πf) (DC and Nyquist not doubled), variance = ∫₀^{f_N} P(f) df.

import { h, clear } from '../ui/dom.js';
import { card, emptyState, selectField } from '../ui/widgets.js';
import { formatInt, formatSci, formatSpan, outCell } from '../ui/format.js';
import { XYChart, withAlpha } from '../charts/xy-chart.js';
import { f64, countFinite } from '../charts/series.js';
import { chartTheme } from '../ui/theme.js';
import { Computing } from '../ui/compute.js';

export const AXES = [
  { key: 'north_m', group: 'north', label: 'North', kind: 'position' },
  { key: 'east_m', group: 'east', label: 'East', kind: 'position' },
  { key: 'up_m', group: 'up', label: 'Up', kind: 'position' },
  { key: 'vel_north_mps', group: 'north', label: 'North', kind: 'velocity' },
  { key: 'vel_east_mps', group: 'east', label: 'East', kind: 'velocity' },
  { key: 'vel_up_mps', group: 'up', label: 'Up', kind: 'velocity' },
];

const KINDS = {
  position: { title: 'Position error', unit: 'm', sq: 'm\u00b2', sqTwo: 'm\u00b2\u00b7s per rad/s', sqOne: 'm\u00b2/Hz' },
  velocity: { title: 'Velocity error', unit: 'm/s', sq: '(m/s)\u00b2', sqTwo: '(m/s)\u00b2\u00b7s per rad/s', sqOne: '(m/s)\u00b2/Hz' },
};

const GROUPS = [['north', 'North'], ['east', 'East'], ['up', 'Up']];
const MIN_SAMPLES = 16;
const TWO_PI = 2 * Math.PI;

/** The density label for a kind and a convention: "S(ω), two-sided, m²·s per rad/s". */
export function densityLabel(kind, oneSided) {
  const k = KINDS[kind];
  return oneSided ? `P(f), one-sided, ${k.sqOne}` : `S(\u03c9), two-sided, ${k.sqTwo}`;
}

/** The PSD in the chosen convention: { x, y, lo, hi, bins: { x, y, lo, hi } } (DC included in x[0]). */
export function inConvention(p, oneSided) {
  const omega = f64(p.omega_rad_s), S = f64(p.psd), lo = f64(p.ci_low), hi = f64(p.ci_high);
  const b = p.bins || {};
  const bx = f64(b.omega_rad_s) || new Float64Array(0), by = f64(b.psd) || new Float64Array(0);
  const blo = f64(b.ci_low), bhi = f64(b.ci_high);
  if (!oneSided) return { x: omega, y: S, lo, hi, bins: { x: bx, y: by, lo: blo, hi: bhi } };
  const P = f64(p.psd_one_sided_per_hz);
  const fx = p.freq_hz ? f64(p.freq_hz) : omega.map((w) => w / TWO_PI);
  // The bounds scale like the density: by P/S per frequency (2 inside, 1 at DC and Nyquist).
  const k = S.map((s, i) => (s > 0 && Number.isFinite(P[i]) ? P[i] / s : 2));
  const scale = (a, f) => (a ? a.map((v, i) => v * f(i)) : null);
  return {
    x: fx, y: P, lo: scale(lo, (i) => k[i]), hi: scale(hi, (i) => k[i]),
    // Bins exclude DC; the Nyquist term is one of many in the last bin: factor 2.
    bins: { x: bx.map((w) => w / TWO_PI), y: scale(by, () => 2), lo: scale(blo, () => 2), hi: scale(bhi, () => 2) },
  };
}

/** ∫ of the PSD over frequency = Σ P(f_k)·Δf (equal to (1/2π)∫S dω over the two-sided axis). */
export function psdIntegral(p) {
  const P = f64(p.psd_one_sided_per_hz);
  const f = p.freq_hz ? f64(p.freq_hz) : f64(p.omega_rad_s).map((w) => w / TWO_PI);
  if (!P || P.length < 2) return NaN;
  const df = f[1] - f[0];
  let s = 0;
  for (let i = 0; i < P.length; i++) if (Number.isFinite(P[i])) s += P[i];
  return s * df;
}

export function createSpectraView(panel, ctx) {
  const { engine } = ctx;
  const job = new Computing(panel, { run: request, settle: showOutcome });
  let result = null;
  let data = {}; // psd | allan | acf → { log_id, dt_s, results }
  let errors = {};
  let charts = { psd: [], allan: [], acf: [] };
  let hosts = null;
  let els = null;
  let axes = []; // AXES entries with data
  let nGrid = 0;

  function destroyCharts(part) {
    for (const p of part ? [part] : Object.keys(charts)) {
      charts[p].forEach((c) => c.destroy());
      charts[p] = [];
    }
  }

  // ------------------------------------------------------------------ layout

  function render() {
    destroyCharts();
    clear(panel);
    job.reset();
    data = {}; errors = {}; hosts = null; els = null;
    if (!result) {
      panel.append(emptyState('No log yet', 'Spectra, Allan deviations and autocorrelations of the north, east and up errors appear here for a log you choose or drop above, or for the synthetic sample.', ctx.loadSample));
      return;
    }
    const { summary, series } = result;
    axes = AXES.filter((a) => countFinite(series?.[a.key]) >= MIN_SAMPLES);
    const dt = summary.interval_s;
    if (!axes.length || !(dt > 0)) {
      panel.append(emptyState('Nothing to analyse', !(dt > 0) ? 'This log has no regular sampling interval, so it has no spectrum.' : `This log has fewer than ${MIN_SAMPLES} fixed epochs with errors on any axis.`));
      job.idle();
      return;
    }
    nGrid = summary.duration_s > 0 ? Math.round(summary.duration_s / dt) + 1 : summary.fixed_epochs;

    const lengths = [['auto', 'auto (\u2265 8 segments)']];
    for (let n = 64; n <= nGrid; n *= 2) lengths.push([n, `${formatInt(n)} (${formatSpan(n * dt)})`]);

    els = {
      form: h('form', { class: 'spectra-controls', attrs: { 'aria-label': 'Spectrum options', novalidate: true } }),
      status: h('p', { class: 'spectra-status', attrs: { 'aria-live': 'polite' } }),
    };
    const segCount = h('div', { class: 'field', hidden: true },
      h('label', { attrs: { for: 'sp-count' }, text: 'Number of segments n_d' }),
      h('input', { id: 'sp-count', name: 'sp-count', type: 'number', min: '1', step: '1', value: '8', attrs: { inputmode: 'numeric' } }));
    const segLength = selectField('sp-nperseg', 'Segment length (samples)', lengths, 'auto');
    els.form.append(
      selectField('sp-window', 'Window', [['hann', 'Hann'], ['rect', 'Rectangular (the paper\u2019s)']], 'hann'),
      selectField('sp-segmode', 'Segments by', [['length', 'length'], ['count', 'number']], 'length'),
      segLength, segCount,
      selectField('sp-overlap', 'Overlap', [[0, '0 %'], [0.25, '25 %'], [0.5, '50 %'], [0.75, '75 %']], 0.5),
      selectField('sp-detrend', 'Detrend (per segment)', [['mean', 'mean'], ['linear', 'linear']], 'mean'),
      selectField('sp-confidence', 'Confidence band', [[0.9, '90 %'], [0.95, '95 %'], [0.99, '99 %']], 0.95),
      selectField('sp-density', 'Density', [['two', 'S(\u03c9) two-sided, rad/s'], ['one', 'P(f) one-sided, Hz']], 'two'),
      h('fieldset', { class: 'axis-toggles' },
        h('legend', { text: 'Axes' }),
        GROUPS.map(([g, label]) => h('label', { class: `axis-toggle axis-${g}` },
          h('input', { type: 'checkbox', name: `sp-show-${g}`, checked: true, dataset: { group: g } }),
          h('span', { class: `key key-${g}` }), label))),
    );
    els.segLength = segLength; els.segCount = segCount;
    els.form.addEventListener('submit', (e) => { e.preventDefault(); onControls('psd'); });
    els.form.addEventListener('change', (e) => {
      const name = e.target.name || '';
      if (name.startsWith('sp-show-')) { for (const p of Object.keys(charts)) charts[p].forEach((c) => c.setGroupVisible(e.target.dataset.group, e.target.checked)); return; }
      if (name === 'sp-density') { buildPsd(); return; }
      if (name === 'sp-segmode') {
        const byCount = e.target.value === 'count';
        segLength.hidden = byCount; segCount.hidden = !byCount;
      }
      if (name === 'sp-maxlag') { onControls('acf'); return; }
      onControls('psd');
    });
    els.form.addEventListener('input', (e) => { if (e.target.name === 'sp-count') onControls('psd'); });

    hosts = {
      stats: h('div', { class: 'spectra-stats' }),
      psd: h('div', { class: 'chart-stack psd-charts' }),
      allan: h('div', { class: 'chart-stack' }),
      acf: h('div', { class: 'chart-stack' }),
    };
    const maxLag = selectField('sp-maxlag', 'Largest lag', [['auto', 'auto'], [600, '10 min'], [3600, '1 h'], [10800, '3 h'], [43200, '12 h']], 'auto');

    panel.append(
      h('div', { class: 'result-head' },
        h('h2', { class: 'result-title', text: `Spectra of ${result.meta.kind === 'sample' ? 'the synthetic sample' : result.meta.name}` }),
        h('p', { class: 'result-meta', text: `${axes.map((a) => `${a.label.toLowerCase()} ${a.kind}`).join(', ')} \u00b7 sampling interval ${formatSci(dt, 4)} s \u00b7 ${formatInt(nGrid)} grid points, gaps kept as gaps (segments never straddle one; nothing is interpolated)` })),
      card('Power spectral density', 'Welch\u2019s method: the series is cut into segments (never across a gap), each detrended, windowed and transformed; their periodograms are averaged. With n_d independent segments the relative random error is \u03b5_r = 1/\u221an_d.',
        els.form, els.status, hosts.stats, hosts.psd),
      card('Allan deviation', 'Overlapping Allan deviation \u03c3_A(\u03c4) at octave-spaced \u03c4, each series taken as rate data, with its confidence interval. White noise falls as \u03c4^\u2212\u00bd; a Gauss\u2013Markov error rises, peaks near its time constant, then falls.', hosts.allan),
      card('Autocorrelation', 'Sample autocorrelation against lag. The band is \u00b11.96/\u221an: a white series stays inside it at 95 % of lags. A first-order Gauss\u2013Markov error decays as e^\u2212\u03b2\u03c4.',
        h('div', { class: 'spectra-controls compact' }, maxLag), hosts.acf),
    );
    maxLag.querySelector('select').addEventListener('change', () => onControls('acf'));
    job.reset(['psd', 'allan', 'acf']);
  }

  // ------------------------------------------------------------------ controls and computing

  const value = (id) => panel.querySelector(`#${id}`)?.value;
  const oneSided = () => value('sp-density') === 'one';
  const shownGroups = () => new Set(GROUPS.map(([g]) => g).filter((g) => panel.querySelector(`input[name="sp-show-${g}"]`)?.checked !== false));

  function psdOptions() {
    const o = {
      window: value('sp-window'), overlap: Number(value('sp-overlap')),
      detrend: value('sp-detrend'), confidence: Number(value('sp-confidence')),
    };
    if (value('sp-segmode') === 'count') {
      const n = Math.floor(Number(value('sp-count')));
      if (n >= 1) o.n_segments = n;
    } else if (value('sp-nperseg') !== 'auto') {
      o.nperseg = Number(value('sp-nperseg'));
    }
    return o;
  }

  function optionsFor(part) {
    if (part === 'psd') return psdOptions();
    if (part === 'acf') { const m = value('sp-maxlag'); return m && m !== 'auto' ? { max_lag_s: Number(m) } : {}; }
    return {};
  }

  const onControls = (part) => job.changed(part);

  /** Ask the worker for the parts (psd, allan, acf) of the current log. */
  function request(parts) {
    els.status.textContent = 'Computing in the background worker\u2026';
    for (const part of parts) {
      const ask = engine.request(part, { log_id: result.meta.log_id, axes: axes.map((a) => a.key), options: optionsFor(part) }, { channel: `spectra-${part}` });
      job.track(ask,
        (r) => { data[part] = r; delete errors[part]; draw(part); },
        (message) => { errors[part] = message; draw(part); });
    }
  }

  function showOutcome() {
    if (!els) return;
    const bad = Object.entries(errors);
    const reordered = Object.values(data).some((d) => d?.reordered);
    els.status.textContent = bad.length ? `Could not compute: ${bad.map(([p, m]) => `${p}: ${m}`).join('; ')}`
      : reordered ? 'Time went backwards in this log: its epochs are taken in time order, on a grid from the earliest one.' : '';
    els.status.classList.toggle('field-error', bad.length > 0);
  }

  // ------------------------------------------------------------------ drawing

  function draw(part) {
    if (part === 'psd') buildPsd();
    else if (part === 'allan') buildAllan();
    else buildAcf();
  }

  const kindsPresent = () => Object.keys(KINDS).filter((k) => axes.some((a) => a.kind === k));
  const errorBox = (part, host) => {
    if (!errors[part]) return false;
    host.append(h('p', { class: 'missing field-error', text: `Could not compute: ${errors[part]}` }));
    return true;
  };

  function applyVisibility(chartList) {
    const shown = shownGroups();
    for (const c of chartList) for (const [g] of GROUPS) if (!shown.has(g)) c.setGroupVisible(g, false);
  }

  function buildPsd() {
    if (!hosts) return;
    destroyCharts('psd');
    clear(hosts.psd); clear(hosts.stats);
    if (errorBox('psd', hosts.psd) || !data.psd) return;
    const theme = chartTheme();
    const one = oneSided();
    const res = data.psd.results || {};
    renderStats(res, one);
    for (const kind of kindsPresent()) {
      const traces = [];
      for (const a of axes.filter((x) => x.kind === kind)) {
        const p = res[a.key];
        if (!p || p.empty || p.error) continue;
        const c = inConvention(p, one);
        const color = theme[a.group];
        traces.push({ label: a.label, group: a.group, color, x: c.x, y: c.y, lo: c.lo, hi: c.hi, style: 'thin', bandColor: withAlpha(color, 0.13) });
        if (c.bins.x.length) traces.push({ label: `${a.label} binned`, group: a.group, color, x: c.bins.x, y: c.bins.y, style: 'bold' });
      }
      const label = densityLabel(kind, one);
      const host = h('div', { class: 'chart-host' });
      hosts.psd.append(h('div', { class: 'chart-block' },
        h('h3', { class: 'chart-title' }, `${KINDS[kind].title}: `,
          h('span', { class: 'density-label', dataset: { out: `psd.${kind}.density`, value: one ? 'one_sided_per_hz' : 'two_sided_per_rad_s' }, text: label })),
        host));
      if (!traces.length) { host.append(h('p', { class: 'missing', text: 'No spectrum for this quantity.' })); continue; }
      charts.psd.push(new XYChart(host, {
        theme, traces,
        xLabel: one ? 'f (Hz)' : '\u03c9 (rad/s)', xName: one ? 'f' : '\u03c9',
        yLabel: one ? `P(f), one-sided (${KINDS[kind].sqOne})` : `S(\u03c9), two-sided (${KINDS[kind].sqTwo})`,
        formatX: (v) => `${formatSci(v, 4)} ${one ? 'Hz' : 'rad/s'}`,
        formatY: (v) => formatSci(v, 3),
        describe: `Log-log chart of the ${KINDS[kind].title.toLowerCase()} power spectral density, ${label}, of ${traces.filter((t) => t.style === 'thin').map((t) => t.label.toLowerCase()).join(', ')}, with the confidence band shaded and the log-binned curve in bold. The numbers are in the table above.`,
        note: `Thin line: the averaged periodogram, shaded: its ${Math.round(100 * (Number(value('sp-confidence')) || 0.95))} % confidence band; bold: the log-binned mean (bias of averaging χ² variables accounted for by the core). DC is not shown on the log axis.`,
      }));
    }
    applyVisibility(charts.psd);
  }

  const withHint = (cell, text) => { if (text) cell.append(h('span', { class: 'hint', text })); return cell; };

  function renderStats(res, one) {
    const rows = [];
    const unitX = one ? 'Hz' : 'rad/s';
    for (const a of axes) {
      const p = res[a.key];
      const base = `psd.${a.key}`;
      const th = h('th', { scope: 'row' }, h('span', { class: `key key-${a.group}` }), ` ${a.label} ${a.kind}`);
      if (!p || p.empty || p.error) {
        rows.push(h('tr', {}, th, h('td', { class: 'missing', attrs: { colspan: '9' }, text: p?.error ? `Not computed: ${p.error}` : 'Too few samples.' })));
        continue;
      }
      const c = inConvention(p, one);
      const sq = KINDS[a.kind].sq;
      const integral = psdIntegral(p);
      const segS = p.nperseg * p.dt_s; // the axis' own grid interval
      rows.push(h('tr', {}, th,
        outCell(`${base}.n_segments`, p.n_segments, formatInt(p.n_segments)),
        outCell(`${base}.nperseg`, p.nperseg, `${formatInt(p.nperseg)} (${formatSpan(segS)})`),
        outCell(`${base}.noverlap`, p.noverlap, formatInt(p.noverlap), { className: 'muted-num' }),
        withHint(outCell(`${base}.n_samples_used`, p.n_samples_used, formatInt(p.n_samples_used)), p.n_samples_unused ? `${formatInt(p.n_samples_unused)} unused` : null),
        withHint(outCell(`${base}.n_runs`, p.n_runs, formatInt(p.n_runs)), p.n_runs_used != null && p.n_runs_used !== p.n_runs ? `${formatInt(p.n_runs_used)} used` : null),
        outCell(`${base}.dof`, p.dof, formatSci(p.dof, 4)),
        outCell(`${base}.eps_r`, p.eps_r, formatSci(p.eps_r, 3)),
        outCell(`${base}.integral`, integral, `${formatSci(integral, 4)} ${sq}`),
        outCell(`${base}.variance`, p.variance, `${formatSci(p.variance, 4)} ${sq}`, { className: 'muted-num' }),
        outCell(`${base}.first_x`, c.x?.[1], `${formatSci(c.x?.[1], 4)} ${unitX}`, { className: 'muted-num' }),
        outCell(`${base}.first_density`, c.y?.[1], formatSci(c.y?.[1], 4)),
      ));
    }
    const col = (text, title) => h('th', { scope: 'col', class: 'num', text, title });
    hosts.stats.append(h('div', { class: 'table-scroll' }, h('table', { class: 'data spectra-table' },
      h('caption', { text: `Segments and checks (${one ? 'P(f) one-sided per Hz' : 'S(\u03c9) two-sided per rad/s'})` }),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col', text: 'Series' }),
        col('n_d', 'Number of averaged segments'),
        col('Segment', 'Samples per segment (and its length in time)'),
        col('Overlap', 'Samples shared by neighbouring segments'),
        col('Samples used', 'Samples inside segments; samples of runs too short for a segment, or left at a run\u2019s end, are unused'),
        col('Runs', 'Contiguous pieces between gaps'),
        col('dof', 'Equivalent degrees of freedom of the average (window and overlap)'),
        col('\u03b5_r', 'Relative random error 1/\u221an_d'),
        col('\u222b PSD', 'The density integrated over frequency: (1/2\u03c0)\u222bS(\u03c9)d\u03c9 = \u222bP(f)df. Parseval: equals the mean square of the windowed, detrended segments'),
        col('Variance', 'Variance reported by the core'),
        col(one ? 'f\u2081' : '\u03c9\u2081', 'Lowest non-zero frequency (the resolution)'),
        col(one ? 'P(f\u2081)' : 'S(\u03c9\u2081)', 'Density at the lowest non-zero frequency (for a GM1 error about 2\u03c3\u00b2/\u03b2 two-sided)'))),
      h('tbody', {}, rows))));
  }

  function buildAllan() {
    if (!hosts) return;
    destroyCharts('allan');
    clear(hosts.allan);
    if (errorBox('allan', hosts.allan) || !data.allan) return;
    const theme = chartTheme();
    const res = data.allan.results || {};
    const grid = h('div', { class: 'cards-2 even inner' });
    hosts.allan.append(grid);
    for (const kind of kindsPresent()) {
      const traces = [];
      for (const a of axes.filter((x) => x.kind === kind)) {
        const r = res[a.key];
        if (!r || r.empty || r.error) continue;
        traces.push({ label: a.label, group: a.group, color: theme[a.group], x: f64(r.tau_s), y: f64(r.adev), lo: f64(r.ci_low), hi: f64(r.ci_high), style: 'points', bandColor: withAlpha(theme[a.group], 0.16) });
      }
      const host = h('div', { class: 'chart-host' });
      grid.append(h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title', text: `${KINDS[kind].title}: \u03c3_A(\u03c4), ${KINDS[kind].unit}` }), host));
      if (!traces.length) { host.append(h('p', { class: 'missing', text: 'No Allan deviation for this quantity.' })); continue; }
      charts.allan.push(new XYChart(host, {
        theme, traces, xLabel: '\u03c4 (s)', xName: '\u03c4', yLabel: `\u03c3_A (${KINDS[kind].unit})`,
        formatX: (v) => `${formatSci(v, 4)} s`, formatY: (v) => formatSci(v, 3), height: 300,
        describe: `Log-log chart of the Allan deviation of the ${KINDS[kind].title.toLowerCase()} against averaging time, with confidence intervals shaded.`,
      }));
    }
    applyVisibility(charts.allan);
  }

  function buildAcf() {
    if (!hosts) return;
    destroyCharts('acf');
    clear(hosts.acf);
    if (errorBox('acf', hosts.acf) || !data.acf) return;
    const theme = chartTheme();
    const res = data.acf.results || {};
    const grid = h('div', { class: 'cards-2 even inner' });
    hosts.acf.append(grid);
    for (const kind of kindsPresent()) {
      const traces = [];
      let band = null;
      for (const a of axes.filter((x) => x.kind === kind)) {
        const r = res[a.key];
        if (!r || r.empty || r.error) continue;
        const x = f64(r.lag_s);
        const b = Number(r.band95);
        band = b;
        traces.push({
          label: a.label, group: a.group, color: theme[a.group], x, y: f64(r.acf), style: 'line',
          lo: x.map(() => -b), hi: x.map(() => b), bandColor: withAlpha(theme.muted, 0.12),
        });
      }
      const host = h('div', { class: 'chart-host' });
      grid.append(h('div', { class: 'chart-block' },
        h('h3', { class: 'chart-title', text: `${KINDS[kind].title}: autocorrelation` }), host));
      if (!traces.length) { host.append(h('p', { class: 'missing', text: 'No autocorrelation for this quantity.' })); continue; }
      charts.acf.push(new XYChart(host, {
        theme, traces, xLog: false, yLog: false, xLabel: 'Lag (s)', xName: 'lag', yLabel: 'Autocorrelation',
        formatX: (v) => `${formatSci(v, 4)} s`, formatY: (v) => formatSci(v, 3), height: 280, bandLabel: 'shaded: \u00b11.96/\u221an',
        describe: `Chart of the autocorrelation of the ${KINDS[kind].title.toLowerCase()} against lag, with the \u00b11.96/\u221an band shaded.`,
        note: band != null ? `Band \u00b1${formatSci(band, 3)} (1.96/\u221an).` : undefined,
      }));
    }
    applyVisibility(charts.acf);
  }

  function rebuildAll() {
    if (data.psd || errors.psd) buildPsd();
    if (data.allan || errors.allan) buildAllan();
    if (data.acf || errors.acf) buildAcf();
  }

  render();

  return {
    update(r) { result = r; render(); },
    clear() { result = null; render(); },
    refresh() { if (job.shown) rebuildAll(); },
    visible: (on) => job.visible(on),
  };
}
