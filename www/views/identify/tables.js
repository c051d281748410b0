// The tables of the Identification view: the parameters per axis (Table 2 form), each axis' card
// with its warnings and model tables (Table 1 form, the discrete model, χ²/AICc), and the velocity
// noise. Every computed value carries data-out/data-value (README: test hooks).

import { h, uniqueId } from '../../ui/dom.js';
import { colHead, dataTable, kv, kvTable, warningItem } from '../../ui/widgets.js';
import { formatInt, formatSci, formatSpan, outCell, DASH } from '../../ui/format.js';

export const AXES = [['north', 'North'], ['east', 'East'], ['up', 'Up']];
export const MODEL_NAME = { gm1: 'first-order Gauss\u2013Markov', gm2: 'second-order Gauss\u2013Markov' };

const numOrNaN = (v) => (v == null ? NaN : Number(v));
const fin = (v) => v != null && Number.isFinite(Number(v));
export const sci = (v, d = 4) => formatSci(numOrNaN(v), d);

/** "+ 4.6 × 10⁻⁶" / "− 0.3": a signed term of a polynomial. */
const term = (v, d = 4) => (Number(v) < 0 ? ` \u2212 ${sci(-v, d)}` : ` + ${sci(v, d)}`);

/**
 * A parameter whose standard error is missing or above half its value is not determined: the
 * core's rule (src/fit.rs, the `parameters_not_determined` and `*_not_determined` warnings), so
 * that what is greyed here is what the warnings say.
 */
const undetermined = (v, se) => !fin(se) || Math.abs(Number(se)) > 0.5 * Math.abs(Number(v));

/** The parameters of every axis in the paper's Table 2 form, and the options the fit used, into `host`. */
export function renderParams(host, data, axes, usedOptions) {
  const rows = [];
  for (const [axis, label] of axes) {
    const f = data.fits?.[axis];
    const th = h('th', { scope: 'row' }, h('span', { class: `key key-${axis}` }), ` ${label}`);
    const err = data.errors?.[axis];
    if (!f) {
      rows.push(h('tr', {}, th, h('td', { class: 'missing field-error', attrs: { colspan: '11' }, dataset: { out: `errors.${axis}`, value: err || '' }, text: `Not analysed: ${err || 'no result'}` })));
      continue;
    }
    const g = f.gm1 || {};
    const base = `fit.${axis}.gm1`;
    const nWarn = f.warnings?.length || 0;
    const relSe = fin(g.beta_per_s_se) && g.beta_per_s > 0 ? g.beta_per_s_se / g.beta_per_s : NaN;
    rows.push(h('tr', { class: f.selected ? null : 'id-none' }, th,
      outCell(`fit.${axis}.selected`, f.selected ?? '', f.selected ? (f.selected === 'gm1' ? 'first order' : 'second order') : 'none', { className: 'id-selected' }),
      outCell(`${base}.sigma_m`, g.sigma_m, sci(g.sigma_m), { className: 'emph' }),
      outCell(`${base}.sigma_m_se`, g.sigma_m_se, `\u00b1 ${sci(g.sigma_m_se, 3)}`),
      outCell(`${base}.beta_per_s`, g.beta_per_s, sci(g.beta_per_s), { className: 'emph' }),
      outCell(`${base}.beta_per_s_se`, g.beta_per_s_se, `\u00b1 ${sci(g.beta_per_s_se, 3)}`),
      outCell(`${base}.time_constant_s`, g.time_constant_s, fin(g.time_constant_s) ? `${formatSpan(g.time_constant_s)}` : DASH),
      outCell(`${base}.white_m`, g.with_white ? g.white_m : 0, g.with_white ? `${sci(g.white_m, 3)} \u00b1 ${sci(g.white_m_se, 2)}` : 'none'),
      outCell(`fit.${axis}.beta_rel_se`, relSe, fin(relSe) ? `${sci(100 * relSe, 3)} %` : DASH, { className: 'muted-num' }),
      outCell(`fit.${axis}.beta_rel_sd_bound`, f.beta_rel_sd_bound, fin(f.beta_rel_sd_bound) ? `${sci(100 * f.beta_rel_sd_bound, 3)} %` : DASH),
      outCell(`fit.${axis}.n_warnings`, nWarn, nWarn ? `\u26a0 ${nWarn}` : 'none', { className: nWarn ? 'id-warn-count' : 'muted-num' })));
  }
  const col = colHead;
  host.append(dataTable({
    className: 'spectra-table id-params', caption: 'First-order Gauss\u2013Markov fits (the paper\u2019s Table 2), with the selected model', first: 'Axis', cols: [
      col('Selected', 'The model AICc prefers (or the one asked for), when its parameters are determined'),
      col('\u03c3 (m)', 'Standard deviation of the first-order process'), col('se', 'Standard error of \u03c3'),
      col('\u03b2 (1/s)', 'Inverse time constant'), col('se', 'Standard error of \u03b2'),
      col('T = 1/\u03b2', 'Time constant'),
      col('White floor (m)', 'Standard deviation of the white-noise floor fitted with the first-order model'),
      col('se(\u03b2)/\u03b2', 'Relative standard error of \u03b2'),
      col('Cram\u00e9r\u2013Rao', 'Smallest possible sd(\u03b2\u0302)/\u03b2 from this record: \u221a(2/(\u03b2T))'),
      col('Warnings', 'Warnings of the fit (listed with each axis below)')],
    rows }));
  // The discrete models' Δt per axis (each axis' own grid interval unless one was given).
  const byDt = new Map();
  for (const [a, label] of axes) {
    const dt = data.fits?.[a]?.gm1?.discrete?.dt_s;
    if (fin(dt)) byDt.set(dt, [...(byDt.get(dt) || []), label.toLowerCase()]);
  }
  const dts = byDt.size === 1 ? `${formatSci([...byDt.keys()][0], 4)} s`
    : byDt.size ? [...byDt].map(([dt, ls]) => `${formatSci(dt, 4)} s (${ls.join(', ')})`).join(', ') : DASH;
  if (usedOptions) {
    const o = usedOptions;
    host.append(h('p', { class: 'chart-note', text: `Model ${o.fit.model}, white floor ${o.fit.white == null ? 'auto' : o.fit.white ? 'yes' : 'no'}, segment length ${o.psd?.nperseg ? formatInt(o.psd.nperseg) : 'auto'}, discrete \u0394t ${dts}, seed ${o.seed}.` }));
  }
}

/** "3.32 ± 0.26": a value with its standard error (the error left out when there is none). */
const pm = (v, se, d = 4) => (fin(v) ? `${sci(v, d)}${fin(se) ? ` \u00b1 ${sci(se, 2)}` : ''}` : DASH);

export const KIND_NAME = { gm1: 'GM1', gm1_white: 'GM1 + white', gm2: 'GM2', gm2_white: 'GM2 + white' };
const METHOD_NAME = { psd: 'PSD fit', ml: 'maximum likelihood' };

/** The selected PSD model of an axis' fit as ML's fields: { kind, sigma_m, …_se } or null. */
function psdSelected(f) {
  const g = f?.selected ? f[f.selected] : null;
  return g ? { ...g, kind: g.with_white ? `${f.selected}_white` : f.selected } : null;
}

/** ML's selected model of an axis (fits[axis].ml.selected names the order, selected_kind the variant). */
const mlSelected = (f) => (f?.ml?.selected ? f.ml[f.ml.selected] : null);

/**
 * PSD fit and maximum likelihood side by side: per axis the selected model of each (kind, σ, white
 * floor, τ_e with standard errors) and the method the axis' model comes from (the core's
 * method_used, the model the Filter view takes).
 */
export function renderMethods(host, data, axes) {
  const rows = [];
  for (const [axis, label] of axes) {
    const f = data.fits?.[axis];
    if (!f) continue;
    const used = f.method_used?.method ?? null;
    const th = h('th', { scope: 'row', attrs: { rowspan: '2' } }, h('span', { class: `key key-${axis}` }), ` ${label}`);
    for (const [method, m] of [['psd', psdSelected(f)], ['ml', mlSelected(f)]]) {
      const b = `${method}.${axis}`;
      const isUsed = used === method;
      const cells = [h('td', { text: METHOD_NAME[method] })];
      if (!m) {
        cells.push(h('td', { class: 'missing', attrs: { colspan: '4' }, dataset: { out: `${b}.kind`, value: '' }, text: method === 'ml' && !f.ml ? 'not run' : 'no model selected' }));
      } else {
        cells.push(
          outCell(`${b}.kind`, m.kind, KIND_NAME[m.kind] || m.kind),
          outCell(`${b}.sigma_m`, m.sigma_m, pm(m.sigma_m, m.sigma_m_se), { className: 'emph' }),
          outCell(`${b}.white_m`, m.kind.endsWith('_white') ? m.white_m : 0, m.kind.endsWith('_white') ? pm(m.white_m, m.white_m_se, 3) : 'none'),
          outCell(`${b}.tau_e_s`, m.tau_e_s, pm(m.tau_e_s, m.tau_e_s_se)));
        // The standard errors as hooks of their own.
        cells[2].dataset.se = String(m.sigma_m_se ?? '');
        cells[4].dataset.se = String(m.tau_e_s_se ?? '');
      }
      cells.push(h('td', { class: isUsed ? 'id-used' : 'muted-num', dataset: method === 'psd' ? { out: `method.${axis}`, value: used ?? 'none' } : {}, text: isUsed ? '\u2714 used' : '' }));
      rows.push(h('tr', { class: isUsed ? 'id-used-row' : null }, method === 'psd' ? th : null, ...cells));
    }
  }
  const col = colHead;
  host.append(dataTable({
    className: 'spectra-table id-methods', caption: 'PSD fit and maximum likelihood, side by side: each one\u2019s selected model', first: 'Axis', cols: [
      col('Method', 'The paper\u2019s PSD fit (log bins of Welch segments that never straddle a gap) or exact maximum likelihood (every sample, gaps as gaps)'),
      col('Model', 'The selected model, with or without a white floor'),
      col('\u03c3 (m)', 'Standard deviation of the correlated part, \u00b1 its standard error'),
      col('White (m)', 'Standard deviation of the white floor, \u00b1 its standard error'),
      col('\u03c4_e (s)', 'Correlation time: the first lag where the correlated part\u2019s autocorrelation falls to 1/e (1/\u03b2 for first order), \u00b1 its standard error'),
      col('Used', 'The model the Filter view takes: the PSD fit when its \u03b2 is determined, else ML when it selected a determined model')],
    rows }));
}

/** The method an axis' model comes from, stated with its reason (the core's method_used). */
function methodBlock(axis, f) {
  const mu = f.method_used || {};
  const what = mu.method ? `${METHOD_NAME[mu.method]}, ${KIND_NAME[mu.kind] || mu.kind || 'no model'}` : 'none: neither method gives a determined model';
  return h('div', { class: `id-method id-method-${mu.method ?? 'none'}`, attrs: { role: 'note' }, dataset: { out: `fit.${axis}.method_used`, value: mu.method ?? 'none', kind: mu.kind ?? '' } },
    h('p', { class: 'id-method-title' }, 'Model used: ', h('strong', { text: what })),
    h('p', { class: 'id-method-why', dataset: { out: `fit.${axis}.method_used.why`, value: mu.why?.code ?? '', code: mu.why?.code ?? '' }, text: mu.why?.message ?? '' }));
}

/** ML's own warnings (the fit's and its preferred models') as a list, or nothing. */
function mlWarnings(axis, f) {
  const ml = f.ml;
  if (!ml) return null;
  const kinds = new Set([ml.gm1?.kind, ml.gm2?.kind].filter(Boolean));
  const list = [...(ml.warnings || []), ...(ml.models || []).filter((m) => kinds.has(m.kind)).flatMap((m) => m.warnings || [])];
  if (!list.length) return null;
  return h('ul', { class: 'id-ml-warnings' }, list.map((w, i) => warningItem(w, { out: `ml.${axis}.warnings.${i}`, prefix: 'ML' })));
}

function warningsBlock(axis, f) {
  const list = f?.warnings || [];
  if (!list.length) return h('p', { class: 'id-nowarn', text: 'No warnings: the fit is determined and its assumptions are not contradicted by the data.' });
  return h('div', { class: 'id-warnings', attrs: { role: 'note', 'aria-label': `Warnings of the ${axis} fit` } },
    h('p', { class: 'id-warnings-title', text: `\u26a0 ${list.length === 1 ? 'Warning' : `${list.length} warnings`}: read before using these numbers` }),
    h('ul', {}, list.map((w, i) => warningItem(w, { out: `fit.${axis}.warnings.${i}` }))));
}

/** The card of one axis: its warnings, tables and the hosts of its charts (data-chart="psd-|sim-|acf-<axis>"). */
export function axisCard(data, axis, label, oneSided) {
  const f = data.fits?.[axis];
  const id = uniqueId('card');
  const section = h('section', { class: 'card id-axis', dataset: { axis }, attrs: { 'aria-labelledby': id } });
  const title = h('h2', { id }, h('span', { class: `key key-${axis}` }), ` ${label}`);
  section.append(title);
  if (!f) {
    section.append(h('p', { class: 'field-error', text: `This axis could not be analysed: ${data.errors?.[axis] || 'no result'}` }));
    return section;
  }
  title.append(h('span', { class: 'id-model-name', text: f.selected ? `: ${MODEL_NAME[f.selected]} selected` : ': no model could be fitted' }));
  const psdHost = h('div', { class: 'chart-host', dataset: { chart: `psd-${axis}` } });
  const simHost = h('div', { class: 'chart-host', dataset: { chart: `sim-${axis}` } });
  const acfHost = h('div', { class: 'chart-host', dataset: { chart: `acf-${axis}` } });
  const tables = modelTables(axis, f);
  section.append(
    methodBlock(axis, f),
    warningsBlock(axis, f),
    h('div', { class: 'cards-2 even inner id-axis-grid' },
      h('div', { class: 'chart-block' },
        h('h3', { class: 'chart-title' }, 'Spectrum and fits: ', h('span', { class: 'density-label', dataset: { out: `fit.${axis}.density`, value: oneSided ? 'one_sided_per_hz' : 'two_sided_per_rad_s' } })),
        psdHost),
      h('div', { class: 'id-forms' }, tables.first),
      h('div', { class: 'id-forms' }, tables.second),
      h('div', { class: 'id-forms' }, tables.ml, mlWarnings(axis, f)),
      h('div', { class: 'id-forms' }, tables.record)),
    h('h3', { class: 'subhead', text: 'The identified model simulated beside the data (Fig. 2d)' }),
    h('div', { class: 'cards-2 even inner' },
      h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title', text: `${label} error against time: real and simulated` }), simHost),
      h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title', text: 'Autocorrelation: real and simulated' }), acfHost)));
  return section;
}

/** The first-order, second-order, maximum-likelihood and record tables of one axis. */
function modelTables(axis, f) {
  const out = { first: null, second: null, ml: null, record: null };
  const g1 = f.gm1, g2 = f.gm2;
  const sel = (m) => (f.selected === m ? h('span', { class: 'badge badge-note id-badge', text: 'selected' }) : null);
  if (g1) {
    const b = `fit.${axis}.gm1`;
    const d = g1.discrete || {};
    out.first = kvTable('id-kv', ['First order (Table 1 form) ', sel('gm1')], [
      kv('S(\u03c9) = 2\u03c3\u00b2\u03b2/(\u03c9\u00b2 + \u03b2\u00b2)', h('td', { class: 'mono', text: `${sci(g1.psd_numerator)} / (\u03c9\u00b2 + ${sci(g1.psd_beta_sq)})` }), 'two-sided, m\u00b2/(rad/s)'),
      kv('G(s) = \u221a(2\u03c3\u00b2\u03b2)/(s + \u03b2)', h('td', { class: 'mono', text: `${sci(g1.tf_gain)} / (s + ${sci(g1.beta_per_s)})` })),
      kv('2\u03c3\u00b2\u03b2', outCell(`${b}.psd_numerator`, g1.psd_numerator, `${sci(g1.psd_numerator, 6)} m\u00b2/s`)),
      kv('\u03b2\u00b2', outCell(`${b}.psd_beta_sq`, g1.psd_beta_sq, `${sci(g1.psd_beta_sq, 6)} s\u207b\u00b2`)),
      kv('\u221a(2\u03c3\u00b2\u03b2)', outCell(`${b}.tf_gain`, g1.tf_gain, `${sci(g1.tf_gain, 6)} m/\u221as`)),
      kv(`\u03a8 = e^(\u2212\u03b2\u0394t), \u0394t = ${formatSci(numOrNaN(d.dt_s), 4)} s`, outCell(`${b}.discrete.psi`, d.psi, sci(d.psi, 9)), 'x(k+1) = \u03a8 x(k) + gain \u00b7 u(k), u ~ N(0, 1)'),
      kv('Gain \u03c3\u221a(1 \u2212 \u03a8\u00b2) (exact)', outCell(`${b}.discrete.gain_m`, d.gain_m, `${sci(d.gain_m, 6)} m`, { className: 'emph' }), 'stationary variance \u03c3\u00b2'),
      kv('Paper\u2019s eq. 12 gain (1/\u03b2)\u221a(2\u03c3\u00b2\u03b2)(1 \u2212 \u03a8)', outCell(`${b}.discrete.paper_eq12_gain`, d.paper_eq12_gain, `${sci(d.paper_eq12_gain, 6)} m`, { className: 'muted-num' }), 'zero-order-hold approximation: variance \u2248 \u03c3\u00b2\u0394t, not \u03c3\u00b2 (equal only at \u0394t = 1 s)'),
      kv('\u03c7\u00b2 / bins', outCell(`${b}.stats.chi2`, g1.stats?.chi2, `${sci(g1.stats?.chi2, 4)} / ${formatInt(g1.stats?.n_bins)}`), `${g1.stats?.n_params ?? ''} parameters${g1.stats?.converged === false ? ', did not converge' : ''}`),
      kv('AICc', outCell(`${b}.stats.aicc`, g1.stats?.aicc, sci(g1.stats?.aicc, 5), { className: f.selected === 'gm1' ? 'emph' : null })),
    ]);
  }
  if (g2) {
    const b = `fit.${axis}.gm2`;
    const [a2, b2, c2, d2] = g2.psd_coefficients || [];
    const [ta, tb, tc, td] = g2.tf_coefficients || [];
    const par = (key, label, unit) => {
      const v = g2[key], se = g2[`${key}_se`];
      const bad = undetermined(v, se);
      return [
        kv(label, outCell(`${b}.${key}`, v, `${sci(v)}${unit ? ` ${unit}` : ''}`, { className: bad ? 'id-undetermined' : null })),
        kv(h('span', { class: 'hint-inline', text: `se(${label})` }), outCell(`${b}.${key}_se`, se, fin(se) ? `\u00b1 ${sci(se, 3)}${bad ? ' (not determined)' : ''}` : 'not determined', { className: bad ? 'id-undetermined' : 'muted-num' })),
      ];
    };
    const poles = g2.poles_rad_s;
    out.second = kvTable('id-kv', ['Second order (eq. 9\u201310) ', sel('gm2')], [
      kv('S(\u03c9) = (a\u00b2\u03c9\u00b2 + b\u00b2)/(\u03c9\u2074 + 2\u03c9_n\u00b2(2\u03b6\u00b2\u22121)\u03c9\u00b2 + \u03c9_n\u2074)', h('td', { class: 'mono', text: `(${sci(a2)} \u03c9\u00b2${term(b2)}) / (\u03c9\u2074${term(c2)} \u03c9\u00b2${term(d2)})` })),
      kv('G(s) = (as + b)/(s\u00b2 + 2\u03b6\u03c9_n s + \u03c9_n\u00b2)', h('td', { class: 'mono', text: `(${sci(ta)} s${term(tb)}) / (s\u00b2${term(tc)} s${term(td)})` })),
      ...par('a', 'a', 'm/\u221as'), ...par('b', 'b', 'm\u00b7s^(\u22123/2)'), ...par('zeta', '\u03b6', ''), ...par('omega_n_rad_s', '\u03c9_n', 'rad/s'),
      kv('Poles', poles ? h('td', { class: 'num', dataset: { out: `${b}.poles_rad_s`, value: poles.join(',') }, text: `\u2212${sci(poles[0])}, \u2212${sci(poles[1])} rad/s` }) : h('td', { class: 'num', dataset: { out: `${b}.poles_rad_s`, value: '' }, text: 'complex pair (\u03b6 < 1)' }),
        poles ? `overdamped: two real first-order parts, time constants ${formatSpan(1 / poles[0])} and ${formatSpan(1 / poles[1])}` : 'underdamped: a resonance'),
      kv('\u03c3 of the second-order part', outCell(`${b}.sigma_m`, g2.sigma_m, `${sci(g2.sigma_m)} m`)),
      kv('White floor', outCell(`${b}.white_m`, g2.with_white ? g2.white_m : 0, g2.with_white ? `${sci(g2.white_m, 3)} m` : 'none')),
      kv('\u03c7\u00b2 / bins', outCell(`${b}.stats.chi2`, g2.stats?.chi2, `${sci(g2.stats?.chi2, 4)} / ${formatInt(g2.stats?.n_bins)}`), `${g2.stats?.n_params ?? ''} parameters${g2.stats?.converged === false ? ', did not converge' : ''}`),
      kv('AICc', outCell(`${b}.stats.aicc`, g2.stats?.aicc, sci(g2.stats?.aicc, 5), { className: f.selected === 'gm2' ? 'emph' : null }), 'lower is better; a difference below ~2 is no preference'),
    ]);
  }
  if (!g1) out.first = h('p', { class: 'missing', text: 'No first-order model could be fitted (see the warnings).' });
  if (!g2) out.second = h('p', { class: 'missing', text: 'No second-order model could be fitted (see the warnings).' });
  out.ml = mlTable(axis, f);
  out.record = kvTable('id-kv', 'Record and spectrum', [
    kv('Record length T', outCell(`fit.${axis}.record_s`, f.record_s, `${formatSpan(f.record_s)}`)),
    kv('Segments \u00d7 length', h('td', { class: 'num', dataset: { out: `fit.${axis}.n_segments`, value: String(f.spectrum?.n_segments ?? '') }, text: `${formatInt(f.spectrum?.n_segments)} \u00d7 ${formatInt(f.spectrum?.nperseg)} samples` }), `${formatInt(f.bins?.y?.length)} log-spaced bins fitted`),
    kv('Lowest frequency', h('td', { class: 'num', text: `${sci(f.spectrum?.resolution_rad_s)} rad/s` }), 'the resolution 2\u03c0/(segment length)'),
  ]);
  return out;
}

/** ML's models of one axis (per order the variant AICc prefers), the selected one marked. */
function mlTable(axis, f) {
  const ml = f.ml;
  if (!ml) return h('p', { class: 'missing', text: 'Maximum likelihood was not run.' });
  const rows = [];
  for (const m of [ml.gm1, ml.gm2].filter(Boolean)) {
    const b = `ml.${axis}.${m.kind.startsWith('gm2') ? 'gm2' : 'gm1'}`;
    const sel = ml.selected_kind === m.kind ? h('span', { class: 'badge badge-note id-badge', text: 'selected' }) : null;
    rows.push(
      kv(h('span', {}, `${KIND_NAME[m.kind]} `, sel), outCell(`${b}.kind`, m.kind, `ln L ${sci(m.log_likelihood, 6)}`), `AICc ${sci(m.aicc, 6)}`),
      kv(h('span', { class: 'hint-inline', text: '\u03c3' }), outCell(`${b}.sigma_m`, m.sigma_m, `${pm(m.sigma_m, m.sigma_m_se)} m`)),
      kv(h('span', { class: 'hint-inline', text: '\u03c4_e' }), outCell(`${b}.tau_e_s`, m.tau_e_s, `${pm(m.tau_e_s, m.tau_e_s_se)} s`)),
      m.beta_per_s != null
        ? kv(h('span', { class: 'hint-inline', text: '\u03b2' }), outCell(`${b}.beta_per_s`, m.beta_per_s, `${pm(m.beta_per_s, m.beta_per_s_se)} /s`))
        : kv(h('span', { class: 'hint-inline', text: 'poles (rad/s)' }), outCell(`${b}.poles_rad_s`, m.poles_rad_s ? m.poles_rad_s.join(',') : '', m.poles_rad_s ? `\u2212${sci(m.poles_rad_s[0], 3)}, \u2212${sci(m.poles_rad_s[1], 3)}` : `\u03b6 ${sci(m.zeta, 3)}, \u03c9_n ${sci(m.omega_n_rad_s, 3)}`)),
      kv(h('span', { class: 'hint-inline', text: 'CRB sd(\u03c4_e)/\u03c4_e' }), outCell(`${b}.cramer_rao.tau_e_rel_sd`, m.cramer_rao?.tau_e_rel_sd, `${sci(100 * (m.cramer_rao?.tau_e_rel_sd ?? NaN), 3)} %`, { className: 'muted-num' })));
  }
  rows.push(kv('Samples used / gaps', h('td', { class: 'num', text: `${formatInt(ml.n_used)} / ${formatInt(ml.n_gaps)}` }), 'gaps kept as gaps: nothing interpolated'));
  return kvTable('id-kv', 'Maximum likelihood (every sample, exact)', rows);
}

/** The velocity noise of each axis (band-limited white noise?) into `host`. */
export function renderVelocity(host, data) {
  const rows = [];
  for (const [axis, label] of AXES) {
    const v = data.velocity_noise?.[axis];
    const err = data.errors?.[`vel-${axis}`];
    if (!v && !err) continue;
    const th = h('th', { scope: 'row' }, h('span', { class: `key key-${axis}` }), ` ${label}`);
    if (!v) {
      rows.push(h('tr', {}, th, h('td', { class: 'missing', attrs: { colspan: '6' }, dataset: { out: `errors.vel-${axis}`, value: err }, text: `Not analysed: ${err}` })));
      continue;
    }
    const b = `velocity.${axis}`;
    rows.push(h('tr', {}, th,
      outCell(`${b}.sigma`, v.sigma, `${sci(v.sigma)} m/s`, { className: 'emph' }),
      outCell(`${b}.sigma_from_level`, v.sigma_from_level, `${sci(v.sigma_from_level)} m/s`),
      outCell(`${b}.slope_db_per_decade`, v.slope_db_per_decade, `${sci(v.slope_db_per_decade, 3)} dB/dec`),
      outCell(`${b}.slope_db_per_decade_se`, v.slope_db_per_decade_se, `\u00b1 ${sci(v.slope_db_per_decade_se, 3)}`),
      outCell(`${b}.flat`, String(!!v.flat), v.flat ? 'yes: band-limited white' : 'no: coloured', { className: v.flat ? 'id-flat' : 'id-notflat' }),
      outCell(`${b}.n_bins`, v.n_bins, formatInt(v.n_bins), { className: 'muted-num' })));
  }
  if (!rows.length) { host.append(h('p', { class: 'missing', text: 'This log has no velocity errors.' })); return; }
  const col = colHead;
  host.append(dataTable({
    className: 'spectra-table', caption: 'Velocity error per axis', first: 'Axis', cols: [
      col('\u03c3', 'Standard deviation of the velocity error series'),
      col('\u03c3 from the level', '\u221a(S/\u0394t) from the mean level S of the PSD: equal to \u03c3 for white noise'),
      col('PSD slope', 'Weighted slope of 10 log\u2081\u2080 S against log\u2081\u2080 \u03c9'),
      col('se', 'Standard error of the slope (inflated by the residual scatter)'),
      col('Flat?', '|slope| below 3 standard errors or 1 dB/decade'),
      col('Bins', 'Log-spaced frequency bins')],
    rows }));
}
