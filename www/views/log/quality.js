// The Log view's receiver and quality parts (docs/receiver.md): what the receiver did (a notice
// when it moved or held its position), the fix kinds, the distributions of the log's own quality
// figures, the GST calibration table, and the per-epoch export. Every number comes from the core
// (summary.receiver, summary.quality, summary.receiver_accuracy, LogReader's epochs).

import { h } from '../../ui/dom.js';
import { formatFixed, formatInt } from '../../ui/format.js';
import { colHead, dataTable, downloadBlob, warningItem } from '../../ui/widgets.js';
import { exportBar, downloadCsvText, downloadChartPngs } from '../../ui/export.js';

const STATE_TEXT = {
  static: ['Static receiver', 'It neither moved nor held its position: the errors about the mean are its errors.'],
  moving: ['The receiver moved', 'The \u201cerrors\u201d about the mean are the vehicle\u2019s track, not the receiver\u2019s errors: the statistics, spectra, fits and filters below describe the motion.'],
  held: ['The receiver held its position', 'It repeated its position for most epochs (a static-navigation mode): the error is piecewise constant, and a Gauss\u2013Markov fit describes only its steps.'],
  unknown: ['Receiver state unknown', 'Too few fixed epochs to tell whether it moved.'],
};
// Against a ground truth (issue 12) the errors are the receiver's whatever it did.
const MOVED_AGAINST_TRUTH = 'Its errors are against the ground truth: the statistics, spectra, fits and filters below are of those errors, not of the track.';

const num = (v, d) => (Number.isFinite(v) ? formatFixed(v, d) : '\u2013');

/**
 * The receiver's state at the top of the view: prominent (an alert) when it moved or held; a
 * moving log without a truth offers to add one (`addTruth`, the truth input's chooser).
 */
export function renderReceiver(summary, { addTruth } = {}) {
  const r = summary.receiver;
  if (!r) return null;
  const truth = Boolean(summary.truth);
  const [title, stateText] = STATE_TEXT[r.state] || [r.state, ''];
  const text = truth && r.state === 'moving' ? MOVED_AGAINST_TRUTH : stateText;
  const loud = !truth && (r.state === 'moving' || r.state === 'held');
  const offer = !truth && r.state === 'moving' && addTruth
    ? h('p', { class: 'alert-actions' }, h('button', { type: 'button', class: 'btn btn-small', dataset: { out: 'add-truth' }, text: 'Add a ground truth\u2026', on: { click: addTruth } }),
      ' Its true path (a reference receiver\u2019s NMEA, an RTKLIB .pos or a CSV) makes the errors real ones.')
    : null;
  const speed = r.median_speed_mps == null ? '\u2013' : `${num(r.median_speed_mps, 2)} m/s (${r.speed_source === 'log' ? 'the log\u2019s speeds' : 'from position differences over 10 s'})`;
  const facts = `Extent (95 % of fixes within) ${num(r.extent_m, 1)} m \u00b7 median speed ${speed} \u00b7 position repeated at ${r.held_fraction == null ? '\u2013' : formatFixed(100 * r.held_fraction, 1) + ' %'} of epochs`;
  return h('div', {
    class: ['alert', loud ? 'alert-warning' : 'alert-info', 'receiver-state'],
    attrs: { role: loud ? 'alert' : 'status' },
    dataset: { out: 'receiver-state', value: r.state },
  }, h('div', { class: 'alert-body' },
    h('p', { class: 'alert-title', text: title }),
    h('p', { text }),
    h('p', { class: 'alert-details', text: facts }),
    offer,
    summary.warnings?.length ? h('ul', { class: 'warnings' }, summary.warnings.map((w) => warningItem(w))) : null));
}

const QUALITY_ROWS = [
  ['satellites_used', 'Satellites used', 0],
  ['hdop', 'HDOP', 2],
  ['vdop', 'VDOP', 2],
  ['pdop', 'PDOP', 2],
  ['cn0_mean_dbhz', 'Mean C/N0 of the satellites used (dB-Hz)', 1],
];

/** The distributions of summary.quality, and the fix kinds when the core reports them. */
export function renderQualityTable(summary) {
  const q = summary.quality || {};
  const present = QUALITY_ROWS.filter(([k]) => q[k]);
  const kinds = summary.fix_kinds && Object.entries(summary.fix_kinds).filter(([, n]) => n > 0);
  return h('div', {},
    kinds?.length ? h('p', { class: 'fix-kinds', dataset: { out: 'fix-kinds' } }, 'Fix kinds: ', kinds.map(([k, n]) => `${k.replace(/_/g, ' ')} ${formatInt(n)}`).join(' \u00b7 ')) : null,
    present.length ? dataTable({
      className: 'quality-table',
      caption: 'Over the fixed epochs that report each figure (GGA, GSA, GSV)',
      first: 'Figure',
      cols: ['Min', 'Median', '95 %', 'Max', 'Epochs'].map((c) => colHead(c)),
      rows: present.map(([k, label, d]) => h('tr', { dataset: { out: `quality-${k}` } },
        h('th', { scope: 'row', text: label }),
        ['min', 'median', 'p95', 'max'].map((s) => h('td', { class: 'num', text: num(q[k][s], d) })),
        h('td', { class: 'num', text: formatInt(q[k].n) }))),
    }) : h('p', { class: 'missing', text: 'This log reports no satellites, DOPs or C/N0 (no GGA counts, GSA or GSV).' }));
}

const AXES = [['north', 'North'], ['east', 'East'], ['up', 'Up']];

/** The GST calibration: the share of epochs within k σ beside the Gaussian, with intervals. */
export function renderCalibration(summary) {
  const a = summary.receiver_accuracy;
  if (!a) return h('p', { class: 'missing', dataset: { out: 'gst-none' }, text: 'No GST sentences in this log: the receiver did not state its own accuracy.' });
  const cell = (axis, ax, k) => {
    const w = ax[`within_${k}_sigma`], [lo, hi] = ax.interval[k - 1], g = ax.gaussian[k - 1];
    const ok = lo <= g && g <= hi;
    return h('td', { class: ['num', ok ? 'ok' : 'bad'], dataset: { out: `gst-${axis}-${k}`, value: ok ? 'inside' : 'outside' },
      text: `${formatFixed(100 * w, 1)} % [${formatFixed(100 * lo, 0)}\u2013${formatFixed(100 * hi, 0)}]` });
  };
  return h('div', {},
    dataTable({
      className: 'gst-table',
      caption: 'Share of epochs with |error| \u2264 k\u00b7\u03c3 [95 % interval]; Gaussian: 68.3 %, 95.4 %, 99.7 %',
      first: 'Axis',
      cols: ['Mean \u03c3 (m)', 'Within 1 \u03c3', 'Within 2 \u03c3', 'Within 3 \u03c3', 'Epochs', 'Effective'].map((c) => colHead(c)),
      rows: AXES.filter(([k]) => a[k]).map(([k, label]) => h('tr', { dataset: { out: `gst-${k}` } },
        h('th', { scope: 'row', text: label }),
        h('td', { class: 'num', text: num(a[k].mean_sigma_m, 3) }),
        [1, 2, 3].map((n) => cell(k, a[k], n)),
        h('td', { class: 'num', text: formatInt(a[k].n) }),
        h('td', { class: 'num', text: num(a[k].n_eff, 0) }))),
    }),
    h('p', { class: 'chart-note', text: 'The interval accounts for the errors\u2019 correlation (the effective number of independent epochs). The receiver\u2019s \u03c3 is honest where the Gaussian share lies inside it; above it, the receiver claims more accuracy than it has.' }));
}

/**
 * The export controls (ui/export.js): the per-epoch table as the core writes it (`gpsnoise series
 * --csv` / `--json`, made again in the worker from the log, so the page keeps only the columns it
 * draws), the charts as PNG; `stem` names the files.
 */
export function renderExport(engine, result, stem, chartsRoot) {
  const rows = result.summary.fixed_epochs;
  const table = (type) => engine.request(type, { log_id: result.meta.log_id }, { channel: 'series-export' });
  const bar = exportBar({
    label: 'Export the series',
    csv: async () => {
      const v = await table('seriesCsv');
      if (!v?.cancelled) downloadCsvText(`${stem}-series`, v);
    },
    json: async () => {
      const v = await table('seriesJson');
      if (!v?.cancelled) downloadBlob(`${stem}-series.json`, new Blob([v], { type: 'application/json' }));
    },
    png: () => downloadChartPngs(stem, chartsRoot),
  });
  bar.enable(true);
  return h('div', {}, bar,
    h('p', { class: 'chart-note', text: `${formatInt(rows)} rows, one per fixed epoch: time, position, errors, velocities, fix quality, satellites, DOPs, C/N0 and GST \u03c3 (the columns of gpsnoise series).` }));
}
