// The log-health panel: what was read, what was kept, what was dropped and why.

import { h } from '../../ui/dom.js';
import { fieldCell, formatInt, formatBytes } from '../../ui/format.js';

export const REASONS = {
  bad_checksum: ['Bad checksum', 'The *hh checksum does not match the sentence.'],
  no_sentence: ['No NMEA sentence', 'No $ in the line (binary bytes, garbage, other text).'],
  overlong: ['Line too long', 'Longer than 1024 bytes.'],
  non_ascii: ['Non-ASCII bytes', 'A byte outside printable ASCII in the sentence.'],
  bad_address: ['Bad address', 'The sentence address is too short or not upper-case letters and digits.'],
  malformed: ['Malformed fields', 'A needed field is present but does not parse.'],
  comment: ['Comment', 'Lines starting with #.'],
  unused_type: ['Sentence type not used', 'Valid, but not a type the analysis uses (TXT, proprietary, \u2026).'],
  before_first_epoch: ['Before the first epoch', 'A time-less sentence before any time-bearing one.'],
  duplicate_in_epoch: ['Duplicate in epoch', 'A second sentence of the same type in one epoch; the first is kept.'],
  estimated_fix: ['Estimated position', 'Dead reckoning (GGA quality 6, mode E): left out unless estimated fixes are included.'],
  manual_fix: ['Manual position', 'Entered by hand (GGA quality 7, mode M): not a fix.'],
  simulated_fix: ['Simulated position', 'Simulator mode (GGA quality 8, mode S): not a fix.'],
  mode_not_valid: ['Mode: not valid', 'Mode N on a sentence that would otherwise give a fix.'],
  // Notes: lines kept, but worth knowing about.
  missing_checksum: ['No checksum', 'Accepted without a *hh checksum.'],
  checksum_ignored: ['Checksum ignored', 'A wrong checksum, accepted because checksums are ignored.'],
  time_backwards: ['Time went backwards', 'An epoch earlier than the one before it.'],
  gap: ['Gap in time', 'More than 1.5 nominal intervals since the previous epoch.'],
  date_disagrees: ['Date disagrees', 'A date that does not fit the rest of the log.'],
  no_height: ['No height', 'A fix without a height; its up error is not defined.'],
  speed_without_course: ['Speed without course', 'Kept as a speed, not as north/east velocity.'],
  height_above_msl: ['Height above sea level', 'No geoid separation: the altitude is above mean sea level, not ellipsoidal.'],
  height_kind_dropped: ['Height of the other kind', 'The log mixes height kinds; these heights are left out of the up axis.'],
  gll_set_aside: ['GLL set aside', 'GLL stamped on times of its own, apart from GGA/RMC.'],
  empty_input: ['Empty input', 'The file has no lines.'],
  user_reference_against_msl: ['Reference against sea-level heights', 'The given (ellipsoidal) reference is compared with heights above mean sea level.'],
};

const KIND_LABEL = { rejected: 'rejected', not_used: 'not used', note: 'note' };

export const reasonLabel = (r) => REASONS[r]?.[0] ?? (String(r).charAt(0).toUpperCase() + String(r).slice(1).replace(/_/g, ' '));

const sum = (obj) => Object.values(obj || {}).reduce((a, b) => a + (Number(b) || 0), 0);

/** Lines used = all lines minus rejected minus not used. */
export function lineBreakdown(summary) {
  const rejected = sum(summary.rejected);
  const notUsed = sum(summary.not_used);
  const lines = summary.lines || 0;
  const used = Number.isFinite(summary.used) ? summary.used : Math.max(0, lines - rejected - notUsed);
  return { lines, rejected, notUsed, used };
}

function tile(label, valueEl, sub) {
  return h('div', { class: 'tile' },
    h('div', { class: 'tile-label', text: label }),
    valueEl,
    sub ? h('div', { class: 'tile-sub', text: sub }) : null);
}

function derived(name, value, text) {
  return h('div', { class: 'tile-value num', dataset: { derived: name, value: String(value) }, text: text ?? formatInt(value) });
}

function pct(n, total) {
  if (!(total > 0)) return '';
  const p = (100 * n) / total;
  if (n > 0 && p < 0.1) return '< 0.1 %';
  if (n < total && p > 99.9) return '> 99.9 %';
  return `${p.toFixed(n === total || n === 0 ? 0 : 1)} %`;
}

function breakdownBar({ lines, used, notUsed, rejected }) {
  const bar = h('div', { class: 'stackbar', attrs: { 'aria-hidden': 'true' } });
  for (const [cls, n] of [['used', used], ['not-used', notUsed], ['rejected', rejected]]) {
    if (!n) continue;
    const seg = h('span', { class: `seg seg-${cls}` });
    seg.style.flexGrow = String(n); // CSSOM, allowed by the CSP (no inline style attribute)
    bar.append(seg);
  }
  if (!lines) bar.append(h('span', { class: 'seg seg-empty' }));
  return bar;
}

export function renderHealth(summary) {
  const b = lineBreakdown(summary);
  const root = h('div', { class: 'health' });

  root.append(
    h('div', { class: 'tiles' },
      tile('Lines', fieldCell(summary, 'lines', 'count', { tag: 'div', className: 'tile-value' }), 'non-empty'),
      tile('Bytes', fieldCell(summary, 'bytes', 'count', { tag: 'div', className: 'tile-value', display: formatBytes(summary.bytes) }), 'in the file'),
      tile('Used', Number.isFinite(summary.used)
        ? fieldCell(summary, 'used', 'count', { tag: 'div', className: 'tile-value' })
        : derived('used', b.used), pct(b.used, b.lines)),
      tile('Not used', derived('not_used', b.notUsed), pct(b.notUsed, b.lines)),
      tile('Rejected', derived('rejected', b.rejected), pct(b.rejected, b.lines)),
    ),
    breakdownBar(b),
    h('ul', { class: 'legend-keys' },
      h('li', {}, h('span', { class: 'key seg-used' }), 'used'),
      h('li', {}, h('span', { class: 'key seg-not-used' }), 'valid but not used'),
      h('li', {}, h('span', { class: 'key seg-rejected' }), 'rejected'),
    ),
  );

  // Sentences by type.
  const types = Object.entries(summary.sentences || {}).sort((a, b2) => b2[1] - a[1] || a[0].localeCompare(b2[0]));
  const sentTable = h('table', { class: 'data compact' },
    h('caption', { text: 'Accepted sentences by type' }),
    h('thead', {}, h('tr', {}, h('th', { scope: 'col', text: 'Type' }), h('th', { scope: 'col', class: 'num', text: 'Count' }))),
    h('tbody', {}, types.length
      ? types.map(([type]) => h('tr', {}, h('th', { scope: 'row', class: 'mono', text: type }), fieldCell(summary, `sentences.${type}`, 'count')))
      : h('tr', {}, h('td', { attrs: { colspan: 2 }, class: 'missing', text: 'No valid NMEA sentence.' }))),
    h('tfoot', {}, h('tr', {}, h('th', { scope: 'row', text: 'Without checksum' }), fieldCell(summary, 'missing_checksum', 'count'))),
  );

  // Lines dropped, by reason.
  const dropRows = [];
  for (const group of ['rejected', 'not_used']) {
    for (const [reason] of Object.entries(summary[group] || {}).sort((a, c) => c[1] - a[1])) {
      dropRows.push(h('tr', {},
        h('th', { scope: 'row' }, reasonLabel(reason), h('span', { class: `badge badge-${group}`, text: KIND_LABEL[group] })),
        fieldCell(summary, `${group}.${reason}`, 'count')));
    }
  }
  const dropTable = h('table', { class: 'data compact' },
    h('caption', { text: 'Lines not used, by reason' }),
    h('thead', {}, h('tr', {}, h('th', { scope: 'col', text: 'Reason' }), h('th', { scope: 'col', class: 'num', text: 'Lines' }))),
    h('tbody', {}, dropRows.length ? dropRows : h('tr', {}, h('td', { attrs: { colspan: 2 }, class: 'missing', text: 'Every line was used.' }))),
  );

  const talkers = Object.entries(summary.talkers || {}).sort((a, c) => c[1] - a[1]);
  const talkerList = talkers.length
    ? h('p', { class: 'talkers' }, h('span', { class: 'talkers-label', text: 'Talkers' }),
      talkers.map(([t]) => h('span', { class: 'talker' },
        h('span', { class: 'mono', text: t }), ' ', fieldCell(summary, `talkers.${t}`, 'count', { tag: 'span' }))))
    : null;
  root.append(h('div', { class: 'two-tables' }, h('div', {}, sentTable, talkerList), dropTable));

  // Diagnostics with examples.
  const diags = summary.diagnostics || [];
  if (diags.length) {
    root.append(h('h3', { class: 'subhead', text: 'Diagnostics' }));
    root.append(renderDiagnostics(summary.diagnostics, 'diagnostics'));
  }
  return root;
}

/** Diagnostics with their examples; `base` is their Summary path (`diagnostics`, `truth.diagnostics`). */
export function renderDiagnostics(diags, base) {
  return h('ul', { class: 'diagnostics' }, diags.map((d, i) => renderDiagnostic(d, `${base}.${i}`)));
}

function renderDiagnostic(d, path) {
  const examples = d.examples || [];
  const head = h('summary', {},
    h('span', { class: `badge badge-${d.kind}`, text: KIND_LABEL[d.kind] ?? d.kind }),
    h('span', { class: 'diag-reason', text: reasonLabel(d.reason) }),
    h('span', { class: 'diag-count num', dataset: { field: `${path}.count`, value: String(d.count) }, text: `\u00d7 ${formatInt(d.count)}` }),
    h('span', { class: 'diag-message', text: d.message || REASONS[d.reason]?.[1] || '' }),
  );
  const body = examples.length
    ? h('table', { class: 'examples' },
      h('caption', { class: 'visually-hidden', text: `First examples of ${reasonLabel(d.reason)}` }),
      h('thead', {}, h('tr', {}, h('th', { scope: 'col', class: 'num', text: 'Line' }), h('th', { scope: 'col', text: 'Text' }))),
      h('tbody', {}, examples.map((ex) => h('tr', {},
        h('td', { class: 'num mono', text: ex.line != null ? String(ex.line) : '' }),
        h('td', {}, h('code', { class: 'example-text', text: ex.text ?? '' })))),
      ))
    : h('p', { class: 'missing', text: 'No examples.' });
  const details = h('details', { class: `diag diag-${d.kind}`, dataset: { reason: d.reason } }, head, body,
    examples.length < d.count ? h('p', { class: 'diag-more', text: `First ${examples.length} of ${formatInt(d.count)} shown.` }) : null);
  return h('li', {}, details);
}
