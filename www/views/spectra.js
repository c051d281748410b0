// The "Spectra" view: power spectral densities (Welch / Bartlett, with χ² confidence bands and the
// log-binned curve), Allan deviations and autocorrelations of the north/east/up position and
// velocity errors of the analysed log. Everything is computed in the worker (on its own copy of the
// series, placed on the regular time grid with gaps kept as gaps); this module only asks and draws.
// The PSD's conventions (S(ω) two-sided per rad/s, P(f) one-sided per Hz) and its table: spectra/psd.js.

import { h, clear } from '../ui/dom.js';
import { card, colHead, dataTable, emptyState, numberField, selectField, warningItem } from '../ui/widgets.js';
import { formatInt, formatSci, outCell } from '../ui/format.js';
import { XYChart, withAlpha } from '../charts/xy-chart.js';
import { f64, countFinite } from '../charts/series.js';
import { KINDS, bridgeGapsInput, densityLabel, gridsText, inConvention, psdTable, segmentLengths } from './spectra/psd.js';
import { chartTheme } from '../ui/theme.js';
import { againstTruth } from '../ui/truth.js';
import { Computing } from '../ui/compute.js';
import { exportBar, fileStem, csvText, downloadCsvText, downloadJsonDoc, downloadChartPngs } from '../ui/export.js';

export const AXES = [
  { key: 'north_m', group: 'north', label: 'North', kind: 'position' },
  { key: 'east_m', group: 'east', label: 'East', kind: 'position' },
  { key: 'up_m', group: 'up', label: 'Up', kind: 'position' },
  { key: 'vel_north_mps', group: 'north', label: 'North', kind: 'velocity' },
  { key: 'vel_east_mps', group: 'east', label: 'East', kind: 'velocity' },
  { key: 'vel_up_mps', group: 'up', label: 'Up', kind: 'velocity' },
];

const GROUPS = [['north', 'North'], ['east', 'East'], ['up', 'Up']];
const MIN_SAMPLES = 16;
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
    const lengths = segmentLengths(result.meta.grids, axes.map((a) => a.key), 64, 'auto (a power of two giving \u2265 8 segments per series)');

    els = {
      form: h('form', { class: 'spectra-controls', attrs: { 'aria-label': 'Spectrum options', novalidate: true } }),
      status: h('p', { class: 'spectra-status', attrs: { 'aria-live': 'polite' } }),
      formError: h('p', { class: 'field-error', attrs: { 'aria-live': 'polite' } }),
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
      numberField('sp-bridge', 'Bridge gaps up to (s)', null, { min: '0', placeholder: 'off (gaps kept)',
        help: 'Fill gaps of at most this many seconds by linear interpolation, at most 1 % of a segment; reported' }),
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
    els.form.addEventListener('input', (e) => { if (e.target.name === 'sp-count' || e.target.name === 'sp-bridge') onControls('psd'); });

    hosts = {
      stats: h('div', { class: 'spectra-stats' }),
      psd: h('div', { class: 'chart-stack psd-charts' }),
      allan: h('div', { class: 'chart-stack' }),
      acf: h('div', { class: 'chart-stack' }),
    };
    const maxLag = selectField('sp-maxlag', 'Largest lag', [['auto', 'auto'], [600, '10 min'], [3600, '1 h'], [10800, '3 h'], [43200, '12 h']], 'auto');

    const pool = result.ensemble;
    els.exports = exportBar({ label: 'Export the spectra', csv: exportCsv, json: exportJson, png: () => downloadChartPngs(fileStem(result.meta, 'spectra'), panel) });
    panel.append(
      h('div', { class: 'result-head' },
        els.exports,
        h('h2', { class: 'result-title', dataset: { out: 'ensemble.logs', value: pool ? String(pool.files.length) : '' }, text: `Spectra of ${pool ? `an ensemble of ${pool.files.length} logs` : result.meta.kind === 'sample' ? 'the synthetic sample' : result.meta.name}${pool ? '' : againstTruth(result.summary)}` }),
        h('p', { class: 'result-meta', text: `${pool ? `${pool.files.map((f) => f.name).join(', ')}: every log\u2019s segments (runs between gaps, lags) in one estimate, never straddling two logs, so that the segments, degrees of freedom and bands count all of them` : gridsText(result.meta.grids, axes.map((a) => [a.key, `${a.label.toLowerCase()} ${a.kind}`]))}, gaps kept as gaps (segments never straddle one; nothing is interpolated unless you bridge short gaps, and then the table counts every sample filled)` })),
      card('Power spectral density', 'Welch\u2019s method: the series is cut into segments (never across a gap), each detrended, windowed and transformed; their periodograms are averaged. With n_d independent segments the relative random error is \u03b5_r = 1/\u221an_d.',
        els.form, els.formError, els.status, hosts.stats, hosts.psd),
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

  /** The PSD options of the form: { ok, options } or { ok: false, field, error }. */
  function psdOptions() {
    const o = {
      window: value('sp-window'), overlap: Number(value('sp-overlap')),
      detrend: value('sp-detrend'), confidence: Number(value('sp-confidence')),
    };
    if (value('sp-segmode') === 'count') {
      // Refused where typed, as the other fields: never silently another number of segments.
      const field = panel.querySelector('#sp-count');
      const text = field?.value.trim() ?? '';
      const n = Number(text);
      field?.removeAttribute('aria-invalid');
      if (text !== '') {
        if (!(Number.isInteger(n) && n >= 1)) return { ok: false, field, error: `The number of segments must be a whole number of at least 1, not ${text}.` };
        o.n_segments = n;
      }
    } else if (value('sp-nperseg') !== 'auto') {
      o.nperseg = Number(value('sp-nperseg'));
    }
    const field = panel.querySelector('#sp-bridge');
    const bridge = bridgeGapsInput(field);
    if (!bridge.ok) return { ...bridge, field };
    if (bridge.value !== undefined) o.bridge_gaps_s = bridge.value;
    return { ok: true, options: o };
  }

  function optionsFor(part) {
    if (part === 'psd') return psdOptions();
    if (part === 'acf') { const m = value('sp-maxlag'); return { ok: true, options: m && m !== 'auto' ? { max_lag_s: Number(m) } : {} }; }
    return { ok: true, options: {} };
  }

  const onControls = (part) => job.changed(part);

  // ------------------------------------------------------------------ export

  /** Rows of `part`'s results, one per array index, the series' key first; `cols` [name, field]. */
  function rowsOf(part, cols) {
    const rows = [];
    for (const [key, r] of Object.entries(data[part]?.results || {})) {
      if (!r || r.error || r.empty) continue;
      const arrays = cols.map(([, get]) => get(r));
      const n = arrays[0]?.length ?? 0;
      for (let i = 0; i < n; i++) rows.push([key, ...arrays.map((a) => a?.[i])]);
    }
    return rows;
  }
  /** Three files: the PSD (both conventions, with its band), the Allan deviation and the autocorrelation. */
  function exportCsv() {
    const stem = fileStem(result.meta, 'spectra');
    downloadCsvText(`${stem}-psd`, csvText(['series', 'omega_rad_s', 'freq_hz', 'S_two_sided_per_rad_s', 'S_ci_low', 'S_ci_high', 'P_one_sided_per_hz'],
      rowsOf('psd', [['omega', (r) => r.omega_rad_s], ['f', (r) => r.freq_hz], ['s', (r) => r.psd], ['lo', (r) => r.ci_low], ['hi', (r) => r.ci_high], ['p', (r) => r.psd_one_sided_per_hz]])));
    downloadCsvText(`${stem}-allan`, csvText(['series', 'tau_s', 'adev', 'ci_low', 'ci_high', 'n', 'edf'],
      rowsOf('allan', [['tau', (r) => r.tau_s], ['adev', (r) => r.adev], ['lo', (r) => r.ci_low], ['hi', (r) => r.ci_high], ['n', (r) => r.n], ['edf', (r) => r.edf]])));
    downloadCsvText(`${stem}-acf`, csvText(['series', 'lag_s', 'acf'], rowsOf('acf', [['lag', (r) => r.lag_s], ['acf', (r) => r.acf]])));
  }
  /** Everything the core returned for each part and series (the conventions, segments, bands). */
  function exportJson() {
    const stem = fileStem(result.meta, 'spectra');
    downloadJsonDoc(stem, { source: result.meta.kind === 'sample' ? 'sample' : result.meta.name, core_version: result.meta.version, ...Object.fromEntries(Object.entries(data).map(([part, v]) => [part, v.results])) });
  }

  /** Ask the worker for the parts (psd, allan, acf) of the current log. */
  function request(parts) {
    const asked = [...parts].map((part) => [part, optionsFor(part)]);
    const refused = asked.find(([, r]) => !r.ok)?.[1];
    if (refused) refused.field.setAttribute('aria-invalid', 'true');
    else panel.querySelector('#sp-bridge')?.removeAttribute('aria-invalid');
    els.formError.textContent = refused ? refused.error : '';
    if (asked.some(([, r]) => r.ok)) els.status.textContent = 'Computing in the background worker\u2026';
    for (const [part, { ok, options }] of asked) {
      if (!ok) continue;
      // Several logs of one rate (issue 13, app.js): the core pools them.
      const of = result.ensemble ? { files: result.ensemble.files, read: result.ensemble.options } : { log_id: result.meta.log_id };
      const ask = engine.request(part, { ...of, axes: axes.map((a) => a.key), options }, { channel: `spectra-${part}` });
      job.track(ask,
        (r) => { data[part] = r; delete errors[part]; draw(part); els.exports.enable(true); },
        (message) => { errors[part] = message; draw(part); });
    }
    return !refused; // false: the settled state is 'error'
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
    hosts.stats.append(psdTable(axes, res, one));
    const bridgedNotes = axes.filter((a) => res[a.key]?.bridged?.note);
    if (bridgedNotes.length) {
      hosts.stats.append(h('ul', { class: 'tv-notes' }, bridgedNotes.map((a) => warningItem(res[a.key].bridged.note,
        { className: 'field-help', prefix: `${a.label} ${a.kind}`, out: `psd.${a.key}.bridged_note` }))));
    }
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
        h('h3', { class: 'chart-title' }, `${KINDS[kind].title}${againstTruth(result.summary)}: `,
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
        note: `Thin line: the averaged periodogram, shaded: its ${Math.round(100 * (Number(value('sp-confidence')) || 0.95))} % confidence band; bold: the log-binned mean (bias of averaging χ² variables accounted for by the core). DC is not shown on the log axis.${bridgedAbove(kind, one)}`,
      }));
    }
    applyVisibility(charts.psd);
  }

  /** The chart note's sentence on bridged gaps of `kind`'s axes: where their bins are biased low. */
  function bridgedAbove(kind, one) {
    const res = data.psd?.results || {};
    const b = axes.filter((a) => a.kind === kind).map((a) => res[a.key]?.bridged).filter((x) => x?.gaps);
    if (!b.length) return '';
    const w = Math.min(...b.map((x) => x.biased_above_rad_s));
    return ` Gaps bridged by linear interpolation: above ${formatSci(one ? w / (2 * Math.PI) : w, 3)} ${one ? 'Hz' : 'rad/s'} the bins are biased low by about the bridged share of the segments (at most 1 %; see the notes above).`;
  }

  /** The Allan deviation or autocorrelation charts (`part`): one per kind (position, velocity), a trace per axis. */
  function buildPerKind(part, { title, missing, trace, options, numbers }) {
    if (!hosts) return;
    destroyCharts(part);
    clear(hosts[part]);
    if (errorBox(part, hosts[part]) || !data[part]) return;
    const theme = chartTheme();
    const res = data[part].results || {};
    const grid = h('div', { class: 'cards-2 even inner' });
    hosts[part].append(grid);
    for (const kind of kindsPresent()) {
      const found = axes.filter((a) => a.kind === kind).map((a) => [a, res[a.key]]).filter(([, r]) => r && !r.empty && !r.error);
      const host = h('div', { class: 'chart-host' });
      grid.append(h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title', text: title(KINDS[kind]) }), host));
      if (!found.length) { host.append(h('p', { class: 'missing', text: missing })); continue; }
      charts[part].push(new XYChart(host, {
        theme, traces: found.map(([a, r]) => trace(a, r, theme)), formatY: (v) => formatSci(v, 3), ...options(KINDS[kind], found),
      }));
      host.after(numbersTable(part, KINDS[kind], found, numbers));
    }
    applyVisibility(charts[part]);
  }

  /** The numbers behind a chart, per series: `numbers.columns` [[heading, title]], `numbers.cells(r, base, unit)`. */
  function numbersTable(part, kind, found, numbers) {
    return dataTable({
      className: 'spectra-table', first: 'Series', cols: numbers.columns.map(([text, title]) => colHead(text, title)),
      rows: found.map(([a, r]) => h('tr', {},
        h('th', { scope: 'row' }, h('span', { class: `key key-${a.group}` }), ` ${a.label}`),
        numbers.cells(r, `${part}.${a.key}`, kind.unit))),
    });
  }

  const intervalCell = (r, base) => outCell(`${base}.dt_s`, r.dt_s, `${formatSci(r.dt_s, 4)} s`);
  const last = (v) => (v?.length ? v[v.length - 1] : null);

  const buildAllan = () => buildPerKind('allan', {
    title: (k) => `${k.title}${againstTruth(result.summary)}: \u03c3_A(\u03c4), ${k.unit}`,
    missing: 'No Allan deviation for this quantity.',
    trace: (a, r, theme) => ({
      label: a.label, group: a.group, color: theme[a.group], x: f64(r.tau_s), y: f64(r.adev), lo: f64(r.ci_low), hi: f64(r.ci_high),
      style: 'points', bandColor: withAlpha(theme[a.group], 0.16),
    }),
    options: (k) => ({
      xLabel: '\u03c4 (s)', xName: '\u03c4', yLabel: `\u03c3_A (${k.unit})`, formatX: (v) => `${formatSci(v, 4)} s`, height: 300,
      describe: `Log-log chart of the Allan deviation of the ${k.title.toLowerCase()} against averaging time, with confidence intervals shaded.`,
    }),
    numbers: {
      columns: [['\u0394t', 'The series\u2019 own sampling interval'], ['\u03c4 values', 'Averaging times computed'], ['\u03c4 max', 'Longest averaging time'],
        ['\u03c3_A(\u0394t)', 'Allan deviation at the shortest \u03c4'], ['\u03c3_A(\u03c4 max)', 'Allan deviation at the longest \u03c4']],
      cells: (r, base, unit) => [intervalCell(r, base),
        outCell(`${base}.n_tau`, r.tau_s?.length, formatInt(r.tau_s?.length)),
        outCell(`${base}.tau_last_s`, last(r.tau_s), `${formatSci(last(r.tau_s), 4)} s`),
        outCell(`${base}.adev_first`, r.adev?.[0], `${formatSci(r.adev?.[0], 4)} ${unit}`),
        outCell(`${base}.adev_last`, last(r.adev), `${formatSci(last(r.adev), 4)} ${unit}`)],
    },
  });

  const buildAcf = () => buildPerKind('acf', {
    title: (k) => `${k.title}${againstTruth(result.summary)}: autocorrelation`,
    missing: 'No autocorrelation for this quantity.',
    trace: (a, r, theme) => {
      const x = f64(r.lag_s);
      const b = Number(r.band95);
      return {
        label: a.label, group: a.group, color: theme[a.group], x, y: f64(r.acf), style: 'line',
        lo: x.map(() => -b), hi: x.map(() => b), bandColor: withAlpha(theme.muted, 0.12),
      };
    },
    options: (k, found) => ({
      xLog: false, yLog: false, xLabel: 'Lag (s)', xName: 'lag', yLabel: 'Autocorrelation',
      formatX: (v) => `${formatSci(v, 4)} s`, height: 280, bandLabel: 'shaded: \u00b11.96/\u221an',
      describe: `Chart of the autocorrelation of the ${k.title.toLowerCase()} against lag, with the \u00b11.96/\u221an band shaded.`,
      note: 'Shaded: each series\u2019 white-noise band \u00b11.96/\u221an (its value per series in the table below).',
    }),
    numbers: {
      columns: [['\u0394t', 'The series\u2019 own sampling interval (the lag step)'], ['Samples', 'Samples present (n)'], ['Lags', 'Lags computed, from 0'],
        ['\u03c1(\u0394t)', 'Autocorrelation at the first lag'], ['Band', '\u00b11.96/\u221an: the 95 % band of white noise']],
      cells: (r, base) => [intervalCell(r, base),
        outCell(`${base}.n`, r.n, formatInt(r.n)),
        outCell(`${base}.n_lags`, r.lag_s?.length, formatInt(r.lag_s?.length)),
        outCell(`${base}.acf_1`, r.acf?.[1], formatSci(r.acf?.[1], 4)),
        outCell(`${base}.band95`, r.band95, `\u00b1${formatSci(r.band95, 3)}`)],
    },
  });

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
