// The Identification view's exports: the table of fits as CSV (one row per axis) and as JSON.

import { download } from '../../ui/widgets.js';
import { csvCell, jsonable } from '../../ui/export.js';

// Maximum likelihood (fits.<axis>.ml, the core's MlAxis): per model kind its parameters with their
// standard errors, AICc, and whether ML selected it.
const ML_PARAMS = {
  gm1: ['sigma_m', 'beta_per_s'], gm1_white: ['sigma_m', 'beta_per_s'],
  gm2: ['sigma_m', 'a', 'b', 'zeta', 'omega_n_rad_s'], gm2_white: ['sigma_m', 'a', 'b', 'zeta', 'omega_n_rad_s'],
};
const mlModel = (a, kind) => (a.fit?.ml?.models || []).find((m) => m.kind === kind);
const ML_COLUMNS = [
  ['ml_selected', (a) => a.fit?.ml?.selected ?? ''],
  ...Object.entries(ML_PARAMS).flatMap(([kind, params]) => [
    ...[...params, 'white_m', 'tau_e_s'].flatMap((p) => [
      [`ml_${kind}_${p}`, (a) => mlModel(a, kind)?.[p]], [`ml_${kind}_${p}_se`, (a) => mlModel(a, kind)?.[`${p}_se`]],
    ]),
    [`ml_${kind}_aicc`, (a) => mlModel(a, kind)?.aicc],
    [`ml_${kind}_selected`, (a) => (mlModel(a, kind) ? a.fit.ml.selected === kind : '')],
  ]),
];

const CSV_COLUMNS = [
  ['axis', (a) => a.axis],
  ['selected', (a) => a.fit?.selected ?? ''],
  ['gm1_sigma_m', (a) => a.fit?.gm1?.sigma_m], ['gm1_sigma_m_se', (a) => a.fit?.gm1?.sigma_m_se],
  ['gm1_beta_per_s', (a) => a.fit?.gm1?.beta_per_s], ['gm1_beta_per_s_se', (a) => a.fit?.gm1?.beta_per_s_se],
  ['gm1_time_constant_s', (a) => a.fit?.gm1?.time_constant_s],
  ['gm1_white_m', (a) => a.fit?.gm1?.white_m], ['gm1_white_m_se', (a) => a.fit?.gm1?.white_m_se], ['gm1_with_white', (a) => a.fit?.gm1?.with_white],
  ['gm1_psd_numerator', (a) => a.fit?.gm1?.psd_numerator], ['gm1_psd_beta_sq', (a) => a.fit?.gm1?.psd_beta_sq], ['gm1_tf_gain', (a) => a.fit?.gm1?.tf_gain],
  ['gm1_discrete_dt_s', (a) => a.fit?.gm1?.discrete?.dt_s], ['gm1_discrete_psi', (a) => a.fit?.gm1?.discrete?.psi],
  ['gm1_discrete_gain_m', (a) => a.fit?.gm1?.discrete?.gain_m], ['gm1_paper_eq12_gain', (a) => a.fit?.gm1?.discrete?.paper_eq12_gain],
  ['gm1_chi2', (a) => a.fit?.gm1?.stats?.chi2], ['gm1_n_bins', (a) => a.fit?.gm1?.stats?.n_bins], ['gm1_aicc', (a) => a.fit?.gm1?.stats?.aicc],
  ['gm2_a', (a) => a.fit?.gm2?.a], ['gm2_a_se', (a) => a.fit?.gm2?.a_se], ['gm2_b', (a) => a.fit?.gm2?.b], ['gm2_b_se', (a) => a.fit?.gm2?.b_se],
  ['gm2_zeta', (a) => a.fit?.gm2?.zeta], ['gm2_zeta_se', (a) => a.fit?.gm2?.zeta_se],
  ['gm2_omega_n_rad_s', (a) => a.fit?.gm2?.omega_n_rad_s], ['gm2_omega_n_rad_s_se', (a) => a.fit?.gm2?.omega_n_rad_s_se],
  ['gm2_white_m', (a) => a.fit?.gm2?.white_m], ['gm2_sigma_m', (a) => a.fit?.gm2?.sigma_m],
  ['gm2_pole_slow_rad_s', (a) => a.fit?.gm2?.poles_rad_s?.[0]], ['gm2_pole_fast_rad_s', (a) => a.fit?.gm2?.poles_rad_s?.[1]],
  ['gm2_chi2', (a) => a.fit?.gm2?.stats?.chi2], ['gm2_aicc', (a) => a.fit?.gm2?.stats?.aicc],
  ['beta_rel_sd_bound', (a) => a.fit?.beta_rel_sd_bound], ['record_s', (a) => a.fit?.record_s],
  ...ML_COLUMNS,
  ['method_used', (a) => a.fit?.method_used?.method ?? ''], ['method_used_kind', (a) => a.fit?.method_used?.kind ?? ''],
  ['method_used_why', (a) => a.fit?.method_used?.why?.code ?? ''],
  ['error', (a) => a.error ?? ''],
  ['warnings', (a) => (a.fit?.warnings || []).map((w) => w.message).join(' | ')],
];

/** The fits of `rows` ({ axis, fit, error }) as CSV, one row per axis. */
export function downloadCsv(name, rows) {
  const lines = [CSV_COLUMNS.map(([k]) => k).join(',')];
  for (const row of rows) lines.push(CSV_COLUMNS.map(([, get]) => csvCell(get(row))).join(','));
  download(`${name}.csv`, 'text/csv', `${lines.join('\r\n')}\r\n`);
}

/**
 * The fits as JSON: the source, the convention, the core's version, the options, and per axis the
 * model parameters, warnings (as the core gives them) and spectrum facts, or its error.
 */
export function downloadJson(name, { meta, options, data, rows }) {
  const fits = {};
  for (const { axis, fit, error: e } of rows) {
    fits[axis] = fit
      ? { selected: fit.selected ?? null, gm1: fit.gm1 ?? null, gm2: fit.gm2 ?? null, warnings: fit.warnings || [], beta_rel_sd_bound: fit.beta_rel_sd_bound ?? null, record_s: fit.record_s, spectrum: fit.spectrum }
      : { error: e || 'not analysed' };
  }
  const doc = {
    source: meta.kind === 'sample' ? 'sample' : meta.name,
    convention: 'S(omega) two-sided per rad/s (m^2*s); gm1: S = 2 sigma^2 beta/(omega^2 + beta^2), G(s) = sqrt(2 sigma^2 beta)/(s + beta); gm2: G(s) = (a s + b)/(s^2 + 2 zeta omega_n s + omega_n^2)',
    core_version: meta.version,
    options,
    dt_s: data.dt_s,
    fits,
    velocity_noise: Object.fromEntries(Object.entries(data.velocity_noise || {}).map(([k, { spectrum, ...rest }]) => [k, rest])),
    errors: data.errors,
  };
  download(`${name}.json`, 'application/json', `${JSON.stringify(jsonable(doc), null, 2)}\n`);
}
