// The "Identification" view: first- and second-order Gauss–Markov models of the north/east/up
// position errors, fitted by the core's analyze() in the worker (Kim & Suk 2012, section 2.4,
// Tables 1–2, Fig. 2). Per axis: the log-binned PSD with its band and the fitted curves with theirs
// (the selected model in bold), the parameters in the paper's Table 2 form (σ ± se, β ± se) and
// Table 1 form (S(ω) and G(s) with numbers), the exact discrete model at Δt beside the paper's
// eq. 12 gain, χ²/AICc, the Cramér–Rao bound for β, the core's warnings, the identified model
// simulated beside the real error (Fig. 2d) with both autocorrelations; the Bode diagram of each
// selected model; the velocity noise as band-limited white noise. The table exports as CSV/JSON.
//
// Conventions (../shared/paper/NOTES.md): S(ω) two-sided per rad/s (m²·s); P(f) = 2·S(2πf) one-sided
// per Hz. The core's bins hold y = ln S (bias-corrected) and s, its sd in log units: the band is
// exp(y ± 1.96 s). The curves' bands are ±1.96 se of the fitted ln S (delta method, in the core).

import { h, clear, uniqueId } from '../ui/dom.js';
import { card, emptyState, selectField, numberField, kv, kvTable, download } from '../ui/widgets.js';
import { formatInt, formatSci, formatSpan, outCell, DASH } from '../ui/format.js';
import { XYChart, withAlpha } from '../charts/xy-chart.js';
import { TimeChart } from '../charts/time-chart.js';
import { prepareTimeSeries } from '../charts/series.js';
import { chartTheme } from '../ui/theme.js';
import { Computing } from '../ui/compute.js';

const AXES = [['north', 'North'], ['east', 'East'], ['up', 'Up']];
const MODEL_NAME = { gm1: 'first-order Gauss\u2013Markov', gm2: 'second-order Gauss\u2013Markov' };
const MIN_SAMPLES = 16;
const TWO_PI = 2 * Math.PI;
const Z95 = 1.96;
const FLOOR = 1e-12; // the smallest density the PSD chart draws (m²·s)

const f64 = (a) => (a == null ? new Float64Array(0) : a instanceof Float64Array ? a : Float64Array.from(a, (v) => (v == null ? NaN : Number(v))));
const numOrNaN = (v) => (v == null ? NaN : Number(v));
const fin = (v) => v != null && Number.isFinite(Number(v));
const sci = (v, d = 4) => formatSci(numOrNaN(v), d);

function countFinite(a) {
  let n = 0;
  if (a) for (let i = 0; i < a.length; i++) if (Number.isFinite(a[i])) n++;
  return n;
}

/** "+ 4.6 × 10⁻⁶" / "− 0.3": a signed term of a polynomial. */
const term = (v, d = 4) => (Number(v) < 0 ? ` \u2212 ${sci(-v, d)}` : ` + ${sci(v, d)}`);

/** A parameter whose standard error is missing or above its value is not determined. */
const undetermined = (v, se) => !fin(se) || Math.abs(Number(se)) > Math.abs(Number(v));

// ------------------------------------------------------------------ export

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
  ['error', (a) => a.error ?? ''],
  ['warnings', (a) => (a.fit?.warnings || []).join(' | ')],
];

function csvCell(v) {
  if (v == null) return '';
  if (typeof v === 'number') return Number.isFinite(v) ? String(v) : '';
  const s = String(v);
  return /[",\n\r]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

/** A plain copy with non-finite numbers as null (JSON has no NaN). */
function jsonable(v) {
  if (v == null) return null;
  if (typeof v === 'number') return Number.isFinite(v) ? v : null;
  if (ArrayBuffer.isView(v)) return Array.from(v, (x) => (Number.isFinite(x) ? x : null));
  if (Array.isArray(v)) return v.map(jsonable);
  if (typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, jsonable(x)]));
  return v;
}

// ------------------------------------------------------------------ the view

export function createIdentifyView(panel, ctx) {
  const { engine } = ctx;
  const job = new Computing(panel, { run: request, settle: showOutcome });
  let result = null;
  let data = null; // the worker's identify value
  let error = null;
  let usedOptions = null;
  let requestedKey = null; // the options of the last request (an input and its change event ask twice)
  let charts = [];
  let hosts = null;
  let els = null;
  let axes = []; // [key, label] with position data
  let nGrid = 0;

  const destroyCharts = () => { charts.forEach((c) => c.destroy()); charts = []; };
  const value = (id) => panel.querySelector(`#${id}`)?.value;
  const oneSided = () => value('id-density') === 'one';

  // ------------------------------------------------------------------ layout

  function render() {
    destroyCharts();
    clear(panel);
    job.reset();
    data = null; error = null; hosts = null; els = null; usedOptions = null; requestedKey = null;
    if (!result) {
      panel.append(emptyState('No log yet', 'First- and second-order Gauss\u2013Markov models of the north, east and up errors, with their uncertainties, Bode diagrams and a simulation beside the data, appear here for a log you choose or drop above, or for the synthetic sample.', ctx.loadSample));
      return;
    }
    const { summary, series } = result;
    axes = AXES.filter(([k]) => countFinite(series?.[`${k}_m`]) >= MIN_SAMPLES);
    const dt = summary.interval_s;
    if (!axes.length || !(dt > 0)) {
      panel.append(emptyState('Nothing to identify', !(dt > 0) ? 'This log has no regular sampling interval, so it has no spectrum to fit.' : `This log has fewer than ${MIN_SAMPLES} fixed epochs with errors on any axis.`));
      job.idle();
      return;
    }
    nGrid = summary.duration_s > 0 ? Math.round(summary.duration_s / dt) + 1 : summary.fixed_epochs;
    const lengths = [['auto', 'auto (\u2265 8 segments)']];
    for (let n = 256; n <= nGrid; n *= 2) lengths.push([n, `${formatInt(n)} (${formatSpan(n * dt)})`]);

    els = {
      form: h('form', { class: 'spectra-controls', attrs: { 'aria-label': 'Identification options', novalidate: true } },
        selectField('id-model', 'Model', [['auto', 'auto (AICc)'], ['gm1', 'first order'], ['gm2', 'second order']], 'auto'),
        selectField('id-white', 'White-noise floor', [['auto', 'auto (AICc)'], ['yes', 'yes'], ['no', 'no']], 'auto'),
        selectField('id-nperseg', 'Segment length (samples)', lengths, 'auto'),
        numberField('id-dtmodel', 'Discrete model \u0394t (s)', null, { placeholder: `${formatSci(dt, 4)} (the log\u2019s)`, min: '0' }),
        numberField('id-seed', 'Simulation seed', 0, { step: '1', min: '0' }),
        selectField('id-density', 'Density', [['two', 'S(\u03c9) two-sided, rad/s'], ['one', 'P(f) one-sided, Hz']], 'two')),
      status: h('p', { class: 'spectra-status', attrs: { 'aria-live': 'polite' } }),
      formError: h('p', { class: 'field-error', attrs: { 'aria-live': 'polite' } }),
    };
    els.form.addEventListener('submit', (e) => { e.preventDefault(); onControls(); });
    els.form.addEventListener('change', (e) => {
      if (e.target.name === 'id-density') { drawPsdAll(); return; }
      onControls();
    });
    els.form.addEventListener('input', (e) => { if (e.target.type === 'number') onControls(); });

    hosts = {
      table: h('div', { class: 'id-table' }),
      axes: h('div', { class: 'id-axes' }),
      bode: h('div', { class: 'cards-2 even inner' }),
      velocity: h('div', {}),
    };
    els.exports = h('div', { class: 'field-row id-export' },
      h('button', { type: 'button', class: 'btn btn-small', text: 'Download CSV', disabled: true, on: { click: () => exportCsv() } }),
      h('button', { type: 'button', class: 'btn btn-small', text: 'Download JSON', disabled: true, on: { click: () => exportJson() } }));

    panel.append(
      h('div', { class: 'result-head' },
        h('h2', { class: 'result-title', text: `Error models of ${result.meta.kind === 'sample' ? 'the synthetic sample' : result.meta.name}` }),
        h('p', { class: 'result-meta', text: `${axes.map(([, l]) => l.toLowerCase()).join(', ')} position \u00b7 sampling interval ${formatSci(dt, 4)} s \u00b7 ${formatInt(nGrid)} grid points \u00b7 fitted by the gpsnoise core in the background worker: Levenberg\u2013Marquardt on the log-binned, bias-corrected ln S of the sampled (aliased) model spectra, standard errors from the curvature, the model chosen by AICc` })),
      card('Fit options', 'The spectrum is Welch\u2019s (Hann, 50 % overlap, mean removed per segment); longer segments resolve lower frequencies, which a small \u03b2 needs, at the cost of fewer segments to average.',
        els.form, els.formError, els.status),
      card('Parameters per axis (Table 2 form)', 'First-order model S(\u03c9) = 2\u03c3\u00b2\u03b2/(\u03c9\u00b2 + \u03b2\u00b2): \u03c3 and \u03b2 with their standard errors. The Cram\u00e9r\u2013Rao bound \u221a(2/(\u03b2T)) is the smallest sd(\u03b2\u0302)/\u03b2 any estimator reaches from a record of length T; a standard error far below it is not to be believed.',
        hosts.table, els.exports),
      hosts.axes,
      card('Bode diagram of the selected models', 'G(j\u03c9) of each axis\u2019 selected model: magnitude in dB (20 log\u2081\u2080|G|) and phase in degrees. A first-order model falls at \u221220 dB/decade above \u03c9 = \u03b2, its phase going to \u221290\u00b0.', hosts.bode),
      card('Velocity noise', 'The velocity error as band-limited white noise: the weighted slope of its log PSD (0 dB/decade when white) with its standard error, and \u03c3.', hosts.velocity),
    );
    els.status.textContent = 'Identifying in the background worker\u2026';
    job.reset(['fit']);
  }

  // ------------------------------------------------------------------ controls and computing

  /** { ok, options } or { ok: false, error } */
  function readOptions() {
    const fit = { model: value('id-model') };
    const white = value('id-white');
    if (white === 'yes') fit.white = true;
    else if (white === 'no') fit.white = false;
    const dtm = value('id-dtmodel')?.trim();
    if (dtm) {
      const v = Number(dtm);
      if (!(v > 0 && Number.isFinite(v))) return { ok: false, error: 'The discrete model\u2019s \u0394t must be a positive number of seconds (or empty for the log\u2019s).' };
      fit.dt_model_s = v;
    }
    const options = { fit };
    const L = value('id-nperseg');
    if (L && L !== 'auto') options.psd = { nperseg: Number(L) };
    const seedText = value('id-seed')?.trim() || '0';
    const seed = Number(seedText);
    if (!(Number.isInteger(seed) && seed >= 0 && seed <= Number.MAX_SAFE_INTEGER)) return { ok: false, error: 'The seed must be a whole number \u2265 0.' };
    options.seed = seed;
    return { ok: true, options };
  }

  const onControls = () => job.changed('fit');

  /** Ask the worker to identify the current log with the form's options (unless just asked). */
  function request() {
    const r = readOptions();
    els.formError.textContent = r.ok ? '' : r.error;
    if (!r.ok) return false;
    const key = JSON.stringify(r.options);
    if (key === requestedKey && !error) return true;
    requestedKey = key;
    els.status.textContent = 'Identifying in the background worker\u2026';
    const options = r.options;
    job.track(engine.request('identify', { log_id: result.meta.log_id, options }, { channel: 'identify' }),
      (v) => { data = v; error = null; usedOptions = options; draw(); },
      (message) => { requestedKey = null; error = message; data = null; draw(); });
    return true;
  }

  function showOutcome() {
    if (!els) return;
    els.status.textContent = error ? `Could not identify: ${error}` : '';
    els.status.classList.toggle('field-error', !!error);
  }

  // ------------------------------------------------------------------ drawing

  function draw() {
    if (!hosts) return;
    destroyCharts();
    for (const host of Object.values(hosts)) clear(host);
    els.exports.querySelectorAll('button').forEach((b) => { b.disabled = !data; });
    if (!data) {
      hosts.table.append(h('p', { class: 'missing field-error', text: `Could not identify: ${error}` }));
      return;
    }
    // The axes the core analysed (or says why it could not).
    axes = AXES.filter(([k]) => data.fits?.[k] || data.errors?.[k]);
    renderTable();
    for (const [axis, label] of axes) hosts.axes.append(axisCard(axis, label));
    drawPsdAll();
    drawSimulations();
    drawBode();
    renderVelocity();
  }

  function renderTable() {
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
    const col = (text, title) => h('th', { scope: 'col', class: 'num', text, title });
    hosts.table.append(h('div', { class: 'table-scroll' }, h('table', { class: 'data spectra-table id-params' },
      h('caption', { text: 'First-order Gauss\u2013Markov fits (the paper\u2019s Table 2), with the selected model' }),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col', text: 'Axis' }),
        col('Selected', 'The model AICc prefers (or the one asked for), when its parameters are determined'),
        col('\u03c3 (m)', 'Standard deviation of the first-order process'), col('se', 'Standard error of \u03c3'),
        col('\u03b2 (1/s)', 'Inverse time constant'), col('se', 'Standard error of \u03b2'),
        col('T = 1/\u03b2', 'Time constant'),
        col('White floor (m)', 'Standard deviation of the white-noise floor fitted with the first-order model'),
        col('se(\u03b2)/\u03b2', 'Relative standard error of \u03b2'),
        col('Cram\u00e9r\u2013Rao', 'Smallest possible sd(\u03b2\u0302)/\u03b2 from this record: \u221a(2/(\u03b2T))'),
        col('Warnings', 'Warnings of the fit (listed with each axis below)'))),
      h('tbody', {}, rows))));
    const dts = axes.map(([a]) => data.fits?.[a]?.gm1?.discrete?.dt_s).find(fin);
    if (usedOptions) {
      const o = usedOptions;
      hosts.table.append(h('p', { class: 'chart-note', text: `Model ${o.fit.model}, white floor ${o.fit.white == null ? 'auto' : o.fit.white ? 'yes' : 'no'}, segment length ${o.psd?.nperseg ? formatInt(o.psd.nperseg) : 'auto'}, discrete \u0394t ${fin(dts) ? `${formatSci(dts, 4)} s` : DASH}, seed ${o.seed}.` }));
    }
  }

  function warningsBlock(axis, f) {
    const list = f?.warnings || [];
    if (!list.length) return h('p', { class: 'id-nowarn', text: 'No warnings: the fit is determined and its assumptions are not contradicted by the data.' });
    return h('div', { class: 'id-warnings', attrs: { role: 'note', 'aria-label': `Warnings of the ${axis} fit` } },
      h('p', { class: 'id-warnings-title', text: `\u26a0 ${list.length === 1 ? 'Warning' : `${list.length} warnings`}: read before using these numbers` }),
      h('ul', {}, list.map((w, i) => h('li', { dataset: { out: `fit.${axis}.warnings.${i}`, value: w }, text: w }))));
  }

  function axisCard(axis, label) {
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
      warningsBlock(axis, f),
      h('div', { class: 'cards-2 even inner id-axis-grid' },
        h('div', { class: 'chart-block' },
          h('h3', { class: 'chart-title' }, 'Spectrum and fits: ', h('span', { class: 'density-label', dataset: { out: `fit.${axis}.density`, value: oneSided() ? 'one_sided_per_hz' : 'two_sided_per_rad_s' } })),
          psdHost),
        h('div', { class: 'id-forms' }, tables.first),
        h('div', { class: 'id-forms' }, tables.second),
        h('div', { class: 'id-forms' }, tables.record)),
      h('h3', { class: 'subhead', text: 'The identified model simulated beside the data (Fig. 2d)' }),
      h('div', { class: 'cards-2 even inner' },
        h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title', text: `${label} error against time: real and simulated` }), simHost),
        h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title', text: 'Autocorrelation: real and simulated' }), acfHost)));
    return section;
  }

  /** The first-order, second-order and record tables of one axis: { first, second, record }. */
  function modelTables(axis, f) {
    const out = { first: null, second: null, record: null };
    const g1 = f.gm1, g2 = f.gm2;
    const sel = (m) => (f.selected === m ? h('span', { class: 'badge badge-note id-badge', text: 'selected' }) : null);
    if (g1) {
      const b = `fit.${axis}.gm1`;
      const d = g1.discrete || {};
      out.first = kvTable('id-kv', ['First order (Table 1 form) ', sel('gm1')], [
        kv('S(\u03c9) = 2\u03c3\u00b2\u03b2/(\u03c9\u00b2 + \u03b2\u00b2)', h('td', { class: 'mono', text: `${sci(g1.psd_numerator)} / (\u03c9\u00b2 + ${sci(g1.psd_beta_sq)})` }), 'two-sided, m\u00b2\u00b7s per rad/s'),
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
    out.record = kvTable('id-kv', 'Record and spectrum', [
      kv('Record length T', outCell(`fit.${axis}.record_s`, f.record_s, `${formatSpan(f.record_s)}`)),
      kv('Segments \u00d7 length', h('td', { class: 'num', text: `${formatInt(f.spectrum?.n_segments)} \u00d7 ${formatInt(f.spectrum?.nperseg)} samples` }), `${formatInt(f.bins?.y?.length)} log-spaced bins fitted`),
      kv('Lowest frequency', h('td', { class: 'num', text: `${sci(f.spectrum?.resolution_rad_s)} rad/s` }), 'the resolution 2\u03c0/(segment length)'),
    ]);
    return out;
  }

  // ------------------------------------------------------------------ PSD

  /**
   * The chart's traces, and whether something was clipped: undetermined fits have bands (and
   * sometimes curves) spanning hundreds of decades, which a log axis cannot draw (uPlot's splits
   * underflow). Everything is kept within 10⁴ of the binned PSD's range, and above FLOOR (uPlot's
   * log axis cannot draw smaller numbers; a PSD that small is a constant series): curves are cut
   * there, bands clamped to it.
   */
  function psdTraces(axis, f, theme, one) {
    const k = one ? 2 : 1; // P(f) = 2 S(2πf), away from DC (the bins and curves exclude it)
    const xs = (w) => (one ? w.map((v) => v / TWO_PI) : w);
    const traces = [];
    const bins = f.bins || {};
    const bx = f64(bins.omega_rad_s), by = f64(bins.y), bs = f64(bins.s);
    let lo = Infinity, hi = -Infinity;
    for (const v of by) if (Number.isFinite(v)) { lo = Math.min(lo, k * Math.exp(v)); hi = Math.max(hi, k * Math.exp(v)); }
    const wLo = Math.max(lo < Infinity ? lo / 1e4 : FLOOR, FLOOR), wHi = hi > FLOOR ? hi * 1e4 : FLOOR;
    traces.tiny = !(hi > FLOOR);
    traces.clipped = false;
    const cut = (a) => a.map((v) => { if (v < wLo || v > wHi) { traces.clipped = true; return NaN; } return v; });
    const clamp = (a) => a.map((v) => { if (Number.isNaN(v)) return v; if (!(v >= wLo && v <= wHi)) { traces.clipped = true; return v > wHi ? wHi : wLo; } return v; });
    if (bx.length) {
      traces.push({
        label: 'PSD, log-binned', group: 'data', color: theme[axis], style: 'points',
        x: xs(bx), y: cut(by.map((v) => k * Math.exp(v))),
        lo: clamp(by.map((v, i) => k * Math.exp(v - Z95 * bs[i]))), hi: clamp(by.map((v, i) => k * Math.exp(v + Z95 * bs[i]))),
        bandColor: withAlpha(theme[axis], 0.14),
      });
    }
    const c = f.curves || {};
    const cx = f64(c.omega_rad_s);
    for (const [m, color, name] of [['gm1', theme.cep95, 'first order'], ['gm2', theme.cep50, 'second order']]) {
      const y = f64(c[m]);
      if (!y.length || !f[m]) continue;
      const selected = f.selected === m;
      traces.push({
        label: `${name}${selected ? ' (selected)' : ''}`, group: m, color, style: selected ? 'bold' : 'dash',
        x: xs(cx), y: cut(y.map((v) => k * v)), lo: clamp(f64(c[`${m}_low`]).map((v) => k * v)), hi: clamp(f64(c[`${m}_high`]).map((v) => k * v)),
        bandColor: withAlpha(color, selected ? 0.2 : 0.08),
      });
    }
    return traces;
  }

  function drawPsdAll() {
    if (!data || !hosts) return;
    // Only the PSD charts are rebuilt (the unit switch): keep the others.
    charts = charts.filter((c) => { if (c.kind === 'psd') { c.destroy(); return false; } return true; });
    const theme = chartTheme();
    const one = oneSided();
    for (const [axis, label] of axes) {
      const f = data.fits?.[axis];
      const host = hosts.axes.querySelector(`[data-chart="psd-${axis}"]`);
      if (!f || !host) continue;
      clear(host);
      const lab = host.parentElement.querySelector('.density-label');
      lab.textContent = one ? 'P(f), one-sided, m\u00b2/Hz' : 'S(\u03c9), two-sided, m\u00b2\u00b7s per rad/s';
      lab.dataset.value = one ? 'one_sided_per_hz' : 'two_sided_per_rad_s';
      const traces = psdTraces(axis, f, theme, one);
      if (traces.tiny) {
        host.append(h('p', { class: 'missing', text: 'The spectrum is below 10\u207b\u00b9\u00b2 m\u00b2\u00b7s throughout: this error is constant to rounding (a receiver repeating one position), and there is nothing to draw on a log axis.' }));
        continue;
      }
      if (!traces.length) { host.append(h('p', { class: 'missing', text: 'No spectrum bins to show.' })); continue; }
      const c = new XYChart(host, {
        theme, traces, height: 320,
        xLabel: one ? 'f (Hz)' : '\u03c9 (rad/s)', xName: one ? 'f' : '\u03c9',
        yLabel: one ? 'P(f), one-sided (m\u00b2/Hz)' : 'S(\u03c9), two-sided (m\u00b2\u00b7s per rad/s)',
        formatX: (v) => `${formatSci(v, 4)} ${one ? 'Hz' : 'rad/s'}`, formatY: (v) => formatSci(v, 3),
        bandLabel: 'shaded: 95 % bands',
        describe: `Log-log chart of the ${label.toLowerCase()} position error's power spectral density, log-binned with its 95 % band, and the fitted first- and second-order model spectra with their 95 % bands; the selected model is drawn bold.`,
        note: `Points: the log-binned PSD (bias-corrected), shaded its 95 % band exp(y \u00b1 1.96 s); lines: the sampled model spectra fitted to them, shaded \u00b11.96 se of the fit. Bold: the selected model; dashed: the other.${traces.clipped ? ' Clipped to 10\u2074 beyond the binned PSD\u2019s range: a band (or curve) reaching the edge extends far beyond it (a parameter is not determined).' : ''}`,
      });
      c.kind = 'psd';
      charts.push(c);
    }
  }

  // ------------------------------------------------------------------ simulation

  function drawSimulations() {
    const theme = chartTheme();
    for (const [axis, label] of axes) {
      const f = data.fits?.[axis];
      const simHost = hosts.axes.querySelector(`[data-chart="sim-${axis}"]`);
      const acfHost = hosts.axes.querySelector(`[data-chart="acf-${axis}"]`);
      if (!f || !simHost) continue;
      const s = data.series?.[axis];
      if (!s || s.error) {
        simHost.append(h('p', { class: 'missing', text: `No simulation: ${s?.error || 'nothing to simulate'}.` }));
      } else {
        const prepared = prepareTimeSeries(f64(s.x), [f64(s.real), f64(s.simulated)], Infinity);
        const note = `${s.decimated ? `${formatInt(s.n)} epochs drawn as ${formatInt(s.shown)} points (minimum and maximum per bucket)` : `All ${formatInt(s.n)} epochs drawn`}; simulated by simulateModel(${s.model}, \u0394t = ${formatSci(s.dt_s, 4)} s, n = ${formatInt(s.n)}, seed ${s.seed}) with the data\u2019s gaps.`;
        const c = new NotedTimeChart(simHost, {
          theme, prepared, unit: 'm', decimals: 2, yLabel: `${label} error`, interval: s.dt_s, height: 260,
          columns: [{ label: 'real', color: theme[axis] }, { label: 'simulated', color: theme.cep95 }],
          describe: `Chart of the ${label.toLowerCase()} position error against time and of the identified ${MODEL_NAME[s.model]} model simulated over the same epochs.`,
          noteText: note,
        });
        charts.push(c);
      }
      const sim = f.simulation;
      if (!sim || !sim.lag_s || !f64(sim.lag_s).length) {
        acfHost.append(h('p', { class: 'missing', text: 'No autocorrelation (no model was selected, or the record is too short).' }));
        continue;
      }
      const x = f64(sim.lag_s);
      charts.push(new XYChart(acfHost, {
        theme, xLog: false, yLog: false, height: 260,
        traces: [
          { label: 'real', group: 'real', color: theme[axis], x, y: f64(sim.acf_data), style: 'line' },
          { label: `simulated (${sim.model}, seed ${sim.seed})`, group: 'sim', color: theme.cep95, x, y: f64(sim.acf_simulated), style: 'dash' },
        ],
        xLabel: 'Lag (s)', xName: 'lag', yLabel: 'Autocorrelation',
        formatX: (v) => `${formatSci(v, 4)} s`, formatY: (v) => formatSci(v, 3),
        describe: `Chart of the autocorrelation of the ${label.toLowerCase()} error and of its simulated model against lag.`,
      }));
      acfHost.append(kvTable('id-kv', null, [
        kv('Standard deviation, real', outCell(`sim.${axis}.sd_data`, sim.sd_data, `${sci(sim.sd_data)} m`)),
        kv('Standard deviation, simulated', outCell(`sim.${axis}.sd_simulated`, sim.sd_simulated, `${sci(sim.sd_simulated)} m`)),
        kv('Seed', outCell(`sim.${axis}.seed`, sim.seed, String(sim.seed))),
      ]));
    }
  }

  // ------------------------------------------------------------------ Bode

  function drawBode() {
    const theme = chartTheme();
    const mag = [], phase = [];
    for (const [axis, label] of axes) {
      const f = data.fits?.[axis];
      const b = f?.bode;
      const x = f64(b?.omega_rad_s);
      if (!f?.selected || !x.length) continue;
      const name = `${label} (${f.selected === 'gm1' ? 'first' : 'second'} order)`;
      mag.push({ label: name, group: axis, color: theme[axis], x, y: f64(b.magnitude_db) });
      phase.push({ label: name, group: axis, color: theme[axis], x, y: f64(b.phase_deg) });
    }
    const magHost = h('div', { class: 'chart-host', dataset: { chart: 'bode-magnitude' } });
    const phaseHost = h('div', { class: 'chart-host', dataset: { chart: 'bode-phase' } });
    hosts.bode.append(
      h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title', text: 'Magnitude |G(j\u03c9)|, dB' }), magHost),
      h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title', text: 'Phase \u2220G(j\u03c9), degrees' }), phaseHost));
    if (!mag.length) {
      for (const host of [magHost, phaseHost]) host.append(h('p', { class: 'missing', text: 'No model was selected on any axis.' }));
      return;
    }
    const common = { theme, yLog: false, height: 280, xLabel: '\u03c9 (rad/s)', xName: '\u03c9', formatX: (v) => `${formatSci(v, 4)} rad/s` };
    charts.push(new XYChart(magHost, { ...common, traces: mag, yLabel: '20 log\u2081\u2080|G| (dB)', formatY: (v) => `${formatSci(v, 4)} dB`,
      describe: 'Log-frequency chart of the magnitude in decibels of each axis\u2019 selected model transfer function.' }));
    charts.push(new XYChart(phaseHost, { ...common, traces: phase, yLabel: 'Phase (\u00b0)', formatY: (v) => `${formatSci(v, 4)}\u00b0`,
      describe: 'Log-frequency chart of the phase in degrees of each axis\u2019 selected model transfer function.' }));
  }

  // ------------------------------------------------------------------ velocity

  function renderVelocity() {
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
    if (!rows.length) { hosts.velocity.append(h('p', { class: 'missing', text: 'This log has no velocity errors.' })); return; }
    const col = (text, title) => h('th', { scope: 'col', class: 'num', text, title });
    hosts.velocity.append(h('div', { class: 'table-scroll' }, h('table', { class: 'data spectra-table' },
      h('caption', { text: 'Velocity error per axis' }),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col', text: 'Axis' }),
        col('\u03c3', 'Standard deviation of the velocity error series'),
        col('\u03c3 from the level', '\u221a(S/\u0394t) from the mean level S of the PSD: equal to \u03c3 for white noise'),
        col('PSD slope', 'Weighted slope of 10 log\u2081\u2080 S against log\u2081\u2080 \u03c9'),
        col('se', 'Standard error of the slope (inflated by the residual scatter)'),
        col('Flat?', '|slope| below 3 standard errors or 1 dB/decade'),
        col('Bins', 'Log-spaced frequency bins'))),
      h('tbody', {}, rows))));
  }

  // ------------------------------------------------------------------ export

  function exportRows() {
    return axes.map(([axis]) => ({ axis, fit: data.fits?.[axis], error: data.errors?.[axis] }));
  }

  const baseName = () => `gpsnoise-models-${(result.meta.kind === 'sample' ? 'sample' : result.meta.name).replace(/\.[^.]*$/, '').replace(/[^\w.-]+/g, '_')}`;

  function exportCsv() {
    if (!data) return;
    const lines = [CSV_COLUMNS.map(([k]) => k).join(',')];
    for (const row of exportRows()) lines.push(CSV_COLUMNS.map(([, get]) => csvCell(get(row))).join(','));
    download(`${baseName()}.csv`, 'text/csv', `${lines.join('\r\n')}\r\n`);
  }

  function exportJson() {
    if (!data) return;
    const fits = {};
    for (const { axis, fit, error: e } of exportRows()) {
      fits[axis] = fit
        ? { selected: fit.selected ?? null, gm1: fit.gm1 ?? null, gm2: fit.gm2 ?? null, warnings: fit.warnings || [], beta_rel_sd_bound: fit.beta_rel_sd_bound ?? null, record_s: fit.record_s, spectrum: fit.spectrum }
        : { error: e || 'not analysed' };
    }
    const doc = {
      source: result.meta.kind === 'sample' ? 'sample' : result.meta.name,
      convention: 'S(omega) two-sided per rad/s (m^2*s); gm1: S = 2 sigma^2 beta/(omega^2 + beta^2), G(s) = sqrt(2 sigma^2 beta)/(s + beta); gm2: G(s) = (a s + b)/(s^2 + 2 zeta omega_n s + omega_n^2)',
      core_version: result.meta.version,
      options: usedOptions,
      dt_s: data.dt_s,
      fits,
      velocity_noise: Object.fromEntries(Object.entries(data.velocity_noise || {}).map(([k, { spectrum, ...rest }]) => [k, rest])),
      errors: data.errors,
    };
    download(`${baseName()}.json`, 'application/json', `${JSON.stringify(jsonable(doc), null, 2)}\n`);
  }

  // ------------------------------------------------------------------ controller

  function rebuild() { if (data || error) draw(); }

  render();

  return {
    update(r) { result = r; render(); },
    clear() { result = null; render(); },
    refresh() { if (job.shown) rebuild(); },
    visible: (on) => job.visible(on),
  };
}

/** A TimeChart whose note says what was drawn (the worker decimated the series already). */
class NotedTimeChart extends TimeChart {
  updateNote() {
    if (this.note) this.note.textContent = this.opts.noteText || '';
  }
}
