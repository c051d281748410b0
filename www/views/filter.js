// The "Filter" view: the Kalman filter (the hybrid of the Teaching view, derived right) and the
// RTS smoother run on the analysed log, per axis, by the core's filterLog() in the worker on the
// log's own bytes: the raw position error, the filtered and smoothed estimates with their ±σ
// bands, the naive filter for comparison, the model used (its kind, first or second order, with
// its parameters, white floor and discrete matrices, D; identified, entered or default) with
// inputs to override it, and the RMS about the mean for static logs.
//
// filterLog(bytes, options) (src/kalman/log.rs): options { models?: { north?: { sigma_m, beta_per_s,
// white_m? } | { a, b, zeta, omega_n_rad_s, white_m? }, east?, up? }, vel_sigma_mps?: { north?, … },
// q?, reference?, ignore_checksums? } → { dt_s, errors, axes: { north|east|up: { model: { (first
// order) sigma_m, beta_per_s, dt_s, psi, v_m2, white_m? | (second order) sigma_m, a, b, zeta,
// omega_n_rad_s, dt_s, phi, q_e, c_m, white_m; source, vel_sigma_mps, d_m2_s2, vel_source,
// q_m2_s5 }, epochs, position_epochs, velocity_epochs, restarts, rms: { mean_m, raw_m,
// filtered_m, smoothed_m, naive_m }, warnings, t_s, raw_m, filtered_m, filtered_sd_m, smoothed_m,
// smoothed_sd_m, naive_m, naive_sd_m, raw_velocity_mps, velocity_mps, … } } }. The worker
// (work/kalman.js) decimates the per-epoch columns for the charts and leaves the rest as it is.

import { h, clear } from '../ui/dom.js';
import { aboutWhat, againstTruth } from '../ui/truth.js';
import { formatSci, formatInt, formatLength, outCell, DASH } from '../ui/format.js';
import { card, emptyState, numberField, warningItem, scroller } from '../ui/widgets.js';
import { math } from '../ui/math.js';
import { XYChart, withAlpha } from '../charts/xy-chart.js';
import { elapsedAxis, formatElapsed } from '../charts/time-chart.js';
import { chartTheme, kalmanColors } from '../ui/theme.js';
import { Computing } from '../ui/compute.js';
import { exportBar, fileStem, downloadCsvText, downloadJsonDoc, downloadChartPngs } from '../ui/export.js';

const AXES = [['north', 'North'], ['east', 'East'], ['up', 'Up']];
// The core's ModelSource codes (src/kalman/log.rs).
const SOURCES = { identified: 'identified from this log', ml: 'identified from this log (maximum likelihood)', given: 'entered here', table2: 'default (the paper\u2019s Table 2)' };
// Why an axis has its model, from the core's ModelSource code (src/kalman/log.rs: the PSD fit when
// its β is determined, else maximum likelihood's determined model, else Table 2).
const WHY_SOURCE = {
  identified: 'the PSD fit of this log (the paper\u2019s method; its \u03b2 is determined)',
  ml: 'maximum likelihood on this log, because the PSD fit\u2019s \u03b2 is not determined',
  given: 'the values entered below',
  table2: 'the paper\u2019s Table 2, because identification of this log failed',
};
// Warnings (codes of src/codes.rs) that say why a model may not describe the log, shown with it.
const MODEL_CODES = ['table2_used', 'gm2_preferred', 'position_held', 'receiver_moving', 'velocity_not_identified'];
// The filters the core reports it ran (AxisFilterLog.filter, kalman::Method codes).
const FILTERS = { hybrid: 'hybrid', augmented: 'augmented' };
// The drawn ±σ bands are clipped to the raw positions' range widened by this share of it on each
// side: predictions through a long gap reach kilometres and would flatten everything else.
const BAND_MARGIN = 0.25;
const RMS_LABELS = {
  mean_m: 'mean of the raw positions', raw_m: 'raw \u2212 mean', filtered_m: 'filtered \u2212 mean', smoothed_m: 'smoothed \u2212 mean', naive_m: 'naive \u2212 mean',
};
const modelD = (m) => m.d_m2_s2;
// The kind of a used model: its fields decide (the core's ErrorModel JSON), as in AxisModel's.
const kindOf = (m) => (m.zeta != null ? 'gm2' : 'gm1');
const KINDS = { gm1: 'first order', gm2: 'second order' };
// The override form's fields of each kind: [key, label, help, may be zero].
const GM_FIELDS = {
  gm1: [['sigma_m', 'σ (m)', 'Gauss\u2013Markov σ', false], ['beta_per_s', 'β (1/s)', null, false]],
  gm2: [['a', 'a', 'G(s) = (as + b)/(s² + 2ζωₙs + ωₙ²)', true], ['b', 'b', null, true], ['zeta', 'ζ', null, false], ['omega_n_rad_s', 'ω_{n} (rad/s)', null, false]],
};
const fieldId = (a, key) => `fv-${a}-${{ sigma_m: 'sigma', beta_per_s: 'beta', white_m: 'white' }[key] ?? key}`;

const num = (v) => (v == null || v === '' || !Number.isFinite(Number(v)) ? null : Number(v));

export function createFilterView(panel, ctx) {
  const { engine } = ctx;
  const job = new Computing(panel, { run: request });
  let result = null;
  let data = null;
  let charts = [];
  let els = null;

  const $ = (id) => panel.querySelector(`#${id}`);

  function destroyCharts() { charts.forEach((c) => c.destroy()); charts = []; }

  function render() {
    destroyCharts();
    clear(panel);
    job.reset();
    data = null; els = null;
    if (!result) {
      panel.append(emptyState('No log yet', 'The Kalman filter and smoother of the north, east and up positions, using the velocity, appear here for a log you choose or drop above, or for the synthetic sample.', ctx.loadSample));
      return;
    }
    if (!(result.summary?.fixed_epochs > 1)) {
      panel.append(emptyState('Nothing to filter', 'This log has fewer than two fixed epochs.'));
      job.idle();
      return;
    }
    els = {
      status: h('p', { class: 'spectra-status', attrs: { 'aria-live': 'polite' } }),
      verdict: h('div', { class: 'fv-verdict', id: 'fv-verdict' }),
      warnings: h('ul', { class: 'tv-notes' }),
      model: h('div', { class: 'fv-model' }),
      axes: h('div', { class: 'chart-stack' }),
      form: h('form', { class: 'fv-form', attrs: { 'aria-label': 'Model overrides', novalidate: true } }),
    };
    const field = (id, label, help) => numberField(id, math(label), null, { help, min: '0' });
    const kindSelect = (a) => h('div', { class: 'field' }, h('label', { attrs: { for: `fv-${a}-kind` }, text: 'Error model' }),
      h('select', { id: `fv-${a}-kind`, name: `fv-${a}-kind` },
        h('option', { value: '', text: 'the kind used' }),
        ...Object.entries(KINDS).map(([k, t]) => h('option', { value: k, text: t }))));
    els.form.append(
      h('div', { class: 'fv-grid' },
        AXES.map(([a, label]) => h('fieldset', { class: 'fv-axis' },
          h('legend', { text: label }),
          kindSelect(a),
          ...Object.entries(GM_FIELDS).flatMap(([k, fs]) => fs.map(([key, l, help]) => {
            const f = field(fieldId(a, key), l, help);
            f.dataset.kind = k;
            return f;
          })),
          field(`fv-${a}-white`, 'white (m)', 'white-noise floor'),
          field(`fv-${a}-vel`, 'σ_{vel} (m/s)', 'velocity noise'))),
        numberField('fv-q', 'q (m\u00b2/s\u2075)', null, { help: 'jerk noise PSD of the motion; 0: no jerk, one path of constant acceleration (a static receiver)', min: '0' })),
      h('div', { class: 'field-row' },
        h('button', { type: 'submit', class: 'btn btn-small', text: 'Filter with these values' }),
        h('button', { type: 'button', class: 'btn btn-small btn-quiet', id: 'fv-clear', text: 'Use the log\u2019s models' }),
        h('p', { class: 'field-error', id: 'fv-error', attrs: { 'aria-live': 'polite' } })));
    els.form.addEventListener('submit', (e) => { e.preventDefault(); onControls(); });
    els.form.addEventListener('change', (e) => { if (e.target.matches('select')) showKinds(); onControls(); });
    els.form.querySelector('#fv-clear').addEventListener('click', () => {
      for (const input of els.form.querySelectorAll('input')) input.value = '';
      onControls();
    });

    // The export: the filtered log as the core writes it (`gpsnoise filter --csv`, run again in
    // the worker with the same options), the result's figures as JSON, the charts as PNG.
    els.exports = exportBar({
      label: 'Export the filtered log',
      csv: async () => {
        const v = await engine.request('filterLogCsv', { log_id: result.meta.log_id, options: data.options_asked }, { channel: 'filter-csv' });
        if (!v?.cancelled) downloadCsvText(fileStem(result.meta, 'filter'), v);
      },
      json: () => downloadJsonDoc(fileStem(result.meta, 'filter'), { source: result.meta.kind === 'sample' ? 'sample' : result.meta.name, note: 'the per-epoch columns here are min/max-decimated for drawing; the CSV export holds every epoch', ...data, options_asked: undefined }),
      png: () => downloadChartPngs(fileStem(result.meta, 'filter'), panel),
    });
    panel.append(
      h('div', { class: 'result-head' },
        els.exports,
        h('h2', { class: 'result-title', text: `Kalman filter of ${result.meta.kind === 'sample' ? 'the synthetic sample' : result.meta.name}${againstTruth(result.summary)}` }),
        h('p', { class: 'result-meta', text: 'Per axis: the position error is the identified Gauss\u2013Markov process (first or second order, with its white-noise floor), the velocity error white; the exact augmented filter (for a first order without a white floor the hybrid, augmentation plus differencing, the paper\u2019s method derived right) and the RTS smoother over the whole log, with the naive filter beside them. Computed by the gpsnoise core\u2019s filterLog() in the background worker.' })),
      els.verdict,
      card('The model', 'What each axis is filtered with. Leave a field empty to keep the identified (or default) value; fill it to override.', els.model, els.form, els.warnings),
      els.status,
      els.axes,
    );
    job.reset(['filter']);
  }

  /** Shows the override fields of each axis' kind (chosen, else the one used). */
  function showKinds() {
    for (const [a] of AXES) {
      const k = $(`fv-${a}-kind`)?.value || kindOf(data?.axes?.[a]?.model || {});
      for (const el of els.form.querySelectorAll(`[data-kind]`)) if (el.querySelector(`[id^="fv-${a}-"]`)) el.hidden = el.dataset.kind !== k;
    }
  }

  function readOptions() {
    const o = {};
    for (const el of els.form.querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
    const bad = (id, error) => ({ ok: false, field: $(id), error });
    const read = (id) => { const s = $(id).value.trim(); if (s === '') return undefined; const v = Number(s); return v > 0 && Number.isFinite(v) ? v : NaN; };
    const readAny = (id) => { const s = $(id).value.trim(); if (s === '') return undefined; const v = Number(s); return v >= 0 && Number.isFinite(v) ? v : NaN; };
    for (const [a, label] of AXES) {
      const used = data?.axes?.[a]?.model || {};
      const vel = read(`fv-${a}-vel`), white = readAny(`fv-${a}-white`);
      if (Number.isNaN(vel)) return bad(`fv-${a}-vel`, `${label}: the velocity σ must be a positive number (m/s).`);
      if (Number.isNaN(white)) return bad(`fv-${a}-white`, `${label}: the white floor must be a number of metres, 0 or more.`);
      const filled = (k) => GM_FIELDS[k].some(([key]) => $(fieldId(a, key)).value.trim() !== '');
      const kind = $(`fv-${a}-kind`).value || (filled('gm2') ? 'gm2' : filled('gm1') ? 'gm1' : '');
      if (kind || white !== undefined) {
        const k = kind || kindOf(used);
        const m = {};
        for (const [key, l, , zero] of GM_FIELDS[k]) {
          const v = (zero ? readAny : read)(fieldId(a, key));
          const what = `${label}: ${l}`;
          if (Number.isNaN(v)) return bad(fieldId(a, key), `${what} must be a ${zero ? 'number, 0 or more' : 'positive number'}.`);
          m[key] = v ?? (kindOf(used) === k ? num(used[key]) : null);
          if (m[key] == null) return bad(fieldId(a, key), `${what} is needed for a ${KINDS[k]} model.`);
        }
        m.white_m = white ?? num(used.white_m) ?? 0;
        (o.models ??= {})[a] = m;
      }
      if (vel !== undefined) (o.vel_sigma_mps ??= {})[a] = vel;
    }
    const q = readAny('fv-q');
    if (Number.isNaN(q)) return bad('fv-q', 'q must be a number, 0 or more (m²/s⁵); 0 means no jerk: a static receiver, or one path of constant acceleration.');
    if (q !== undefined) o.q = q;
    return { ok: true, options: o };
  }

  const onControls = () => job.changed('filter');

  /** Ask the worker to filter the current log with the form's overrides. */
  function request() {
    const r = readOptions();
    $('fv-error').textContent = r.ok ? '' : r.error;
    if (!r.ok) { r.field?.setAttribute('aria-invalid', 'true'); return false; }
    els.status.textContent = 'Filtering and smoothing in the background worker\u2026';
    els.status.classList.remove('field-error');
    job.track(engine.request('filterLog', { log_id: result.meta.log_id, options: r.options }, { channel: 'filter-log' }),
      (v) => {
        data = { ...v, options_asked: r.options };
        els.status.textContent = '';
        draw();
        els.exports.enable(true);
      },
      (message) => {
        data = null;
        els.exports.enable(false);
        els.status.textContent = `Could not filter this log: ${message}`;
        els.status.classList.add('field-error');
        destroyCharts(); clear(els.axes); clear(els.model);
      });
    return true;
  }

  // ------------------------------------------------------------------ drawing

  /**
   * The notice at the top of the view when an axis' filtered or smoothed spread about the mean
   * exceeds the raw one (the core's rms): what it means, the model used, why (its ModelSource
   * and the warnings of MODEL_CODES) and the filter that ran.
   */
  function verdict(present) {
    const above = (r, k) => Number.isFinite(r?.[k]) && r[k] > r.raw_m;
    const worse = present.filter(([a]) => above(data.axes[a].rms, 'filtered_m') || above(data.axes[a].rms, 'smoothed_m'));
    if (!worse.length) return [];
    const lines = worse.map(([a, label]) => {
      const ax = data.axes[a];
      const { rms: r, model: m = {} } = ax;
      const est = [['filtered', 'filtered_m'], ['smoothed', 'smoothed_m']].filter(([, k]) => above(r, k)).map(([t, k]) => `${t} ${formatLength(r[k])}`).join(', ');
      const why = (ax.warnings || []).filter((w) => MODEL_CODES.includes(w.code));
      return h('li', { dataset: { out: `filter.${a}.worse_than_raw`, value: 'true' } },
        h('strong', { text: `${label}: ` }),
        `RMS about the mean ${est}, against ${formatLength(r.raw_m)} raw. Model: ${KINDS[kindOf(m)]}, from ${WHY_SOURCE[m.source] ?? m.source}; filter: ${FILTERS[ax.filter] ?? ax.filter}.`,
        why.length ? h('ul', {}, why.map((w) => warningItem(w))) : null);
    });
    return [h('div', { class: 'alert alert-warning', attrs: { role: 'note' } },
      h('div', { class: 'alert-body' },
        h('p', { class: 'alert-title', text: `Worse than the raw positions on ${worse.map(([, l]) => l).join(' and ')}` }),
        h('p', { text: 'The filtered estimates spread more about the mean than the raw positions do: the error model used does not describe this log (a receiver that holds its position in steps, or a failed identification replaced by a default model), so these estimates are less accurate than the raw positions. Use the raw positions, or enter a model below.' }),
        h('ul', { class: 'fv-verdict-axes' }, lines)))];
  }

  const noVelocity = (ax) => (ax.warnings || []).some((w) => w.code === 'no_velocity');

  /**
   * The ±σ band of `mid` (every column the same length) clipped for drawing to `range`, and how far
   * the unclipped band reaches: { lo, hi, bandTrue: { lo, hi } (unclipped, for the read-out), reach: [min, max], clipped }.
   */
  function clippedBand(mid, sd, [rlo, rhi]) {
    const lo = new Float64Array(mid.length), hi = new Float64Array(mid.length);
    const tlo = new Float64Array(mid.length), thi = new Float64Array(mid.length);
    let min = Infinity, max = -Infinity, clipped = false;
    for (let i = 0; i < mid.length; i++) {
      const a = mid[i] - sd[i], b = mid[i] + sd[i];
      if (a < min) min = a;
      if (b > max) max = b;
      if (a < rlo || b > rhi) clipped = true;
      tlo[i] = a; thi[i] = b;
      lo[i] = Math.min(Math.max(a, rlo), rhi);
      hi[i] = Math.min(Math.max(b, rlo), rhi);
    }
    return { lo, hi, bandTrue: { lo: tlo, hi: thi }, reach: [min, max], clipped };
  }

  function draw() {
    if (!els || !data) return;
    destroyCharts();
    clear(els.axes); clear(els.model); clear(els.warnings); clear(els.verdict);
    const present = AXES.filter(([a]) => data.axes?.[a]);
    els.verdict.append(...verdict(present));
    // The model table: per axis its kind, σ and white floor (in the unit their size reads best
    // in), its parameters and the discrete values the filter steps with.
    const mcell = (a, key, v, text) => outCell(`filter.${a}.model.${key}`, num(v), text);
    const mspan = (a, key, label, v, text) => h('span', { class: 'fv-param' }, math(label), ' = ', outCell(`filter.${a}.model.${key}`, num(v), text, { tag: 'span' }));
    const list = (v) => (Array.isArray(v) ? v.map((x) => formatSci(x, 4)).join(', ') : DASH);
    els.model.append(scroller(null, h('table', { class: 'data fv-model-table' },
      h('caption', {}, 'Models used', h('span', { class: 'visually-hidden', dataset: { out: 'filter.dt_s', value: String(data.dt_s ?? '') } })),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col', text: 'Axis' }),
        h('th', { scope: 'col', text: 'Error model' }),
        ...['σ', 'white'].map((t) => h('th', { scope: 'col', class: 'num' }, math(t))),
        h('th', { scope: 'col', text: 'Parameters' }),
        h('th', { scope: 'col', text: 'Discrete (per step Δt)' }),
        h('th', { scope: 'col', class: 'num' }, math('D (m²/s²)')),
        h('th', { scope: 'col', text: 'Source' }))),
      h('tbody', {}, present.map(([a, label]) => {
        const m = data.axes[a].model || {};
        const kind = kindOf(m);
        const vs = m.vel_source ? ` \u00b7 velocity noise ${SOURCES[m.vel_source] || m.vel_source}` : '';
        const params = kind === 'gm1'
          ? [mspan(a, 'beta_per_s', 'β', m.beta_per_s, `${formatSci(num(m.beta_per_s), 4)} /s`)]
          : [mspan(a, 'zeta', 'ζ', m.zeta, formatSci(num(m.zeta), 4)), mspan(a, 'omega_n_rad_s', 'ω_{n}', m.omega_n_rad_s, `${formatSci(num(m.omega_n_rad_s), 4)} rad/s`),
            mspan(a, 'a', 'a', m.a, formatSci(num(m.a), 4)), mspan(a, 'b', 'b', m.b, formatSci(num(m.b), 4))];
        const discrete = kind === 'gm1'
          ? [mspan(a, 'psi', 'Ψ = e^{−βΔt}', m.psi, num(m.psi) == null ? DASH : String(Number(num(m.psi).toPrecision(8)))), mspan(a, 'V', 'V', m.v_m2, `${formatSci(num(m.v_m2), 4)} m²`)]
          : [h('span', { class: 'fv-param' }, math('Φ_{e}'), ` = [${list(m.phi)}]`), h('span', { class: 'fv-param' }, math('Q_{e}'), ` = [${list(m.q_e)}]`), h('span', { class: 'fv-param', text: `c = [${list(m.c_m)}] m` })];
        return h('tr', {},
          h('th', { scope: 'row', text: label }),
          h('td', { dataset: { out: `filter.${a}.model.kind`, value: kind }, text: KINDS[kind] }),
          mcell(a, 'sigma_m', m.sigma_m, formatLength(num(m.sigma_m))),
          mcell(a, 'white_m', m.white_m ?? 0, formatLength(num(m.white_m ?? 0))),
          h('td', { class: 'fv-params' }, params),
          h('td', { class: 'fv-params' }, discrete),
          modelD(m) == null ? h('td', { class: 'missing', dataset: { out: `filter.${a}.model.D`, value: '' }, text: 'no velocity' }) : mcell(a, 'D', modelD(m), formatSci(num(modelD(m)), 4)),
          h('td', { dataset: { out: `filter.${a}.model.source`, value: String(m.source ?? '') }, text: `${SOURCES[m.source] || String(m.source ?? DASH)}${vs}` }));
      })))));
    for (const [a] of AXES) {
      const m = data.axes?.[a]?.model;
      if (!m) continue;
      const set = (id, v) => { const el = $(id); if (el) el.placeholder = v == null ? '' : String(Number(Number(v).toPrecision(4))); };
      for (const fs of Object.values(GM_FIELDS)) for (const [key] of fs) set(fieldId(a, key), num(m[key]));
      set(`fv-${a}-white`, num(m.white_m ?? 0));
      set(`fv-${a}-vel`, m.vel_sigma_mps != null ? num(m.vel_sigma_mps) : modelD(m) != null ? Math.sqrt(num(modelD(m))) : null);
      if (m.q_m2_s5 != null) set('fv-q', num(m.q_m2_s5));
      // No velocity on this axis: nothing to override.
      const vel = $(`fv-${a}-vel`);
      if (vel) { const none = modelD(m) == null && m.vel_sigma_mps == null; vel.disabled = none; if (none) vel.placeholder = 'no velocity'; }
    }
    showKinds();
    for (const [k, v] of Object.entries(data.errors || {})) els.warnings.append(h('li', { class: 'field-error', text: `${k}: ${v}` }));
    for (const [a, label] of present) (data.axes[a].warnings || []).forEach((w, i) => els.warnings.append(warningItem(w, { className: 'field-help', prefix: label, out: `filter.${a}.warnings.${i}` })));
    if (!present.length) { els.axes.append(h('p', { class: 'missing', text: 'No axis could be filtered.' })); return; }
    const theme = chartTheme();
    const colors = kalmanColors();
    for (const [a, label] of present) {
      const ax = data.axes[a];
      const s = ax.series;
      const host = h('div', { class: 'chart-host' });
      const velHost = h('div', { class: 'chart-host' });
      const counts = [
        ax.position_epochs != null ? `${formatInt(ax.position_epochs)} with a position` : null,
        ax.velocity_epochs != null ? `${formatInt(ax.velocity_epochs)} with a velocity` : null,
        ax.restarts != null ? `${formatInt(ax.restarts)} restart${ax.restarts === 1 ? '' : 's'} after gaps` : null,
      ].filter(Boolean).join(', ');
      const rms = ax.rms && typeof ax.rms === 'object' ? Object.entries(ax.rms) : [];
      els.axes.append(card(`${label} position${againstTruth(result.summary)}`, `${formatInt(ax.epochs ?? ax.n)} grid epochs${counts ? ` (${counts})` : ''}. Raw error ${aboutWhat(result.summary, 'about the reference')}, the filtered and smoothed estimates with \u00b1\u03c3 bands, and the naive filter (error treated as white).`,
        host,
        h('div', { dataset: { out: `filter.${a}.epochs`, value: String(ax.epochs ?? ax.n) }, hidden: true }),
        noVelocity(ax) ? h('p', { class: 'fv-explain', dataset: { out: `filter.${a}.no_velocity`, code: 'no_velocity' }, text: `No ${a === 'up' ? 'vertical' : 'horizontal'} velocity in this log: ${label.toLowerCase()} is filtered from its positions alone. Only q (how little the receiver may accelerate) then tells its motion from a slowly varying error, so unless q is small the filtered positions follow the raw ones.` }) : null,
        rms.length ? h('table', { class: 'data kv fv-rms' },
          h('caption', { text: 'RMS (m)' }),
          h('tbody', {}, rms.map(([k, v]) => h('tr', {},
            h('th', { scope: 'row', text: RMS_LABELS[k] || k.replace(/_/g, ' ') }),
            outCell(`filter.${a}.rms.${k}`, num(v), formatSci(num(v), 4)))))) : null,
        velHost));
      if (!s || !s.x?.length) { host.append(h('p', { class: 'missing', text: 'No epochs on this axis.' })); continue; }
      const c = s.cols;
      const filterName = `filtered (${FILTERS[ax.filter] ?? ax.filter})`;
      // The time axis as in the Log view: h:mm:ss since the first epoch.
      const span = s.x.length ? s.x[s.x.length - 1] - s.x[0] : 0;
      const time = { xLabel: 'Time since first epoch', xName: 't', xAxis: elapsedAxis(span), formatX: (v) => formatElapsed(v, 1, span) };
      // Bands clipped to the raw positions' range, widened by BAND_MARGIN on each side.
      const raw = (c.raw_m || []).filter(Number.isFinite);
      const [r0, r1] = raw.length ? [Math.min(...raw), Math.max(...raw)] : [-1, 1];
      const range = [r0 - BAND_MARGIN * Math.max(r1 - r0, 1e-3), r1 + BAND_MARGIN * Math.max(r1 - r0, 1e-3)];
      const reach = [Infinity, -Infinity];
      let clipped = false;
      const band = (mid, sd) => {
        if (!(c[mid] && c[sd])) return {};
        const b = clippedBand(c[mid], c[sd], range);
        reach[0] = Math.min(reach[0], b.reach[0]); reach[1] = Math.max(reach[1], b.reach[1]);
        clipped ||= b.clipped;
        return { lo: b.lo, hi: b.hi, bandTrue: b.bandTrue };
      };
      const traces = [];
      if (c.raw_m) traces.push({ label: 'raw', group: 'raw', color: colors.meas, x: s.x, y: c.raw_m, style: 'thin' });
      if (c.naive_m) traces.push({ label: 'naive filter', group: 'naive', color: colors.naive, x: s.x, y: c.naive_m, style: 'dash', ...band('naive_m', 'naive_sd_m'), bandColor: withAlpha(colors.naive, 0.14) });
      if (c.filtered_m) traces.push({ label: filterName, group: 'filtered', color: colors.hybrid, x: s.x, y: c.filtered_m, style: 'line', ...band('filtered_m', 'filtered_sd_m'), bandColor: withAlpha(colors.hybrid, 0.16) });
      if (c.smoothed_m) traces.push({ label: 'smoothed (RTS)', group: 'smoothed', color: colors.rts, x: s.x, y: c.smoothed_m, style: 'line', ...band('smoothed_m', 'smoothed_sd_m'), bandColor: withAlpha(colors.rts, 0.2) });
      const drawn = s.decimated ? `${formatInt(s.points)} epochs drawn as ${formatInt(s.shown)} points (smallest and largest of each bucket).` : `All ${formatInt(s.points)} epochs are drawn.`;
      const clipNote = clipped
        ? ` The \u00b1\u03c3 bands are clipped to ${formatLength(range[0])} \u2026 ${formatLength(range[1])} (the raw range widened by a quarter on each side); they really reach ${formatLength(reach[0])} \u2026 ${formatLength(reach[1])}, where the filter predicts through gaps.`
        : '';
      charts.push(new XYChart(host, {
        theme, traces, xLog: false, yLog: false, ...time, yLabel: `${label} (m)`, height: 300,
        formatY: (v) => formatSci(v, 4), bandLabel: clipped ? 'shaded: \u00b1\u03c3 (clipped)' : 'shaded: \u00b1\u03c3',
        note: drawn + clipNote,
        describe: `Chart of the ${label.toLowerCase()} position error: raw, filtered, smoothed and naive, with plus and minus one sigma bands.`,
      }));
      host.dataset.out = `filter.${a}.band_clipped`;
      host.dataset.value = clipped ? JSON.stringify({ drawn: range, reach }) : '';
      if (c.velocity_mps && c.raw_velocity_mps && c.raw_velocity_mps.some(Number.isFinite)) {
        const vband = (mid, sd) => ({ lo: c[mid].map((v, i) => v - c[sd][i]), hi: c[mid].map((v, i) => v + c[sd][i]) });
        const vt = [{ label: 'measured', group: 'raw', color: colors.meas, x: s.x, y: c.raw_velocity_mps, style: 'thin' }];
        vt.push({ label: filterName, group: 'filtered', color: colors.hybrid, x: s.x, y: c.velocity_mps, style: 'line', ...vband('velocity_mps', 'velocity_sd_mps'), bandColor: withAlpha(colors.hybrid, 0.16) });
        if (c.smoothed_velocity_mps) vt.push({ label: 'smoothed (RTS)', group: 'smoothed', color: colors.rts, x: s.x, y: c.smoothed_velocity_mps, style: 'line', ...vband('smoothed_velocity_mps', 'smoothed_velocity_sd_mps'), bandColor: withAlpha(colors.rts, 0.2) });
        velHost.append(h('h3', { class: 'chart-title', text: `${label} velocity (m/s)` }));
        charts.push(new XYChart(velHost, {
          theme, traces: vt, xLog: false, yLog: false, ...time, yLabel: `${label} velocity (m/s)`, height: 240,
          formatY: (v) => formatSci(v, 4), bandLabel: 'shaded: \u00b1\u03c3',
          describe: `Chart of the ${label.toLowerCase()} velocity: measured, filtered and smoothed, with plus and minus one sigma bands.`,
        }));
      }
    }
  }

  render();

  return {
    update(r) { result = r; render(); },
    clear() { result = null; render(); },
    refresh() { if (job.shown && data) draw(); },
    visible: (on) => job.visible(on),
  };
}
