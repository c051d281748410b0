// The "Compare" view (issue 13): several logs of different receivers side by side, not pooled.
// Its tab appears when more than one log is loaded. Everything is the core's: compare() (the
// object of `gpsnoise compare --json`: one row per log, and for logs recorded at the same time
// their differences and correlations in the first log's frame) and each log's PSD and Allan
// deviation per position axis on its own grid, all computed in the worker (work/compare.js);
// this module only draws them: the tables, the PSDs and the Allan deviations of every log
// overlaid on one chart each (with their bands), and the exports.

import { h, clear } from '../ui/dom.js';
import { card, colHead, dataTable, emptyState, selectField } from '../ui/widgets.js';
import { DASH, formatDuration, formatHz, formatInt, formatLength, formatSci, formatSignificant, lengthUnit, outCell } from '../ui/format.js';
import { XYChart, withAlpha } from '../charts/xy-chart.js';
import { f64 } from '../charts/series.js';
import { chartTheme } from '../ui/theme.js';
import { exportBar, csvText, downloadCsvText, downloadJsonDoc, downloadChartPngs } from '../ui/export.js';

const AXES = [['north', 'North'], ['east', 'East'], ['up', 'Up']];
// One colour per log, from the theme's series colours (defined for light and dark).
const LOG_COLOURS = ['north', 'east', 'up', 'cep95', 'cep50', 'points'];
const STATES = { static: 'static', moving: 'moving', held: 'held (position repeated)', unknown: 'unknown (too few fixes)' };

/** "value ± se" of a fitted quantity, or a dash. */
const pm = (v, se, fmt) => (v == null ? DASH : `${fmt(v)} \u00b1 ${se == null || !Number.isFinite(se) ? DASH : fmt(se)}`);
/** "σ ± se unit" of a length, both in the unit σ's size calls for (mm, cm, m, km). */
const pmLength = (v, se) => {
  if (v == null) return DASH;
  const { k, unit } = lengthUnit(v);
  return `${pm(v * k, se == null ? se : se * k, (x) => formatSignificant(x, 3))} ${unit}`;
};

export function createCompareView(panel, ctx) {
  let shown = null; // { comparison, logs, names, stem }
  let charts = [];
  let axis = 'north';

  const destroyCharts = () => { charts.forEach((c) => c.destroy()); charts = []; };

  function render() {
    destroyCharts();
    clear(panel);
    if (!shown) {
      panel.append(emptyState('One log loaded', 'Choose or drop several logs at once (of different receivers, or of receivers side by side on one roof) to compare them here.', null));
      return;
    }
    if (shown.computing) {
      panel.append(h('p', { class: 'card-sub', attrs: { role: 'status' }, text: `Comparing ${shown.computing} logs in the background worker\u2026` }));
      return;
    }
    const { comparison: c } = shown;
    const first = c.logs[0]?.file;
    const exports = exportBar({ label: 'Export the comparison', csv: exportCsv, json: exportJson, png: () => downloadChartPngs(shown.stem, panel) });
    exports.enable(true);
    panel.append(card('Logs side by side', null,
      h('p', { class: 'card-sub', dataset: { out: 'compare.first_note' } },
        `${c.logs.length} logs, compared and not pooled here. The Spectra and Identification views pool the logs of one rate as an ensemble of one receiver; the Log, Planner and Filter views show the first, ${first}.`),
      exports,
      h('h3', { class: 'chart-title', text: 'Receivers' }), receiversTable(c),
      h('h3', { class: 'chart-title', text: 'Error models' }),
      h('p', { class: 'field-help', text: 'Each log\u2019s own identification, as the Identification view makes it: the PSD fit, or ML where the PSD fit is not determined.' }),
      modelsTable(c)));
    const charted = h('div', { class: 'compare-charts' });
    const pick = selectField('cmp-axis', 'Axis', AXES, axis, 'Each log on its own time grid, with the core\u2019s default spectrum options.');
    pick.querySelector('select').addEventListener('change', (e) => { axis = e.target.value; drawCharts(charted); });
    panel.append(card('Spectra and Allan deviations', 'S(\u03c9), two-sided, m\u00b2/(rad/s), and \u03c3_A(\u03c4), m, of every log; shaded: their 95 % confidence bands.', pick, charted));
    panel.append(card('Differences of simultaneous logs', `Logs recorded at the same time (common UTC epochs), in the frame of the first log\u2019s ${c.reference?.kind === 'user' ? 'given reference' : 'mean position'}: the error of one minus the other, and the correlation of their errors.`, pairsBlock(c)));
    drawCharts(charted);
  }

  function receiversTable(c) {
    const cols = [['Rate', 'sampling rate'], ['Span', 'first to last epoch'], ['Fixed epochs', 'epochs with a position fix'], ['Fix kinds', 'fixed epochs by kind'],
      ['CEP50', 'median horizontal error'], ['CEP95', '95th percentile of the horizontal error'], ['Vertical 95 %', '95th percentile of |up|'], ['Receiver state', 'what the receiver did (docs/receiver.md)']];
    return dataTable({
      className: 'compare-table', first: 'Log',
      cols: [colHead('Talkers, sentences', 'the accepted sentences, most frequent first', null), ...cols.map(([t, title]) => colHead(t, title))],
      rows: c.logs.map((r, i) => h('tr', {},
        h('th', { scope: 'row' }, swatch(i), ` ${r.file}`),
        h('td', { text: `${r.receiver.talkers.join(' ')} \u00b7 ${r.receiver.sentence_types.join(' ')}` }),
        outCell(`compare.logs.${i}.rate_hz`, r.receiver.rate_hz, formatHz(r.receiver.rate_hz)),
        outCell(`compare.logs.${i}.duration_s`, r.duration_s, formatDuration(r.duration_s)),
        outCell(`compare.logs.${i}.fixed_epochs`, r.fixed_epochs, formatInt(r.fixed_epochs)),
        h('td', { text: Object.entries(r.fix_kinds).map(([k, n]) => `${k} ${formatInt(n)}`).join(', ') || DASH }),
        outCell(`compare.logs.${i}.cep50_m`, r.cep50_m, formatLength(r.cep50_m)),
        outCell(`compare.logs.${i}.cep95_m`, r.cep95_m, formatLength(r.cep95_m)),
        outCell(`compare.logs.${i}.vertical95_m`, r.vertical95_m, formatLength(r.vertical95_m)),
        h('td', { dataset: { out: `compare.logs.${i}.state`, value: r.receiver.state }, text: STATES[r.receiver.state] || r.receiver.state }))),
    });
  }

  function modelsTable(c) {
    const rows = [];
    c.logs.forEach((r, i) => {
      for (const [key, label] of AXES) {
        const a = r.axes[key];
        const base = `compare.logs.${i}.axes.${key}`;
        if (!a) {
          rows.push(h('tr', {}, h('th', { scope: 'row', text: `${r.file} \u00b7 ${label}` }), h('td', { attrs: { colspan: '5' }, class: 'missing', text: r.errors[key] || 'not analysed' })));
          continue;
        }
        rows.push(h('tr', {},
          h('th', { scope: 'row', text: `${r.file} \u00b7 ${label}` }),
          h('td', { dataset: { out: `${base}.kind`, value: a.kind ?? '' }, text: a.kind ? `${a.kind} (${a.method})` : 'none determined', title: a.why.message }),
          outCell(`${base}.sigma_m`, a.sigma_m, pmLength(a.sigma_m, a.sigma_m_se)),
          outCell(`${base}.beta_per_s`, a.beta_per_s, pm(a.beta_per_s, a.beta_per_s_se, (v) => formatSci(v, 3))),
          outCell(`${base}.tau_e_s`, a.tau_e_s, pm(a.tau_e_s, a.tau_e_s_se, (v) => formatSci(v, 3))),
          outCell(`${base}.white_m`, a.white_m, a.white_m == null ? DASH : formatLength(a.white_m))));
      }
    });
    return dataTable({
      className: 'compare-table', first: 'Log \u00b7 axis',
      cols: [colHead('Model (method)', 'the model used and where it comes from: the PSD fit, or ML where the PSD fit is not determined', null),
        colHead('\u03c3', 'standard deviation of the correlated part \u00b1 its standard error'), colHead('\u03b2 (1/s)', 'first-order models only'),
        colHead('\u03c4_e (s)', 'correlation time: where the autocorrelation falls to 1/e'), colHead('white', 'the white floor')],
      rows,
    });
  }

  function pairsBlock(c) {
    if (!c.pairs.length) {
      return h('p', { class: 'missing', dataset: { out: 'compare.pairs', value: '0' }, text: 'No two logs were recorded at the same time (at least 10 common epochs), so there are no differences.' });
    }
    return h('div', {}, c.pairs.map((p, k) => {
      const base = `compare.pairs.${k}`;
      const [fa, fb] = [c.logs[p.a].file, c.logs[p.b].file];
      return [h('h3', { class: 'chart-title', text: `${fa} \u2212 ${fb}` }),
        h('p', { class: 'field-help', text: `${formatInt(p.common_epochs)} common epochs every ${formatSci(p.interval_s, 3)} s, ${p.start_utc} to ${p.end_utc}${p.horizontal ? `; horizontal difference 50 % ${formatLength(p.horizontal.p50_m)}, 95 % ${formatLength(p.horizontal.p95_m)}` : ''}.` }),
        dataTable({
        className: 'compare-table',
        first: 'Axis',
        cols: [colHead('Mean (m)', 'mean of the difference'), colHead('Std (m)', 'standard deviation (n \u2212 1)'), colHead('RMS (m)', 'root mean square'),
          colHead('r', 'correlation of the two errors'), colHead('95 % interval', 'Fisher\u2019s interval on the effective number of pairs'), colHead('n_eff', 'effective number of independent pairs, from the fitted correlation times')],
        rows: AXES.filter(([key]) => p.differences[key]).map(([key, label]) => {
          const d = p.differences[key], r = p.correlation[key];
          return h('tr', {},
            h('th', { scope: 'row', text: label }),
            outCell(`${base}.differences.${key}.mean_m`, d.mean_m, formatLength(d.mean_m)),
            outCell(`${base}.differences.${key}.std_m`, d.std_m, formatLength(d.std_m)),
            outCell(`${base}.differences.${key}.rms_m`, d.rms_m, formatLength(d.rms_m)),
            outCell(`${base}.correlation.${key}.r`, r?.r, r ? r.r.toFixed(3) : DASH),
            outCell(`${base}.correlation.${key}.ci_low`, r?.ci_low, r?.ci_low == null ? DASH : `[${r.ci_low.toFixed(3)}, ${r.ci_high.toFixed(3)}]`),
            outCell(`${base}.correlation.${key}.n_eff`, r?.n_eff, r?.n_eff == null ? DASH : formatInt(Math.round(r.n_eff))));
        }),
      })];
    }));
  }

  /** The log's colour key (set through the CSSOM: the CSP allows no style attribute). */
  function swatch(i) {
    const el = h('span', { class: 'key', attrs: { 'aria-hidden': 'true' } });
    el.style.backgroundColor = chartTheme()[LOG_COLOURS[i % LOG_COLOURS.length]];
    return el;
  }

  function drawCharts(host) {
    destroyCharts();
    clear(host);
    const theme = chartTheme();
    const logs = shown.logs.map((l, i) => ({ ...l, color: theme[LOG_COLOURS[i % LOG_COLOURS.length]], r: l.axes[axis] }));
    const ok = (part) => logs.filter((l) => l.r && l.r[part] && !l.r[part].error);
    const label = AXES.find(([k]) => k === axis)[1];
    const grid = h('div', { class: 'cards-2 even inner' });
    host.append(grid);
    const block = (title, key) => {
      const el = h('div', { class: 'chart-host' });
      grid.append(h('div', { class: 'chart-block', dataset: { chart: key } }, h('h3', { class: 'chart-title', text: title }), el));
      return el;
    };
    const psdHost = block(`${label}: S(\u03c9), two-sided, m\u00b2/(rad/s)`, `psd-${axis}`);
    const psdLogs = ok('psd');
    if (psdLogs.length) {
      charts.push(new XYChart(psdHost, {
        theme,
        traces: psdLogs.map((l) => ({ label: l.file, group: l.file, color: l.color, x: f64(l.r.psd.omega_rad_s), y: f64(l.r.psd.psd), lo: f64(l.r.psd.ci_low), hi: f64(l.r.psd.ci_high), style: 'thin', bandColor: withAlpha(l.color, 0.13) })),
        xLabel: '\u03c9 (rad/s)', xName: '\u03c9', yLabel: 'S(\u03c9), two-sided (m\u00b2\u00b7s)',
        formatX: (v) => `${formatSci(v, 4)} rad/s`, formatY: (v) => formatSci(v, 3),
        describe: `Log-log chart of the ${label.toLowerCase()} error's power spectral density of ${psdLogs.map((l) => l.file).join(', ')}, each with its confidence band shaded.`,
      }));
    } else psdHost.append(h('p', { class: 'missing', text: 'No spectrum of this axis in any log.' }));
    const adevHost = block(`${label}: Allan deviation \u03c3_A(\u03c4), m`, `allan-${axis}`);
    const adevLogs = ok('allan');
    if (adevLogs.length) {
      charts.push(new XYChart(adevHost, {
        theme, height: 300,
        traces: adevLogs.map((l) => ({ label: l.file, group: l.file, color: l.color, x: f64(l.r.allan.tau_s), y: f64(l.r.allan.adev), lo: f64(l.r.allan.ci_low), hi: f64(l.r.allan.ci_high), style: 'points', bandColor: withAlpha(l.color, 0.16) })),
        xLabel: '\u03c4 (s)', xName: '\u03c4', yLabel: '\u03c3_A (m)', formatX: (v) => `${formatSci(v, 4)} s`, formatY: (v) => formatSci(v, 3),
        describe: `Log-log chart of the ${label.toLowerCase()} error's Allan deviation of ${adevLogs.map((l) => l.file).join(', ')} against averaging time, with confidence intervals shaded.`,
      }));
    } else adevHost.append(h('p', { class: 'missing', text: 'No Allan deviation of this axis in any log.' }));
  }

  // ------------------------------------------------------------------ exports

  function exportCsv() {
    const header = ['file', 'talkers', 'sentence_types', 'rate_hz', 'state', 'start_utc', 'end_utc', 'duration_s', 'fixed_epochs', 'cep50_m', 'cep95_m', 'vertical95_m'];
    const perAxis = ['kind', 'method', 'sigma_m', 'sigma_m_se', 'beta_per_s', 'beta_per_s_se', 'tau_e_s', 'tau_e_s_se', 'white_m'];
    for (const [key] of AXES) for (const f of perAxis) header.push(`${key}_${f}`);
    const rows = shown.comparison.logs.map((r) => [r.file, r.receiver.talkers.join(' '), r.receiver.sentence_types.join(' '), r.receiver.rate_hz, r.receiver.state,
      r.start_utc, r.end_utc, r.duration_s, r.fixed_epochs, r.cep50_m, r.cep95_m, r.vertical95_m,
      ...AXES.flatMap(([key]) => perAxis.map((f) => r.axes[key]?.[f] ?? null))]);
    downloadCsvText(shown.stem, csvText(header, rows));
    const pairs = shown.comparison.pairs.flatMap((p) => AXES.filter(([key]) => p.differences[key]).map(([key]) => {
      const d = p.differences[key], r = p.correlation[key] || {};
      return [shown.comparison.logs[p.a].file, shown.comparison.logs[p.b].file, key, p.common_epochs, d.mean_m, d.std_m, d.rms_m, d.n, r.r, r.n_eff, r.ci_low, r.ci_high];
    }));
    if (pairs.length) {
      downloadCsvText(`${shown.stem}-pairs`, csvText(['file_a', 'file_b', 'axis', 'common_epochs', 'diff_mean_m', 'diff_std_m', 'diff_rms_m', 'n', 'r', 'n_eff', 'r_ci_low', 'r_ci_high'], pairs));
    }
  }

  function exportJson() {
    downloadJsonDoc(shown.stem, { ...shown.comparison, spectra: shown.logs });
  }

  return {
    /** The comparison of several logs (the worker's compare value), or null for one log. */
    show(value) {
      if (value) panel.dataset.state = 'done'; else delete panel.dataset.state;
      shown = value ? { ...value, stem: `${String(value.comparison.logs[0]?.file || 'logs').replace(/\.[^.]*$/, '').replace(/[^\w.-]+/g, '_')}-and-${value.comparison.logs.length - 1}-more-compare` } : null;
      render();
    },
    /** The comparison of `n` logs is being computed. */
    computing(n) { shown = { computing: n }; panel.dataset.state = 'running'; render(); },
    /** The comparison failed (the page shows why). */
    failed() { shown = null; panel.dataset.state = 'error'; render(); },
    update() {},
    clear() { shown = null; delete panel.dataset.state; render(); },
    refresh() { if (shown) render(); },
    visible() {},
  };
}
