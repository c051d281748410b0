// The Log view's ground-truth block (issue 12): what the truth is (format, epochs, rate), how
// the log was matched to it (matched/unmatched, interpolation and its bound), the offsets
// estimated and removed or kept, the errors by fix kind against it, and the truth's own
// diagnostics. Every number is summary.truth as the core gives it (`gpsnoise summary --truth`).

import { h } from '../../ui/dom.js';
import { fieldCell, formatLength, formatInt, getPath } from '../../ui/format.js';
import { colHead, dataTable, kv, kvTable } from '../../ui/widgets.js';
import { renderDiagnostics } from './health.js';

const FORMAT = { nmea: 'NMEA 0183', rtklib_pos: 'RTKLIB .pos', csv: 'CSV (t_utc, lat_deg, lon_deg, height_m)' };
const INTERPOLATION = {
  matched: 'none (the epochs coincide)',
  linear: 'linear (two neighbours)',
  cubic: 'cubic (four neighbours)',
};
const VELOCITY = { rmc: 'its own (RMC)', differences: 'position differences' };
const FIX_KIND = { rtk_fixed: 'RTK fixed', rtk_float: 'RTK float', dgps: 'DGPS', gps: 'GPS', pps: 'PPS', estimated: 'Estimated' };
export const fixKindLabel = (k) => FIX_KIND[k] ?? k.replace(/_/g, ' ');

const row = (summary, label, path, kind, opts = {}) => kv(label, fieldCell(summary, `truth.${path}`, kind, opts), opts.hint);

/** The truth block of the Log view, or null without a truth. */
export function renderTruth(summary) {
  const t = summary.truth;
  if (!t) return null;
  const o = t.offsets || {};
  const b = t.interpolation_bound_m || {};
  const facts = kvTable('truth-facts', 'The truth and the matching', [
    row(summary, 'File', 'file', 'text'),
    row(summary, 'Format', 'format', 'text', { display: FORMAT[t.format] ?? t.format }),
    row(summary, 'Epochs', 'epochs', 'count'),
    row(summary, 'Rate', 'rate_hz', 'hz'),
    row(summary, 'Dates', 'date_known', 'bool', { display: t.date_known ? 'its own' : 'the log\u2019s (it has none)' }),
    row(summary, 'Matched log epochs', 'matched', 'count', { hint: 'fixes with a truth on both sides within two truth intervals' }),
    row(summary, 'Unmatched log epochs', 'unmatched', 'count', { hint: 'left out, never guessed' }),
    row(summary, 'Interpolation', 'interpolation', 'text', { display: INTERPOLATION[t.interpolation] ?? t.interpolation }),
    row(summary, 'Interpolation bound, median', 'interpolation_bound_m.median', 'm'),
    row(summary, 'Interpolation bound, max', 'interpolation_bound_m.max', 'm'),
    row(summary, 'Epochs whose bound is not small', 'interpolation_bound_m.above_tenth_of_error', 'count', { hint: 'above a tenth of the error' }),
    row(summary, 'Longest truth gap', 'max_gap_s', 'secondsShort'),
    row(summary, 'Truth velocity', 'velocity', 'text', { display: VELOCITY[t.velocity] ?? 'none' }),
  ]);
  const offsets = kvTable('truth-offsets', o.removed ? 'Offsets estimated and removed from the errors' : 'Offsets estimated and kept in the errors', [
    row(summary, 'Along-track lever arm', 'offsets.along_track_m', 'm', { hint: o.along_track_sd_m != null ? `sd ${formatLength(o.along_track_sd_m)}` : undefined }),
    row(summary, 'Cross-track lever arm', 'offsets.cross_track_m', 'm', { hint: o.cross_track_sd_m != null ? `sd ${formatLength(o.cross_track_sd_m)}` : undefined }),
    row(summary, 'Time offset', 'offsets.time_s', 'text', { display: o.time_s != null ? `${(o.time_s * 1000).toFixed(1)} ms` : undefined }),
    row(summary, 'Epochs used', 'offsets.n', 'count', { hint: `the truth at ${o.min_speed_mps} m/s or faster${o.rtk_fixed_only ? ', RTK-fixed epochs only' : ''}` }),
    row(summary, 'Removed', 'offsets.removed', 'bool', { display: o.removed ? 'yes (tick \u201cKeep offsets\u201d to keep them)' : 'no: kept, as asked' }),
  ]);
  const kinds = Object.keys(t.fix_kinds || {});
  const base = (k) => `truth.fix_kinds.${k}`;
  const byKind = kinds.length ? dataTable({
    className: 'truth-kinds',
    caption: 'Errors against truth by the log\u2019s fix kind',
    first: 'Fix kind',
    cols: ['Epochs', 'CEP50', 'CEP95', 'RMS north', 'RMS east', 'RMS up'].map((c) => colHead(c)),
    rows: kinds.map((k) => h('tr', {},
      h('th', { scope: 'row', text: fixKindLabel(k) }),
      fieldCell(summary, `${base(k)}.n`, 'count'),
      ...['cep50_m', 'cep95_m', 'rms_north_m', 'rms_east_m', 'rms_up_m'].map((f) => fieldCell(summary, `${base(k)}.${f}`, 'm')))),
  }) : null;
  const truthKinds = Object.entries(t.truth_fix_kinds || {});
  const diags = t.diagnostics || [];
  return h('div', { class: 'truth-block' },
    h('div', { class: 'cards-2 even' }, facts, offsets),
    byKind,
    truthKinds.length ? h('p', { class: 'fix-kinds' }, 'The truth\u2019s own fix kinds: ',
      truthKinds.map(([k, n]) => `${fixKindLabel(k)} ${formatInt(n)}`).join(' \u00b7 ')) : null,
    diags.length ? h('h3', { class: 'subhead', text: `The truth\u2019s lines not used and notes (${formatInt(getPath(summary, 'truth.lines'))} lines)` }) : null,
    diags.length ? renderDiagnostics(diags, 'truth.diagnostics') : null);
}
