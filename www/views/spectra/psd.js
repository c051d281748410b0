// The PSD in the Spectra view's two conventions, and its table of segments and checks.
//
// Density conventions (../shared/paper/NOTES.md): the core's S(ω) is two-sided per rad/s (m²·s for
// position), variance = (1/2π)∫S(ω)dω over −∞..∞; the one-sided density per hertz is
// P(f) = 2·S(2πf) (DC and Nyquist not doubled), variance = ∫₀^{f_N} P(f) df.

import { h } from '../../ui/dom.js';
import { formatInt, formatSci, formatSpan, outCell } from '../../ui/format.js';
import { f64 } from '../../charts/series.js';
import { colHead, dataTable } from '../../ui/widgets.js';

export const KINDS = {
  position: { title: 'Position error', unit: 'm', sq: 'm\u00b2', sqTwo: 'm\u00b2/(rad/s)', sqOne: 'm\u00b2/Hz' },
  velocity: { title: 'Velocity error', unit: 'm/s', sq: '(m/s)\u00b2', sqTwo: '(m/s)\u00b2/(rad/s)', sqOne: '(m/s)\u00b2/Hz' },
};

const TWO_PI = 2 * Math.PI;

/**
 * The segment lengths a PSD of the series `keys` can use, as options of a select: 'auto', then
 * powers of two from `smallest` up to the longest of their grids, each with its duration at every
 * interval among them (an axis may be sampled more slowly than the log: 1 Hz heights in a 10 Hz
 * log). `grids` is the run's `meta.grids` (the worker's, from the core's axisOnGrid); `autoLabel`
 * says what the core's automatic length is for the view.
 */
export function segmentLengths(grids, keys, smallest, autoLabel) {
  const own = keys.map((k) => grids?.[k]).filter((g) => g?.n > 0);
  const nMax = Math.max(0, ...own.map((g) => g.n));
  const dts = [...new Set(own.map((g) => g.dt_s))].sort((a, b) => a - b);
  const options = [['auto', autoLabel]];
  for (let n = smallest; n <= nMax; n *= 2) {
    const spans = dts.length > 1 ? dts.map((dt) => `${formatSpan(n * dt)} at ${formatSci(dt, 3)} s`).join(', ') : formatSpan(n * dts[0]);
    options.push([n, `${formatInt(n)} (${spans})`]);
  }
  return options;
}

/** The grids of `axes` ([key, label]) in words: "north, east · sampling interval 1 s · 86,400 grid points", or each interval with its axes. */
export function gridsText(grids, axes) {
  const byDt = new Map();
  for (const [key, label] of axes) {
    const g = grids?.[key];
    if (!(g?.n > 0)) continue;
    if (!byDt.has(g.dt_s)) byDt.set(g.dt_s, { labels: [], n: g.n });
    byDt.get(g.dt_s).labels.push(label);
  }
  const parts = [...byDt].sort(([a], [b]) => a - b);
  if (parts.length === 1) return `${parts[0][1].labels.join(', ')} \u00b7 sampling interval ${formatSci(parts[0][0], 4)} s \u00b7 ${formatInt(parts[0][1].n)} grid points`;
  return `each axis on its own grid: ${parts.map(([dt, p]) => `${p.labels.join(', ')} every ${formatSci(dt, 4)} s (${formatInt(p.n)} points)`).join('; ')}`;
}

/** The density label for a kind and a convention: "S(ω), two-sided, m²/(rad/s)". */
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

/** What set the segment length, by the core's `nperseg_limited_by` code. */
export const SEGMENT_LIMITS = {
  nperseg: 'the length chosen',
  n_segments: 'the number of segments asked for',
  record: 'the record (8 segments at least)',
  runs_between_gaps: 'the runs between gaps (8 segments at least)',
  lengthened_for_fit: 'doubled until the fitted β’s plateau was seen',
};

/**
 * The "Bridge gaps up to (s)" input's value as the core's `bridge_gaps_s`: { ok, value } (value
 * undefined when empty: bridging off) or { ok: false, error } for text that is not a number ≥ 0
 * (a number input's value is '' for unparsable text: validity.badInput tells it from empty).
 * Shared by the Spectra and Identification views.
 */
export function bridgeGapsInput(input) {
  const text = input.value.trim();
  const v = Number(text);
  if (input.validity.badInput || (text !== '' && !(v >= 0 && Number.isFinite(v)))) {
    return { ok: false, error: 'Bridge gaps up to: give a number of seconds \u2265 0, or leave it empty to keep every gap.' };
  }
  return { ok: true, value: text === '' ? undefined : v };
}

/** The bridged gaps of a PSD in words ("off" without the option). */
export function bridgedText(b) {
  if (!b) return 'off';
  return b.gaps ? `${formatInt(b.samples)} samples in ${formatInt(b.gaps)} gaps` : 'none';
}

/** The hint under the bridged count: what went into segments, what the 1 % rule refused. */
function bridgedHint(b) {
  if (!b) return null;
  return [`≤ ${formatSci(b.limit_s, 3)} s`, b.gaps ? `${formatInt(b.samples_in_segments)} in segments, up to ${formatSci(100 * b.max_segment_share, 2)} % of one` : null,
    b.gaps_refused ? `${formatInt(b.gaps_refused)} refused by the 1 % rule` : null].filter(Boolean).join('; ');
}

const withHint = (cell, text) => { if (text) cell.append(h('span', { class: 'hint', text })); return cell; };
/** The segment length's cell with what limited it (its code in data-out `<base>.nperseg_limited_by`). */
const withLimit = (cell, code, base) => {
  if (code) cell.append(h('span', { class: 'hint', dataset: { out: `${base}.nperseg_limited_by`, value: code }, text: `limited by ${SEGMENT_LIMITS[code] ?? code}` }));
  return cell;
};

/** The segments, dof, ε_r and Parseval check of each axis' PSD (`res`: axis key → psd result) in the convention `one`. */
export function psdTable(axes, res, one) {
  const rows = [];
  const unitX = one ? 'Hz' : 'rad/s';
  for (const a of axes) {
    const p = res[a.key];
    const base = `psd.${a.key}`;
    const th = h('th', { scope: 'row' }, h('span', { class: `key key-${a.group}` }), ` ${a.label} ${a.kind}`);
    if (!p || p.empty || p.error) {
      rows.push(h('tr', {}, th, h('td', { class: 'missing', attrs: { colspan: '13' }, text: p?.error ? `Not computed: ${p.error}` : 'Too few samples.' })));
      continue;
    }
    const c = inConvention(p, one);
    const sq = KINDS[a.kind].sq;
    const segS = p.nperseg * p.dt_s; // the axis' own grid interval
    rows.push(h('tr', {}, th,
      outCell(`${base}.n_segments`, p.n_segments, formatInt(p.n_segments)),
      outCell(`${base}.dt_s`, p.dt_s, `${formatSci(p.dt_s, 4)} s`, { className: 'muted-num' }),
      withLimit(outCell(`${base}.nperseg`, p.nperseg, `${formatInt(p.nperseg)} (${formatSpan(segS)})`), p.nperseg_limited_by, base),
      outCell(`${base}.noverlap`, p.noverlap, formatInt(p.noverlap), { className: 'muted-num' }),
      withHint(outCell(`${base}.n_samples_used`, p.n_samples_used, formatInt(p.n_samples_used)),
        [p.n_samples_unused ? `${formatInt(p.n_samples_unused)} unused` : null, p.off_grid ? `${formatInt(p.off_grid)} epochs off the grid, left out` : null].filter(Boolean).join('; ') || null),
      withHint(outCell(`${base}.n_runs`, p.n_runs, formatInt(p.n_runs)), p.n_runs_used != null && p.n_runs_used !== p.n_runs ? `${formatInt(p.n_runs_used)} used` : null),
      withHint(outCell(`${base}.bridged_samples`, p.bridged ? p.bridged.samples : null, bridgedText(p.bridged)), bridgedHint(p.bridged)),
      outCell(`${base}.dof`, p.dof, formatSci(p.dof, 4)),
      outCell(`${base}.eps_r`, p.eps_r, formatSci(p.eps_r, 3)),
      outCell(`${base}.integral`, p.integral, `${formatSci(p.integral, 4)} ${sq}`),
      outCell(`${base}.variance`, p.variance, `${formatSci(p.variance, 4)} ${sq}`, { className: 'muted-num' }),
      outCell(`${base}.first_x`, c.x?.[1], `${formatSci(c.x?.[1], 4)} ${unitX}`, { className: 'muted-num' }),
      outCell(`${base}.first_density`, c.y?.[1], formatSci(c.y?.[1], 4)),
    ));
  }
  const col = colHead;
  return dataTable({
    className: 'spectra-table', caption: `Segments and checks (${one ? 'P(f) one-sided per Hz' : 'S(\u03c9) two-sided per rad/s'})`, first: 'Series', cols: [
      col('n_d', 'Number of averaged segments'),
      col('\u0394t', 'The series\u2019 own sampling interval (an axis may be sampled more slowly than the log, e.g. 1 Hz heights in a 10 Hz log)'),
      col('Segment', 'Samples per segment (and its length in time), and what limited it'),
      col('Overlap', 'Samples shared by neighbouring segments'),
      col('Samples used', 'Samples inside segments; samples of runs too short for a segment, or left at a run\u2019s end, are unused'),
      col('Runs', 'Contiguous pieces between gaps (after bridging)'),
      col('Bridged', 'Missing samples filled by linear interpolation (gaps up to the limit, at most 1 % of a segment): not counted in Samples used'),
      col('dof', 'Equivalent degrees of freedom of the average (window and overlap)'),
      col('\u03b5_r', 'Relative random error 1/\u221an_d'),
      col('\u222b PSD', 'The density integrated over frequency: (1/2\u03c0)\u222bS(\u03c9)d\u03c9 = \u222bP(f)df. Parseval: equals the mean square of the windowed, detrended segments'),
      col('Variance', 'Variance reported by the core'),
      col(one ? 'f\u2081' : '\u03c9\u2081', 'Lowest non-zero frequency (the resolution)'),
      col(one ? 'P(f\u2081)' : 'S(\u03c9\u2081)', 'Density at the lowest non-zero frequency (for a GM1 error about 2\u03c3\u00b2/\u03b2 two-sided)')],
    rows });
}
