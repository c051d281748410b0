// The "Planner" view: how long to record (Kim & Suk 2012, section 2.2–2.3), computed by the core in
// the worker. The PSD planner: SR(ω) = S''(ω)/S(ω) of the model at ω = 0 (conservative) or at its
// peak, W = √(24 ε_b/|SR|), segment length 2π/W, n_d = 1/ε_r², T_r = n_d·2π/W. Beyond the paper: the
// record length for a wanted accuracy of the fitted β itself (Cramér–Rao), with a Monte Carlo check.
// And Fig. 1 (a)–(d) redrawn from the formulas. With a log loaded, both planners start from it:
// what its runs between gaps give (n_d, ε_r, sd(β̂)/β at the bound) and how much more it needs
// (the core's planLog on each axis' grid).

import { h, clear } from '../ui/dom.js';
import { againstTruth } from '../ui/truth.js';
import { card, selectField, numberField, kv, kvTable, scroller } from '../ui/widgets.js';
import { formatInt, formatSci, formatSpan, outCell } from '../ui/format.js';
import { XYChart } from '../charts/xy-chart.js';
import { chartTheme } from '../ui/theme.js';
import { Computing } from '../ui/compute.js';
import { exportBar, fileStem, csvText, downloadCsvText, downloadJsonDoc, downloadChartPngs } from '../ui/export.js';


const AXES = [['north_m', 'North'], ['east_m', 'East'], ['up_m', 'Up']];

/** Where a plan took SR: "ω = 0" or "its peak", and why when the planner chose. */
const atText = (r) => `${r.at === 'peak' ? 'its peak' : '\u03c9 = 0'}${r.at_asked === 'largest' ? ', where |SR| is larger' : ''}`;

export function createPlannerView(panel, ctx) {
  const { engine } = ctx;
  // The paper's table and Fig. 1 once, the two planners after every change.
  const job = new Computing(panel, { run: request, dirty: ['paper', 'plans'] });
  let result = null; // the loaded log (app's run result), or null
  let figure = null;
  const last = {}; // the answers shown: plan, accuracy, monte_carlo, log (per axis), paper

  // ------------------------------------------------------------------ export

  const stem = () => fileStem(result?.meta, 'planner');
  /** The answers as rows part, axis, quantity, value (every number of each object shown). */
  function answerRows() {
    const rows = [];
    const flat = (part, axis, o, prefix = '') => {
      for (const [k, v] of Object.entries(o || {})) {
        if (v && typeof v === 'object' && !Array.isArray(v)) flat(part, axis, v, `${prefix}${k}.`);
        else if (!Array.isArray(v)) rows.push([part, axis, `${prefix}${k}`, v]);
      }
    };
    flat('psd_plan', '', last.plan);
    flat('beta_plan', '', last.accuracy);
    flat('monte_carlo', '', last.monte_carlo);
    for (const [key, r] of Object.entries(last.log || {})) flat('log', key.replace(/_m$/, ''), r);
    return rows;
  }
  /** Fig. 1's curves as rows panel, curve, x name, x, y name, y. */
  function figureRows() {
    const rows = [];
    if (!figure) return rows;
    const { a, b, c, d } = figure;
    const xy = (panel, curve, xn, xs, yn, ys) => Array.from(xs || [], (x, i) => rows.push([panel, curve, xn, x, yn, ys[i]]));
    if (a) { xy('a', 'sr_zero', 'time_constant_s', a.time_constant_s, 'sr_s2', a.sr_zero_s2); xy('a', 'sr_peak', 'time_constant_s', a.time_constant_s, 'sr_s2', a.sr_peak_s2); }
    for (const cv of b?.curves || []) xy('b', `time_constant_s=${cv.time_constant_s}`, 'eps_b', b.eps_b, 'record_s', cv.record_s);
    if (c) { xy('c', 'sr_zero', 'zeta', c.zeta, 'sr_s2', c.sr_zero_s2); xy('c', 'sr_peak', 'zeta', c.zeta, 'sr_s2', c.sr_peak_s2); }
    for (const cv of d?.curves || []) xy('d', `zeta=${cv.zeta}`, 'eps_b', d.eps_b, 'record_s', cv.record_s);
    return rows;
  }
  const exports = exportBar({
    label: 'Export',
    csv: () => {
      downloadCsvText(`${stem()}-answers`, csvText(['part', 'axis', 'quantity', 'value'], answerRows()));
      downloadCsvText(`${stem()}-figure1`, csvText(['panel', 'curve', 'x_name', 'x', 'y_name', 'y'], figureRows()));
    },
    json: () => downloadJsonDoc(stem(), { source: result ? (result.meta.kind === 'sample' ? 'sample' : result.meta.name) : null, ...last, figure }),
    png: () => downloadChartPngs(stem(), panel),
  });
  let figCharts = [];

  const $ = (id) => panel.querySelector(`#${id}`);
  const num = (id) => { const v = $(id)?.value.trim(); return v === '' || v == null ? null : Number(v); };

  // ------------------------------------------------------------------ layout

  const planForm = h('form', { class: 'planner-form', attrs: { 'aria-label': 'PSD planner', novalidate: true } },
    selectField('pl-model', 'Model', [['gm1', 'First-order Gauss\u2013Markov'], ['gm2', 'Second-order (eq. 9)']], 'gm1'),
    h('div', { class: 'pl-gm1 field-group' },
      selectField('pl-given', 'Given as', [['beta', '\u03b2 (1/s)'], ['tc', 'time constant T (s)']], 'beta'),
      numberField('pl-beta', '\u03b2 (1/s)', 0.002, { min: '0' }),
      numberField('pl-tc', 'Time constant T (s)', 500, { min: '0' })),
    h('div', { class: 'pl-gm2 field-group', hidden: true },
      numberField('pl-zeta', 'Damping ratio \u03b6', 0.5, { min: '0' }),
      numberField('pl-wn', '\u03c9_n (rad/s)', 0.01, { min: '0' }),
      numberField('pl-a', 'a', null, { help: 'optional' }),
      numberField('pl-b', 'b', null, { help: 'optional' })),
    h('div', { class: 'field-group' },
      numberField('pl-epsb', 'Bias error \u03b5_b', 0.01, { min: '0' }),
      numberField('pl-epsr', 'Random error \u03b5_r', 0.2, { min: '0' }),
      selectField('pl-at', 'SR taken at', [['largest', 'where |SR| is larger (conservative)'], ['zero', '\u03c9 = 0'], ['peak', 'the peak of SR (the paper\u2019s)']], 'largest')),
    h('p', { class: 'field-error', id: 'pl-error', attrs: { 'aria-live': 'polite' } }));
  const planOut = h('div', { class: 'planner-out' });

  const accForm = h('form', { class: 'planner-form', attrs: { 'aria-label': '\u03b2 accuracy planner', novalidate: true } },
    h('div', { class: 'field-group' },
      numberField('pa-beta', '\u03b2 (1/s)', 0.002, { min: '0' }),
      numberField('pa-acc', 'Wanted sd(\u03b2\u0302)/\u03b2 (%)', 10, { min: '0' }),
      numberField('pa-dt', 'Sampling interval (s)', 1, { min: '0' })),
    h('div', { class: 'field-group' },
      selectField('pa-runs', 'Monte Carlo runs', [[50, '50'], [100, '100'], [200, '200'], [400, '400']], 100),
      numberField('pa-seed', 'Seed', 1, { step: '1', min: '0' })),
    h('div', { class: 'field-row' },
      h('button', { type: 'button', class: 'btn btn-small', id: 'pa-mc', text: 'Run the Monte Carlo check', on: { click: () => runMonteCarlo() } })),
    h('p', { class: 'field-error', id: 'pa-error', attrs: { 'aria-live': 'polite' } }));
  const accOut = h('div', { class: 'planner-out' });
  const mcOut = h('div', { class: 'planner-out', attrs: { 'aria-live': 'polite' } });

  const paperOut = h('div', { class: 'planner-out' });
  const logOut = h('div', { class: 'planner-out', attrs: { 'aria-live': 'polite' } });
  const logCard = card('This log', 'What the loaded log already gives the two planners below, per axis, with their \u03b5_b, \u03b5_r and wanted accuracy: its runs between gaps cut into whole segments of the PSD planner\u2019s length (a segment never straddles a gap), the relative random error \u03b5_r = 1/\u221an_d they give, the bound on sd(\u03b2\u0302)/\u03b2 for the samples present, and how much more record each answer needs. \u03b2 is the log\u2019s first-order fit (as Identification fits it).', logOut);
  logCard.hidden = true;
  const figHosts = Object.fromEntries(['a', 'b', 'c', 'd'].map((k) => [k, h('div', { class: 'chart-host', dataset: { chart: `fig1${k}` } })]));
  const figTitles = {
    a: h('h3', { class: 'chart-title', text: '(a) First order: SR against time constant' }),
    b: h('h3', { class: 'chart-title', text: '(b) First order: record length against \u03b5_b' }),
    c: h('h3', { class: 'chart-title', text: '(c) Second order: SR against damping ratio' }),
    d: h('h3', { class: 'chart-title', text: '(d) Second order: record length against \u03b5_b' }),
  };

  panel.append(
    h('div', { class: 'result-head' },
      exports,
      h('h2', { class: 'result-title', text: 'How long to record' }),
      h('p', { class: 'result-meta', text: 'The planner of Kim & Suk (2012), section 2.2\u20132.3, computed by the gpsnoise core in the background worker; and the record length a fitted \u03b2 needs, which the paper does not give.' })),
    logCard,
    h('div', { class: 'cards-2 even' },
      card('PSD planner', 'Record length for a PSD estimate with relative bias \u03b5_b (resolution, eq. 4) and relative random error \u03b5_r (averaging, eq. 5). SR(\u03c9) = S\u2033(\u03c9)/S(\u03c9) of the model. |SR| is largest at \u03c9 = 0 for a first-order model; for an underdamped second order it can be far larger at the peak. \u201cWhere |SR| is larger\u201d takes whichever needs the longer record.', planForm, planOut),
      card('Accuracy of the fitted \u03b2', 'What a model fit needs: the record length T for a wanted relative standard deviation of \u03b2\u0302, from the Cram\u00e9r\u2013Rao bound sd(\u03b2\u0302)/\u03b2 \u2265 \u221a(2/(\u03b2T)); the Monte Carlo check simulates first-order series of that length and fits \u03b2 to each.', accForm, accOut, mcOut)),
    card('The paper\u2019s \u201cn_d = 25, T_r = 45 min\u201d', null,
      h('p', { class: 'prose', text: 'For \u03b5_b = 0.01 and \u03b5_r = 0.2 the paper states n_d = 25 and a record of 45 minutes. n_d = 1/\u03b5_r\u00b2 = 25 is right, but 45 minutes does not follow from its own formulas with the \u03b2 of its Table 2: a segment must resolve the spectrum near \u03c9 = 0, which for \u03b2 \u2248 0.002 /s takes hours, and 25 of them take well over a day. Here is what the formulas give:' }),
      paperOut,
      h('p', { class: 'prose', text: 'And a planner for the PSD is not a planner for the model. \u03b5_b and \u03b5_r bound the error of the spectrum at one frequency; the spread of a fitted \u03b2 depends on how many correlation times the record holds, roughly sd(\u03b2\u0302)/\u03b2 \u2248 \u221a(2/(\u03b2T)). With \u03b2 \u2248 0.002 /s a 10 % sd needs more than a day of static data \u2014 use the \u03b2-accuracy planner above for that question.' })),
    card('Fig. 1, redrawn from the formulas', 'Kim & Suk (2012), Fig. 1 (a)\u2013(d), computed by the core\u2019s planFigure(). Log axes; SR of the first-order model is negative at \u03c9 = 0 (\u22122T\u00b2), so |SR| is drawn.',
      h('div', { class: 'cards-2 even inner' },
        h('div', { class: 'chart-block' }, figTitles.a, figHosts.a),
        h('div', { class: 'chart-block' }, figTitles.b, figHosts.b),
        h('div', { class: 'chart-block' }, figTitles.c, figHosts.c),
        h('div', { class: 'chart-block' }, figTitles.d, figHosts.d))),
  );

  // ------------------------------------------------------------------ inputs

  function syncFields() {
    const gm2 = $('pl-model').value === 'gm2';
    panel.querySelector('.pl-gm1').hidden = gm2;
    panel.querySelector('.pl-gm2').hidden = !gm2;
    const tc = $('pl-given').value === 'tc';
    $('pl-beta').closest('.field').hidden = tc;
    $('pl-tc').closest('.field').hidden = !tc;
  }
  syncFields();

  /** { ok, options } or { ok: false, error, field } */
  function readPlan() {
    const bad = (id, what) => ({ ok: false, field: $(id), error: what });
    const pos = (id) => { const v = num(id); return Number.isFinite(v) && v > 0 ? v : null; };
    const o = { model: $('pl-model').value, at: $('pl-at').value };
    if (o.model === 'gm1') {
      if ($('pl-given').value === 'tc') { o.time_constant_s = pos('pl-tc'); if (o.time_constant_s == null) return bad('pl-tc', 'The time constant must be a positive number of seconds.'); }
      else { o.beta_per_s = pos('pl-beta'); if (o.beta_per_s == null) return bad('pl-beta', '\u03b2 must be a positive number (per second).'); }
    } else {
      o.zeta = pos('pl-zeta'); if (o.zeta == null) return bad('pl-zeta', '\u03b6 must be a positive number.');
      o.omega_n_rad_s = pos('pl-wn'); if (o.omega_n_rad_s == null) return bad('pl-wn', '\u03c9_n must be a positive number (rad/s).');
      for (const [id, key] of [['pl-a', 'a'], ['pl-b', 'b']]) {
        const v = num(id);
        if (v == null) continue;
        if (!Number.isFinite(v)) return bad(id, `${key} must be a number or empty.`);
        o[key] = v;
      }
    }
    o.eps_b = pos('pl-epsb'); if (o.eps_b == null || o.eps_b >= 1) return bad('pl-epsb', '\u03b5_b must be between 0 and 1.');
    o.eps_r = pos('pl-epsr'); if (o.eps_r == null || o.eps_r >= 1) return bad('pl-epsr', '\u03b5_r must be between 0 and 1.');
    return { ok: true, options: o };
  }

  function readAccuracy() {
    const bad = (id, what) => ({ ok: false, field: $(id), error: what });
    const beta = num('pa-beta'), acc = num('pa-acc'), dt = num('pa-dt');
    if (!(beta > 0)) return bad('pa-beta', '\u03b2 must be a positive number (per second).');
    if (!(acc > 0 && acc < 100)) return bad('pa-acc', 'The wanted accuracy must be a percentage between 0 and 100.');
    if (!(dt > 0)) return bad('pa-dt', 'The sampling interval must be a positive number of seconds.');
    return { ok: true, options: { model: 'gm1', beta_per_s: beta, beta_accuracy: acc / 100, dt_s: dt } };
  }

  function showError(id, r) {
    for (const el of (id === 'pl-error' ? planForm : accForm).querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
    $(id).textContent = r.ok ? '' : r.error;
    if (!r.ok) r.field?.setAttribute('aria-invalid', 'true');
  }

  /** One β for both planners: typing β (or T) in one sets the other's. */
  function linkBeta(name) {
    const beta = name === 'pl-tc' ? 1 / num('pl-tc') : num(name);
    if (!(beta > 0 && Number.isFinite(beta))) return;
    const text = String(Number(beta.toPrecision(6)));
    if (name !== 'pa-beta') $('pa-beta').value = text;
    if (name !== 'pl-beta') $('pl-beta').value = text;
    if (name !== 'pl-tc') $('pl-tc').value = String(Number((1 / beta).toPrecision(6)));
  }

  function onInput(e) {
    if (e.target.name === 'pl-model' || e.target.name === 'pl-given') syncFields();
    if (['pl-beta', 'pl-tc', 'pa-beta'].includes(e.target.name)) linkBeta(e.target.name);
    job.changed('plans');
  }
  for (const f of [planForm, accForm]) {
    f.addEventListener('input', onInput);
    f.addEventListener('change', onInput);
    f.addEventListener('submit', (e) => { e.preventDefault(); onInput(e); });
  }

  // ------------------------------------------------------------------ computing

  function request(parts) {
    if (parts.has('paper')) requestPaper();
    return parts.has('plans') ? requestPlans() : true;
  }

  /** The log's plans per position axis, with the forms' ε_b, ε_r, SR point and wanted accuracy. */
  function requestLog(p, a) {
    clear(logOut);
    if (!result) return;
    if (!p.ok || !a.ok) { logOut.append(h('p', { class: 'missing', text: 'Correct the planners\u2019 inputs below to plan from this log.' })); return; }
    const options = { eps_b: p.options.eps_b, eps_r: p.options.eps_r, at: p.options.at, beta_accuracy: a.options.beta_accuracy };
    logOut.append(h('p', { class: 'chart-note', text: 'Fitting each axis in the background worker\u2026' }));
    job.track(engine.request('planLog', { log_id: result.meta.log_id, axes: AXES.map(([key]) => key), options }, { channel: 'planner-log' }), renderLog,
      (m) => { clear(logOut); logOut.append(h('p', { class: 'field-error', text: `Could not plan from this log: ${m}` })); });
  }

  /** Both planners from their forms; false when a form is invalid. */
  function requestPlans() {
    const p = readPlan();
    showError('pl-error', p);
    if (p.ok) {
      job.track(engine.request('plan', { options: p.options }, { channel: 'planner-plan' }), renderPlan,
        (m) => { clear(planOut); planOut.append(h('p', { class: 'field-error', text: `Could not plan: ${m}` })); });
    } else clear(planOut);
    const a = readAccuracy();
    showError('pa-error', a);
    if (a.ok) {
      job.track(engine.request('plan', { options: a.options }, { channel: 'planner-accuracy' }), renderAccuracy,
        (m) => { clear(accOut); accOut.append(h('p', { class: 'field-error', text: `Could not plan: ${m}` })); });
    } else clear(accOut);
    requestLog(p, a);
    return p.ok && a.ok;
  }

  /** The paper's Table 2 plans and Fig. 1. */
  function requestPaper() {
    // The paper's Table 2 is the core's (wasm table2(), handed over when the worker is ready).
    const table = engine.ready.then(({ table2 }) => [['North', table2.north], ['East', table2.east], ['Up', table2.up]].map(([axis, m]) => [axis, m.beta_per_s]));
    const ask = table.then((t2) => {
      const opts = [];
      for (const at of ['zero', 'peak']) for (const [, beta] of t2) opts.push({ model: 'gm1', beta_per_s: beta, eps_b: 0.01, eps_r: 0.2, at });
      return Promise.all([t2, engine.request('plan', { options: opts }, { channel: 'planner-paper' })]);
    });
    job.track(ask.then(([t2, v]) => (v?.cancelled ? v : { t2, v })), ({ t2, v }) => renderPaper(v, t2),
      (m) => { clear(paperOut); paperOut.append(h('p', { class: 'field-error', text: `Could not compute: ${m}` })); });
    job.track(engine.request('planFigure', { options: {} }, { channel: 'planner-figure' }), (v) => { figure = v; drawFigure(); },
      (m) => { for (const host of Object.values(figHosts)) { clear(host); host.append(h('p', { class: 'field-error', text: `Could not compute: ${m}` })); } });
  }

  function runMonteCarlo() {
    const a = readAccuracy();
    showError('pa-error', a);
    if (!a.ok) return;
    const btn = $('pa-mc');
    btn.disabled = true;
    clear(mcOut);
    mcOut.append(h('p', { class: 'chart-note', text: 'Simulating and fitting in the background worker\u2026' }));
    // The record length comes from the bound for the wanted accuracy.
    const go = async () => {
      const plan = await engine.request('plan', { options: a.options }, { channel: 'planner-mc-plan' });
      if (plan?.cancelled) return { cancelled: true };
      const options = { beta_per_s: a.options.beta_per_s, dt_s: a.options.dt_s, record_s: plan.record_s, runs: Number($('pa-runs').value), seed: Math.max(0, Math.floor(num('pa-seed') ?? 1)) };
      const mc = await engine.request('planMonteCarlo', { options }, { channel: 'planner-mc' });
      return mc?.cancelled ? mc : { mc, plan, options };
    };
    job.track(go(), renderMonteCarlo, (m) => { clear(mcOut); mcOut.append(h('p', { class: 'field-error', text: `The Monte Carlo check failed: ${m}` })); })
      .finally(() => { btn.disabled = false; });
  }

  // ------------------------------------------------------------------ output

  function renderPlan(r) {
    clear(planOut);
    last.plan = r;
    exports.enable(true);
    const seg = r.segment_s;
    planOut.append(kvTable('planner-table', `${r.model === 'gm2' ? 'Second' : 'First'}-order model, SR at ${atText(r)}`, [
      kv('\u03c9 at which SR is taken', outCell('plan.omega_at_rad_s', r.omega_at_rad_s, `${formatSci(r.omega_at_rad_s, 4)} rad/s`)),
      kv('SR(\u03c9)', outCell('plan.sr_s2', r.sr_s2, `${formatSci(r.sr_s2, 4)} s\u00b2`), 'S\u2033(\u03c9)/S(\u03c9)'),
      kv('Resolution W', outCell('plan.W_rad_s', r.W_rad_s, `${formatSci(r.W_rad_s, 4)} rad/s`), '\u221a(24 \u03b5_b/|SR|)'),
      kv('Segment length', outCell('plan.segment_s', seg, `${formatSpan(seg)} (${formatSci(seg, 5)} s)`), '2\u03c0/W'),
      kv('Segments n_d', outCell('plan.n_segments', r.n_segments, formatSci(r.n_segments, 4)), '1/\u03b5_r\u00b2'),
      kv('Record length T_r', outCell('plan.record_s', r.record_s, `${formatSpan(r.record_s)} (${formatSci(r.record_s, 5)} s)`, { className: 'emph' }), 'n_d \u00b7 2\u03c0/W'),
    ]));
  }

  function renderLog(v) {
    clear(logOut);
    last.log = v?.results;
    const res = v?.results || {};
    const cols = AXES.filter(([key]) => res[key]);
    if (!cols.length) { logOut.append(h('p', { class: 'missing', text: 'This log has no position axis to plan from.' })); return; }
    const cell = (key, field, text, opts) => {
      const r = res[key];
      if (r.error || r.empty) return h('td', { class: 'missing', text: r.error || `${formatInt(r.samples)} samples: too few` });
      return outCell(`log.${key}.${field}`, field.split('.').reduce((o, k) => o?.[k], r), text(r), opts);
    };
    const row = (label, hint, field, text, opts) => h('tr', {}, h('th', { scope: 'row' }, label, hint ? h('span', { class: 'hint', text: hint }) : null), cols.map(([key]) => cell(key, field, text, opts)));
    const any = Object.values(res).find((r) => r && r.psd);
    const wantR = any?.psd.eps_r, wantA = any?.beta.beta_accuracy;
    const betaText = (r) => `${formatSci(r.beta_per_s, 3)} /s${r.beta_per_s_se != null ? ` \u00b1 ${formatSci(r.beta_per_s_se, 2)}` : ''}${r.beta_source === 'fitted_undetermined' ? ' (not determined by this log)' : ''}`;
    logOut.append(scroller(null, h('table', { class: 'data planner-log' },
      h('caption', { text: `The loaded log with \u03b5_b = ${any?.psd.eps_b ?? '\u2014'}, \u03b5_r = ${wantR ?? '\u2014'}, wanted sd(\u03b2\u0302)/\u03b2 = ${wantA == null ? '\u2014' : `${formatSci(100 * wantA, 3)} %`}` }),
      h('thead', {}, h('tr', {}, h('th', { scope: 'col', text: '' }), cols.map(([, label]) => h('th', { scope: 'col', class: 'num', text: label })))),
      h('tbody', {},
        row('\u03b2', 'first-order fit of the axis', 'beta_per_s', betaText),
        row('Record present', 'samples \u00d7 \u0394t', 'present_s', (r) => formatSpan(r.present_s)),
        row('Runs between gaps', null, 'n_runs', (r) => formatInt(r.n_runs)),
        row('Longest run', null, 'longest_run_s', (r) => formatSpan(r.longest_run_s)),
        row('Segment 2\u03c0/W', `SR at the point chosen`, 'psd.segment_s', (r) => `${formatSpan(r.psd.segment_s)}, at ${atText(r.psd)}`),
        row('This log gives n_d', 'whole segments in its runs', 'n_segments_log', (r) => formatInt(r.n_segments_log), { className: 'emph' }),
        row('\u2026 so \u03b5_r', '1/\u221an_d', 'eps_r_log', (r) => (Number.isFinite(r.eps_r_log) ? formatSci(r.eps_r_log, 3) : 'no whole segment')),
        row(`More for \u03b5_r = ${wantR ?? '\u2014'}`, 'the missing segments, each without gaps', 'more_gap_free_s', (r) => (r.more_gap_free_s > 0 ? `${formatSpan(r.more_gap_free_s)} without gaps` : 'none: enough'), { className: 'emph' }),
        row('sd(\u03b2\u0302)/\u03b2 now', 'Cram\u00e9r\u2013Rao for the samples present (first order, no white floor: optimistic)', 'beta_rel_sd_bound', (r) => `\u2265 ${formatSci(100 * r.beta_rel_sd_bound, 3)} %`),
        row(`More for sd(\u03b2\u0302)/\u03b2 = ${wantA == null ? '\u2014' : `${formatSci(100 * wantA, 3)} %`}`, null, 'beta_more_s', (r) => (r.beta_more_s > 0 ? formatSpan(r.beta_more_s) : 'none: enough'), { className: 'emph' }),
      ))),
    h('div', { class: 'field-row' }, cols.filter(([key]) => res[key]?.beta_per_s > 0).map(([key, label]) => h('button', {
      type: 'button', class: 'btn btn-small', text: `Plan with the ${label.toLowerCase()} \u03b2`,
      on: { click: () => useBeta(res[key].beta_per_s, res[key].dt_s) },
    }))));
  }

  /** The planners' forms take a log's β (and its interval for the β planner). */
  function useBeta(beta, dt) {
    $('pl-model').value = 'gm1';
    $('pl-given').value = 'beta';
    $('pl-beta').value = String(Number(beta.toPrecision(6)));
    linkBeta('pl-beta');
    $('pa-dt').value = String(dt);
    syncFields();
    job.changed('plans');
  }

  function renderAccuracy(r) {
    clear(accOut);
    last.accuracy = r;
    accOut.append(kvTable('planner-table', 'Record length for the wanted accuracy of \u03b2\u0302', [
      kv('Wanted sd(\u03b2\u0302)/\u03b2', outCell('accuracy.beta_accuracy', r.beta_accuracy, `${formatSci(100 * r.beta_accuracy, 3)} %`)),
      kv('Record length', outCell('accuracy.record_s', r.record_s, `${formatSpan(r.record_s)} (${formatSci(r.record_s, 5)} s)`, { className: 'emph' }), `Cram\u00e9r\u2013Rao for samples \u0394t = ${formatSci(r.dt_s, 3)} s apart: T = N\u0394t, N = (1 \u2212 \u03a8\u00b2)/(F \u03a8 \u03b2\u0394t)\u00b2, \u03a8 = e^\u2212\u03b2\u0394t, F the wanted sd`),
      kv('Samples N', outCell('accuracy.n_samples', r.n_samples, formatInt(r.n_samples))),
      kv('As \u0394t \u2192 0', outCell('accuracy.record_s_continuous', r.record_s_continuous, `${formatSpan(r.record_s_continuous)} (${formatSci(r.record_s_continuous, 5)} s)`), 'T = 2/(\u03b2F\u00b2): the limit of the row above'),
      kv('Time constants in the record', outCell('accuracy.record_time_constants', r.record_time_constants, formatSci(r.record_time_constants, 3)), '\u03b2T'),
      kv('Bound', outCell('accuracy.bound', r.bound, r.bound === 'cramer_rao' ? 'Cram\u00e9r\u2013Rao (no estimator does better on average)' : String(r.bound ?? ''))),
    ]));
  }

  function renderMonteCarlo(v) {
    clear(mcOut);
    const { mc, plan } = v;
    last.monte_carlo = mc;
    mcOut.append(kvTable('planner-table', `Monte Carlo check: ${formatInt(mc.runs)} simulated records of ${formatSpan(plan.record_s)}`, [
      kv('sd(\u03b2\u0302)/\u03b2, Monte Carlo', outCell('mc.rel_sd', mc.rel_sd, formatSci(mc.rel_sd, 3), { className: 'emph' })),
      kv('its 95 % interval', outCell('mc.rel_sd_ci', mc.rel_sd_ci_low, `${formatSci(mc.rel_sd_ci_low, 3)} \u2013 ${formatSci(mc.rel_sd_ci_high, 3)}`)),
      kv('Cram\u00e9r\u2013Rao bound', outCell('mc.bound_rel_sd', mc.bound_rel_sd, formatSci(mc.bound_rel_sd, 3))),
      kv('Runs', outCell('mc.runs', mc.runs, formatInt(mc.runs))),
    ]),
    h('p', { class: 'chart-note', text: mc.rel_sd_ci_low <= mc.bound_rel_sd && mc.bound_rel_sd <= mc.rel_sd_ci_high
      ? 'The bound lies inside the Monte Carlo interval: the fit reaches it at this record length.'
      : mc.bound_rel_sd < mc.rel_sd_ci_low
        ? 'The Monte Carlo spread is above the bound: the fit does worse than the bound at this record length (the bound is asymptotic; short records need more).'
        : 'The Monte Carlo spread is below the bound, beyond its interval: check the runs and the seed (the bound is asymptotic).' }));
  }

  /** The plans of `list` for Table 2's axes `t2` ([axis, β]), at ω = 0 then at the peak. */
  function renderPaper(list, t2) {
    clear(paperOut);
    const rows = [];
    list.forEach((r, i) => {
      const at = i < t2.length ? 'zero' : 'peak';
      const [axis, beta] = t2[i % t2.length];
      const base = `paper.${at}.${axis.toLowerCase()}`;
      if (!r || r.error) { rows.push(h('tr', {}, h('th', { scope: 'row', text: axis }), h('td', { class: 'missing', attrs: { colspan: '5' }, text: r?.error || 'not computed' }))); return; }
      rows.push(h('tr', {},
        h('th', { scope: 'row', text: `${axis}, \u03b2 = ${beta} /s` }),
        h('td', { text: at === 'zero' ? '\u03c9 = 0' : 'peak' }),
        outCell(`${base}.segment_s`, r.segment_s, formatSpan(r.segment_s)),
        outCell(`${base}.n_segments`, r.n_segments, formatSci(r.n_segments, 3)),
        outCell(`${base}.record_s`, r.record_s, formatSpan(r.record_s), { className: 'emph' }),
        outCell(`${base}.ratio`, r.record_s / 2700, `${formatSci(r.record_s / 2700, 3)}\u00d7`)));
    });
    paperOut.append(scroller(null, h('table', { class: 'data' },
      h('caption', { text: 'First-order model with Table 2\u2019s \u03b2, \u03b5_b = 0.01, \u03b5_r = 0.2' }),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col', text: 'Axis' }), h('th', { scope: 'col', text: 'SR at' }),
        h('th', { scope: 'col', class: 'num', text: 'Segment 2\u03c0/W' }), h('th', { scope: 'col', class: 'num', text: 'n_d' }),
        h('th', { scope: 'col', class: 'num', text: 'T_r' }), h('th', { scope: 'col', class: 'num', text: 'T_r / 45 min' }))),
      h('tbody', {}, rows))));
  }

  // ------------------------------------------------------------------ Fig. 1

  const arr = (a) => (a == null ? [] : Array.from(a, (v) => (v == null ? NaN : Number(v))));
  const abs = (a) => arr(a).map(Math.abs);
  const hours = (a) => arr(a).map((v) => v / 3600);
  const logWorthy = (a) => { const p = arr(a).filter((v) => v > 0); return p.length > 1 && Math.max(...p) / Math.min(...p) > 20; };

  function palette(theme, n) {
    const base = [theme.north, theme.east, theme.up, theme.cep50, theme.cep95, theme.muted, theme.text];
    return Array.from({ length: n }, (_, i) => base[i % base.length]);
  }

  function drawFigure() {
    figCharts.forEach((c) => c.destroy());
    figCharts = [];
    for (const host of Object.values(figHosts)) clear(host);
    if (!figure) return;
    const theme = chartTheme();
    const mk = (key, opts) => {
      if (!opts.traces.some((t) => t.y.some((v) => Number.isFinite(v) && (opts.yLog === false || v > 0)))) {
        figHosts[key].append(h('p', { class: 'missing', text: 'Nothing to draw.' }));
        return;
      }
      figCharts.push(new XYChart(figHosts[key], { theme, height: 280, formatY: (v) => formatSci(v, 3), ...opts }));
    };
    // (a), (c): |SR| at ω = 0 and at its peak; (b), (d): record length against ε_b, a curve per model.
    const srChart = (key, fig, x, [zero, peak], opts) => mk(key, {
      yLabel: '|SR| (s\u00b2)',
      traces: [
        { label: zero, group: 'zero', color: theme.north, x, y: abs(fig.sr_zero_s2) },
        { label: peak, group: 'peak', color: theme.east, x, y: abs(fig.sr_peak_s2), style: 'dash' },
      ],
      ...opts,
    });
    const recordChart = (key, fig, title, curveLabel, describe) => {
      const cols = palette(theme, fig.curves?.length || 0);
      figTitles[key].textContent = `${title} (\u03b5_r = ${fig.eps_r})`;
      mk(key, {
        xLabel: '\u03b5_b', xName: '\u03b5_b', formatX: (v) => formatSci(v, 3), yLabel: 'T_r (h)', formatY: (v) => `${formatSci(v, 3)} h`,
        traces: (fig.curves || []).map((cv, i) => ({ label: curveLabel(cv), group: `${key}${i}`, color: cols[i], x: arr(fig.eps_b), y: hours(cv.record_s) })),
        describe,
      });
    };
    const { a, b, c, d } = figure;
    if (a) {
      srChart('a', a, arr(a.time_constant_s), ['|SR(0)| = 2T\u00b2', 'SR at its peak = 9T\u00b2/8'], {
        xLabel: 'Time constant T (s)', xName: 'T', formatX: (v) => `${formatSci(v, 3)} s`,
        describe: 'Log-log chart of the first-order model\u2019s SR against its time constant, at zero frequency and at the peak.',
      });
    }
    if (b) {
      recordChart('b', b, '(b) First order: record length against \u03b5_b', (cv) => `T = ${formatSci(cv.time_constant_s, 3)} s`,
        'Log-log chart of the record length a first-order error needs against the bias error, one curve per time constant.');
    }
    if (c) {
      const x = arr(c.zeta);
      figTitles.c.textContent = `(c) Second order: SR against damping ratio (\u03c9_n = ${formatSci(c.omega_n_rad_s, 3)} rad/s)`;
      srChart('c', c, x, ['|SR(0)|', '|SR| at its peak'], {
        xLabel: 'Damping ratio \u03b6', xName: '\u03b6', xLog: logWorthy(x), formatX: (v) => formatSci(v, 3),
        describe: 'Chart of the second-order model\u2019s SR against its damping ratio, at zero frequency and at the peak.',
      });
    }
    if (d) {
      recordChart('d', d, '(d) Second order: record length against \u03b5_b', (cv) => `\u03b6 = ${formatSci(cv.zeta, 3)}`,
        'Log-log chart of the record length a second-order error needs against the bias error, one curve per damping ratio.');
    }
  }

  return {
    update(r) { result = r; logCard.hidden = false; logCard.querySelector('h2').textContent = `This log${againstTruth(r.summary) ? ': its errors against truth' : ''}`; job.changed('plans'); },
    clear() { result = null; logCard.hidden = true; clear(logOut); },
    refresh() { if (job.shown && figure) drawFigure(); },
    visible: (on) => job.visible(on),
  };
}
