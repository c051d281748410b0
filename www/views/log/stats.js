// The statistics panel: position errors, accuracy measures, velocities, time line, reference.

import { h } from '../../ui/dom.js';
import { fieldCell, formatFixed, getPath, lengthUnit } from '../../ui/format.js';
import { kv, kvTable, scroller } from '../../ui/widgets.js';
import { aboutWhat } from '../../ui/truth.js';

const AXES = [['north', 'North'], ['east', 'East'], ['up', 'Up']];

export const REFERENCE_KIND = {
  mean: 'mean of fixed positions',
  mean_horizontal: 'mean of fixed horizontal positions (no heights in the log; height 0)',
  user: 'given',
  truth: 'the ground truth (errors against it; here the mean of its matched positions)',
};

/** "2019-03-12T10:51:53.710Z" -> "2019-03-12 10:51:53.710 UTC" (breakable at the space). */
function utcText(iso) {
  if (typeof iso !== 'string') return undefined;
  return iso.replace('T', ' ').replace(/Z$/, ' UTC');
}

/** Decimals that give `x` three significant digits. */
const decimals = (x) => (x === 0 || !Number.isFinite(x) ? 0 : Math.min(9, Math.max(0, 2 - Math.floor(Math.log10(Math.abs(x))))));

/** Mean, std and RMS per axis, in the one unit (m, cm or mm; m/s, cm/s or mm/s) its largest value calls for. */
function axisTable(summary, group, unit, caption, base) {
  const cols = [['mean', 'Mean'], ['std', 'Std. dev.'], ['rms', 'RMS']];
  // Newer cores also report how many epochs each axis has (n).
  const withN = AXES.some(([axis]) => Number.isFinite(getPath(summary, `${group}.${axis}.n`)));
  const largest = Math.max(0, ...AXES.flatMap(([axis]) => cols.map(([stat]) => Math.abs(getPath(summary, `${group}.${axis}.${stat}_${unit}`)))).filter(Number.isFinite));
  const { k, unit: unitLabel } = lengthUnit(largest, base);
  return scroller('stats-axes-scroll', h('table', { class: 'data stats-axes' },
    h('caption', { text: caption }),
    h('thead', {}, h('tr', {},
      h('th', { scope: 'col', text: 'Axis' }),
      cols.map(([, label]) => h('th', { scope: 'col', class: 'num', text: `${label} (${unitLabel})` })),
      withN ? h('th', { scope: 'col', class: 'num', text: 'Epochs' }) : null)),
    h('tbody', {}, AXES.map(([axis, label]) => h('tr', {},
      h('th', { scope: 'row', text: label }),
      cols.map(([stat]) => {
        const v = getPath(summary, `${group}.${axis}.${stat}_${unit}`);
        // Three significant digits, but no more decimals than one past the largest value's (a mean near 0 reads 0.000, not 1.85 × 10⁻⁷).
        const d = Math.min(decimals(v * k), decimals(largest * k) + 1);
        return fieldCell(summary, `${group}.${axis}.${stat}_${unit}`, 'text', { className: 'plain', display: Number.isFinite(v) ? formatFixed(v * k, d) : undefined });
      }),
      withN ? fieldCell(summary, `${group}.${axis}.n`, 'count', { className: 'muted-num' }) : null))),
  ));
}

/** A key-value table of Summary fields: rows of [label, path, kind, { hint, display, className }]. */
function fieldTable(summary, caption, rows) {
  return kvTable(null, caption, rows.map(([label, path, kind, opts]) => kv(label, fieldCell(summary, path, kind, opts), opts?.hint)));
}

/** "120 s (2017-05-25 15:12:20 UTC) … end" from a summary's window. */
function windowText(w) {
  const end = (sec, utc, open) => (sec == null ? open : `${sec} s${utc ? ` (${utcText(utc)})` : ''}`);
  return `${end(w.from_s, w.from_utc, 'start')} \u2026 ${end(w.to_s, w.to_utc, 'end')}`;
}

export function renderStats(summary) {
  const root = h('div', { class: 'stats' });
  const pos = summary.position;
  // Numbers in axis tables carry their unit in the header; show bare numbers there.
  const posTable = axisTable(summary, 'position', 'm', `Position error ${aboutWhat(summary, 'about the reference')}`, 'm');
  const velTable = axisTable(summary, 'velocity', 'mps', summary.truth ? 'Velocity error against truth' : 'Velocity', 'm/s');
  root.append(
    h('div', { class: 'stats-grid' },
      posTable,
      fieldTable(summary, 'Accuracy', [
        ['CEP50', 'position.cep50_m', 'm', { hint: 'median horizontal error' }],
        ['CEP95', 'position.cep95_m', 'm', { hint: '95 % of horizontal errors are smaller' }],
        ['2DRMS', 'position.drms2_m', 'm', { hint: 'twice the horizontal RMS error' }],
        ['Vertical 95 %', 'position.vertical95_m', 'm', { hint: '95th percentile of |up|' }],
      ]),
      fieldTable(summary, 'Reference', [
        ['Latitude', 'reference.lat_deg', 'deg'],
        ['Longitude', 'reference.lon_deg', 'deg'],
        ['Height', 'reference.height_m', 'height_m'],
        ['Height kind', 'reference.height_kind', 'text', { hint: 'ellipsoidal or above mean sea level' }],
        ['Kind', 'reference.kind', 'text', { display: REFERENCE_KIND[getPath(summary, 'reference.kind')] ?? getPath(summary, 'reference.kind') ?? undefined }],
      ]),
      velTable,
      fieldTable(summary, 'Epochs', [
        ['Epochs', 'epochs', 'count'],
        ['Fixed epochs', 'fixed_epochs', 'count', { hint: 'epochs with a position' }],
        ['Rate', 'rate_hz', 'hz', { hint: 'from the median interval' }],
        ...(summary.interval_s !== undefined ? [['Nominal interval', 'interval_s', 'secondsShort', { hint: 'median of the positive steps' }]] : []),
        ['Gaps', 'gaps.count', 'count', { hint: 'intervals over 1.5 \u00d7 nominal' }],
        ['Longest gap', 'gaps.longest_s', 'seconds'],
        ['Time going backwards', 'time_backwards', 'count', { hint: 'intervals with a negative step' }],
      ]),
      fieldTable(summary, 'Time span', [
        ['Start', 'start_utc', 'text', { className: 'mono', display: utcText(summary.start_utc) }],
        ['End', 'end_utc', 'text', { className: 'mono', display: utcText(summary.end_utc) }],
        ['Duration', 'duration_s', 'seconds'],
        ['Date known', 'date_known', 'bool', { hint: 'from RMC or ZDA' }],
        ...(summary.window ? [
          ['Window', 'window.from_s', 'text', { hint: 'from … to, seconds from the first fix', display: windowText(summary.window) }],
          ['Cut by the window', 'window.fixed_epochs_cut', 'count', { hint: `fixed epochs (${summary.window.epochs_before} epochs before, ${summary.window.epochs_after} after)` }],
        ] : []),
      ]),
    ),
  );
  if (!pos) root.prepend(h('p', { class: 'missing', text: 'No fixed positions: no position statistics.' }));
  return root;
}
