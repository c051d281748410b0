// The Identification view's ensemble block (issue 13): several logs of one receiver pooled by the
// core's analyzeEnsemble. Per log its file, its segments per axis (the ensemble's n_segments are
// their sum) and the homogeneity verdict per axis (χ² of its log bins against the pool, at the
// core's level); whether the sessions' mean positions agree; the ensemble's warnings and each
// log's own (the reader's, e.g. a held position) by code.
// Values carry data-out `ensemble.<path>` (the paths of `gpsnoise analyze LOG1 LOG2 --json`).

import { h } from '../../ui/dom.js';
import { colHead, dataTable, warningItem } from '../../ui/widgets.js';
import { formatInt, formatSci, outCell } from '../../ui/format.js';

/** The block of `ens` (the analysis' `ensemble`) for the axes [[key, label]]. */
export function ensembleBlock(ens, axes) {
  const pct = `${formatSci(100 * ens.level, 2)} %`;
  // The core's p-value underflows to 0 far out in the tail.
  const p = (v) => (v > 0 ? `p = ${formatSci(v, 2)}` : 'p \u2248 0');
  const verdict = (hg) => (hg ? `${hg.stands_out ? 'stands out' : 'within'} (${p(hg.p_value)})` : 'not tested');
  const rows = ens.per_log.map((log, i) => h('tr', {},
    h('th', { scope: 'row', dataset: { out: `ensemble.per_log.${i}.file`, value: log.file }, text: log.file }),
    axes.map(([axis]) => outCell(`ensemble.per_log.${i}.n_segments.${axis}`, log.n_segments?.[axis], formatInt(log.n_segments?.[axis]))),
    axes.map(([axis]) => {
      const hg = log.homogeneity?.[axis];
      return h('td', { class: hg?.stands_out ? 'field-error' : null, dataset: { out: `ensemble.per_log.${i}.homogeneity.${axis}.stands_out`, value: hg ? String(hg.stands_out) : '' }, text: verdict(hg) });
    })));
  rows.push(h('tr', { class: 'total' },
    h('th', { scope: 'row', text: `Ensemble (${formatInt(ens.logs)} logs)` }),
    axes.map(([axis]) => outCell(`ensemble.n_segments.${axis}`, ens.n_segments?.[axis], formatInt(ens.n_segments?.[axis]))),
    axes.map(() => h('td', {}))));
  const table = dataTable({
    className: 'ensemble-logs',
    caption: `Each log\u2019s Welch segments and whether its spectrum lies within the others\u2019 (\u03c7\u00b2 of its log bins, ${pct} level)`,
    first: 'Log',
    cols: [
      ...axes.map(([, label]) => colHead(`${label} segments`, `Welch segments of the ${label.toLowerCase()} axis in this log`)),
      ...axes.map(([, label]) => colHead(`${label} spectrum`, `Homogeneity of the ${label.toLowerCase()} spectrum against the pool`, null)),
    ],
    rows,
  });
  const untested = ens.per_log.some((log) => axes.some(([axis]) => !log.homogeneity?.[axis]));
  const untestedNote = untested ? h('p', { class: 'field-help', text: 'Not tested: the log is the whole pool once the others stood out (or has no spectrum at the ensemble\u2019s segment length), so nothing is left to test it against.' }) : null;
  const ma = ens.mean_agreement;
  const means = ma ? h('p', { dataset: { out: 'ensemble.mean_agreement.agree', value: String(ma.agree) } },
    ma.agree ? 'The sessions\u2019 mean positions agree within their errors' : 'The sessions\u2019 mean positions do not agree within their errors',
    ` (${pct} level; ${axes.filter(([a]) => ma.axes?.[a]).map(([a, label]) => `${label.toLowerCase()} ${p(ma.axes[a].p_value)}`).join(', ')}).`,
    ma.own_means ? ' Each session is about its own mean position.' : '') : null;
  const warnings = ens.warnings?.length
    ? [h('h3', { class: 'chart-title', text: 'The ensemble\u2019s warnings' }), h('ul', { class: 'tv-notes' }, ens.warnings.map((w, i) => warningItem(w, { out: `ensemble.warnings.${i}` })))]
    : [];
  const own = ens.per_log.flatMap((log, i) => (log.summary?.warnings || []).map((w, k) => warningItem(w, { out: `ensemble.per_log.${i}.summary.warnings.${k}`, prefix: log.file })));
  const ownList = own.length ? [h('h3', { class: 'chart-title', text: 'Each log\u2019s own warnings (the reader\u2019s)' }), h('ul', { class: 'tv-notes' }, own)] : [];
  return [table, untestedNote, means, ...warnings, ...ownList];
}
