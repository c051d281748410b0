// The "Teaching" view: the paper's section 4 simulation (Kim & Suk 2012), run by the core's
// paperSim() in the worker, with every filter side by side: the hybrid (the paper's method,
// derived right), Bryson–Henrikson differencing, state augmentation, the naive filter that treats
// the correlated position error as white, the hybrid with the paper's printed R and S, and the
// RTS smoother. The user moves q, D, V, Ψ (or β), Δt, the number of steps and the seed; the view
// shows Fig. 4 redrawn (estimates against the truth), the gains, the errors with ±σ bands, NEES
// per step with its χ² band, a table of RMS errors and mean NEES/NIS, and the equations with the
// paper's errata. The worker decimates the series (min/max per bucket) before sending them.

import { h, clear } from '../ui/dom.js';
import { formatInt, formatSci, formatSpan, outCell } from '../ui/format.js';
import { card, numberField } from '../ui/widgets.js';
import { math, matrix, eq, para } from '../ui/math.js';
import { XYChart, withAlpha } from '../charts/xy-chart.js';
import { chartTheme, kalmanColors } from '../ui/theme.js';
import { Computing } from '../ui/compute.js';
import { METHODS, METHOD, chi2MeanBand } from './teaching/methods.js';

const MAX_STEPS = 100000;
// The paper's section 4: q = 0.001², D = 0.01², V = 0.03², Ψ = 0.999925, Δt = 0.05 s.
const PAPER = { q: 1e-6, d: 1e-4, v: 9e-4, psi: 0.999925, dt_s: 0.05, steps: 20000, seed: 1 };
const HIDDEN = new Set(['bryson-henrikson', 'augmented']); // at first, in the charts: they coincide with the hybrid

// Log-scale sliders: [id, min exponent, max exponent].
const SLIDERS = { q: [-10, -2], d: [-8, 0], v: [-8, 0], beta: [-5, -0.5], dt: [-3, 0.5], steps: [2, 5] };

const roundSig = (x, n = 3) => Number(x.toPrecision(n));

export function createTeachingView(panel, ctx) {
  const { engine } = ctx;
  const job = new Computing(panel, { run: request, dirty: ['sim'] });
  let sim = null;
  let charts = [];

  const $ = (id) => panel.querySelector(`#${id}`);
  const val = (id) => { const s = $(id)?.value.trim(); return s === '' || s == null ? NaN : Number(s); };

  // ------------------------------------------------------------------ controls

  function slider(key, forId, label) {
    const [lo, hi] = SLIDERS[key];
    return h('input', {
      type: 'range', id: `${forId}-range`, name: `${forId}-range`, min: String(lo), max: String(hi), step: '0.05', class: 'tv-range',
      attrs: { 'aria-label': `${label} (logarithmic slider)` }, dataset: { for: forId },
    });
  }
  function logField(id, key, label, value, help) {
    const f = numberField(id, label, value, { help, min: '0' });
    f.insertBefore(slider(key, id, label), f.querySelector('.field-help'));
    return f;
  }

  const form = h('form', { class: 'tv-form', attrs: { 'aria-label': 'Simulation parameters', novalidate: true } },
    h('div', { class: 'field-group' },
      logField('tv-q', 'q', 'q (m²/s⁵)', PAPER.q, 'jerk noise PSD; the paper: 0.001²'),
      logField('tv-d', 'd', 'D (m²/s²)', PAPER.d, 'velocity noise variance; 0.01²'),
      logField('tv-v', 'v', 'V (m²)', PAPER.v, 'Gauss\u2013Markov driving noise variance; 0.03²'),
      h('div', { class: 'field' },
        h('label', { attrs: { for: 'tv-psi' } }, 'Ψ = e', h('sup', { text: '\u2212\u03b2\u0394t' })),
        h('input', { id: 'tv-psi', name: 'tv-psi', type: 'number', step: 'any', min: '0', max: '1', value: String(PAPER.psi), attrs: { inputmode: 'decimal', autocomplete: 'off' } }),
        h('p', { class: 'field-help', text: 'the paper: 0.999925' })),
      logField('tv-beta', 'beta', 'β (1/s)', null, 'β = −ln Ψ / Δt; sets Ψ'),
      logField('tv-dt', 'dt', 'Δt (s)', PAPER.dt_s, 'step; a change keeps β and moves Ψ'),
      logField('tv-steps', 'steps', 'Steps', PAPER.steps, `up to ${formatInt(MAX_STEPS)}`),
      h('div', { class: 'field' },
        h('label', { attrs: { for: 'tv-seed' }, text: 'Seed' }),
        h('div', { class: 'tv-seed-row' },
          h('input', { id: 'tv-seed', name: 'tv-seed', type: 'number', step: '1', min: '0', value: String(PAPER.seed), attrs: { inputmode: 'numeric', autocomplete: 'off' } }),
          h('button', { type: 'button', class: 'btn btn-small', id: 'tv-next-seed', text: 'Next', attrs: { 'aria-label': 'Next seed' } })),
        h('p', { class: 'field-help', text: 'the same seed gives the same run' }))),
    h('fieldset', { class: 'tv-methods' },
      h('legend', { text: 'Filters shown in the charts' }),
      METHODS.map((m) => h('label', { class: 'tv-method' },
        h('input', { type: 'checkbox', name: 'tv-method', value: m.id, checked: !HIDDEN.has(m.id) }),
        h('span', { class: ['key', `kf-key-${m.id}`] }), m.label)),
      h('p', { class: 'field-help tv-methods-help', text: 'Every filter runs and is in the table. Bryson–Henrikson and augmented are hidden in the charts at first: they lie exactly on the hybrid.' })),
    h('div', { class: 'field-row' },
      h('button', { type: 'button', class: 'btn btn-small btn-quiet', id: 'tv-reset', text: 'The paper\u2019s values' }),
      h('p', { class: 'tv-derived', id: 'tv-derived', attrs: { 'aria-live': 'polite' } })),
    h('p', { class: 'field-error', id: 'tv-error', attrs: { 'aria-live': 'polite' } }));

  const status = h('p', { class: 'spectra-status', attrs: { 'aria-live': 'polite' } });
  const tableHost = h('div', { class: 'tv-table' });
  const notesHost = h('ul', { class: 'tv-notes' });
  const hosts = {
    p: h('div', { class: 'chart-host' }), v: h('div', { class: 'chart-host' }), a: h('div', { class: 'chart-host' }),
    err_p: h('div', { class: 'chart-host' }), err_v: h('div', { class: 'chart-host' }), err_a: h('div', { class: 'chart-host' }),
    k0: h('div', { class: 'chart-host' }), k1: h('div', { class: 'chart-host' }), k2: h('div', { class: 'chart-host' }),
    nees: h('div', { class: 'chart-host' }),
  };
  const gainSelect = h('select', { id: 'tv-gains', name: 'tv-gains' });
  const gainCompare = h('select', { id: 'tv-gains-compare', name: 'tv-gains-compare' });
  const block = (title, host) => h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title' }, math(title)), host);

  panel.append(
    h('div', { class: 'result-head' },
      h('h2', { class: 'result-title', text: 'Teaching: the paper\u2019s simulation, every filter side by side' }),
      h('p', { class: 'result-meta', text: 'Kim & Suk (2012), section 4: a constant-white-noise-jerk trajectory, a first-order Gauss\u2013Markov position error and a white velocity error, filtered by each method. Computed by the gpsnoise core\u2019s paperSim() in the background worker.' })),
    card('Model and run', 'Move a value and the run is repeated. The sliders are logarithmic.', form),
    card('The filters compared', 'One seeded run. NEES = (x \u2212 x\u0302)\u1d40P\u207b\u00b9(x \u2212 x\u0302) over p, v, a is \u03c7\u00b2(3) at every step for a filter that is right about its own error; NIS, the innovations\u2019 normalised square, is \u03c7\u00b2(2) and white, so its mean over N steps has the narrow band of \u03c7\u00b2(2N)/N.',
      status, tableHost, notesHost),
    card('Fig. 4 redrawn: estimates against the truth', 'Position, velocity and acceleration estimates of each filter against the true states; the measurements in grey. The differences are small on this scale: the errors below show them.',
      h('div', { class: 'chart-stack' }, block('Position p (m)', hosts.p), block('Velocity v (m/s)', hosts.v), block('Acceleration a (m/s²)', hosts.a))),
    card('Estimation errors with their ±σ bands', 'x\u0302 \u2212 x for each filter, with the band \u00b1\u03c3 that the filter claims (\u221a of its covariance\u2019s diagonal) shaded about zero. A consistent filter\u2019s error stays inside about 68 % of the time; the naive filter\u2019s band is far too narrow.',
      h('div', { class: 'chart-stack' }, block('Position error (m)', hosts.err_p), block('Velocity error (m/s)', hosts.err_v), block('Acceleration error (m/s²)', hosts.err_a))),
    card('Kalman gains over time', 'The rows p, v, a of each step\u2019s gain K, against the position measurement (solid) and the velocity measurement (dashed). The hybrid\u2019s gain acts on the differenced measurement y(k), the naive and augmented filters\u2019 on z(k) itself; the Bryson\u2013Henrikson gain equals the hybrid\u2019s kinematic rows.',
      h('div', { class: 'spectra-controls' },
        h('div', { class: 'field' }, h('label', { attrs: { for: 'tv-gains' }, text: 'Gains of' }), gainSelect),
        h('div', { class: 'field' }, h('label', { attrs: { for: 'tv-gains-compare' }, text: 'Compare with' }), gainCompare)),
      h('div', { class: 'cards-2 even inner tv-gains' }, block('Row p: K_{p}', hosts.k0), block('Row v: K_{v}', hosts.k1), block('Row a: K_{a}', hosts.k2))),
    card('NEES per step and its χ² band', 'Each filter\u2019s NEES against time (logarithmic axis), with the two-sided 95 % band of \u03c7\u00b2(3) shaded: an exact filter stays inside at about 95 % of the steps.',
      hosts.nees),
    explanation(),
  );

  // ------------------------------------------------------------------ inputs

  const setPair = (id, v) => {
    $(id).value = String(v);
    const r = $(`${id}-range`);
    if (r && v > 0) r.value = String(Math.log10(v));
  };
  function syncBetaFromPsi() {
    const psi = val('tv-psi'), dt = val('tv-dt');
    if (psi > 0 && psi < 1 && dt > 0) setPair('tv-beta', roundSig(-Math.log(psi) / dt, 6));
  }
  function syncRanges() {
    for (const id of ['tv-q', 'tv-d', 'tv-v', 'tv-beta', 'tv-dt', 'tv-steps']) {
      const v = val(id);
      if (v > 0) $(`${id}-range`).value = String(Math.log10(v));
    }
  }
  function resetToPaper() {
    setPair('tv-q', PAPER.q); setPair('tv-d', PAPER.d); setPair('tv-v', PAPER.v);
    setPair('tv-dt', PAPER.dt_s); setPair('tv-steps', PAPER.steps);
    $('tv-psi').value = String(PAPER.psi); $('tv-seed').value = String(PAPER.seed);
    for (const cb of panel.querySelectorAll('input[name="tv-method"]')) cb.checked = !HIDDEN.has(cb.value);
    applyShown();
    syncBetaFromPsi();
  }
  resetToPaper();
  syncRanges();

  let lastDt = val('tv-dt');
  function onInput(e) {
    const t = e.target;
    const id = t.id || '';
    if (t.type === 'range') {
      const target = t.dataset.for;
      let v = 10 ** Number(t.value);
      v = target === 'tv-steps' ? Math.round(v) : roundSig(v, 3);
      $(target).value = String(v);
      if (target === 'tv-beta') { const dt = val('tv-dt'); if (dt > 0) $('tv-psi').value = String(Math.exp(-v * dt)); }
      if (target === 'tv-dt') { keepBeta(v); }
    } else if (id === 'tv-psi') {
      syncBetaFromPsi();
    } else if (id === 'tv-beta') {
      const b = val('tv-beta'), dt = val('tv-dt');
      if (b > 0 && dt > 0) $('tv-psi').value = String(Math.exp(-b * dt));
      syncRanges();
    } else if (id === 'tv-dt') {
      keepBeta(val('tv-dt'));
      syncRanges();
    } else if (t.type === 'number') {
      syncRanges();
    }
    schedule();
  }
  /** Δt changed: Ψ follows so that β (the physical process) stays. */
  function keepBeta(dt) {
    const psi = val('tv-psi');
    if (dt > 0 && lastDt > 0 && psi > 0 && psi < 1 && dt !== lastDt) $('tv-psi').value = String(psi ** (dt / lastDt));
    if (dt > 0) lastDt = dt;
  }
  form.addEventListener('input', (e) => { if (e.target.name !== 'tv-method') onInput(e); });
  form.addEventListener('change', (e) => { if (e.target.name === 'tv-method') applyShown(); });
  form.addEventListener('submit', (e) => { e.preventDefault(); schedule(); });
  $('tv-reset').addEventListener('click', () => { resetToPaper(); syncRanges(); lastDt = val('tv-dt'); schedule(); });
  $('tv-next-seed').addEventListener('click', () => { $('tv-seed').value = String(Math.max(0, Math.floor(val('tv-seed') || 0)) + 1); schedule(); });
  gainSelect.addEventListener('change', () => drawGains());
  gainCompare.addEventListener('change', () => drawGains());

  /** { ok, options } or { ok: false, error, field } */
  function readOptions() {
    for (const el of form.querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
    const bad = (id, error) => ({ ok: false, field: $(id), error });
    const pos = (id) => { const v = val(id); return Number.isFinite(v) && v > 0 ? v : null; };
    const o = {};
    if ((o.q = pos('tv-q')) == null) return bad('tv-q', 'q must be a positive number (m²/s⁵).');
    if ((o.d = pos('tv-d')) == null) return bad('tv-d', 'D must be a positive number (m²/s²).');
    if ((o.v = pos('tv-v')) == null) return bad('tv-v', 'V must be a positive number (m²).');
    o.psi = val('tv-psi');
    if (!(o.psi >= 0 && o.psi < 1)) return bad('tv-psi', 'Ψ must be at least 0 and below 1 (a stationary Gauss\u2013Markov error).');
    if ((o.dt_s = pos('tv-dt')) == null) return bad('tv-dt', 'Δt must be a positive number of seconds.');
    const steps = val('tv-steps');
    if (!(Number.isInteger(steps) && steps >= 2 && steps <= MAX_STEPS)) return bad('tv-steps', `The number of steps must be a whole number from 2 to ${formatInt(MAX_STEPS)}.`);
    o.steps = steps;
    const seed = val('tv-seed');
    if (!(Number.isInteger(seed) && seed >= 0 && seed <= Number.MAX_SAFE_INTEGER)) return bad('tv-seed', 'The seed must be a whole number, 0 or more.');
    o.seed = seed;
    return { ok: true, options: o }; // every filter and the smoother (the core's defaults)
  }

  function showDerived(o) {
    const el = $('tv-derived');
    if (!o) { el.textContent = ''; return; }
    const beta = -Math.log(o.psi) / o.dt_s;
    const sdE = Math.sqrt(o.v / (1 - o.psi * o.psi));
    const T = o.steps * o.dt_s;
    el.textContent = `β = ${formatSci(beta, 4)} /s (time constant ${formatSpan(1 / beta)}) \u00b7 stationary σ_e = √(V/(1−Ψ²)) = ${formatSci(sdE, 4)} m \u00b7 duration ${formatSpan(T)} = ${formatSci(T * beta, 3)} time constants \u00b7 ${formatSci(1 / o.dt_s, 4)} Hz`;
  }

  /** readOptions(), its error or derived numbers shown under the form. */
  function checkedOptions() {
    const r = readOptions();
    $('tv-error').textContent = r.ok ? '' : r.error;
    if (!r.ok) r.field?.setAttribute('aria-invalid', 'true');
    showDerived(r.ok ? r.options : null);
    return r;
  }

  /** A value changed: run again when the values are valid (else only the error is shown). */
  function schedule() {
    if (checkedOptions().ok) job.changed('sim');
  }

  // ------------------------------------------------------------------ computing

  function request() {
    const r = checkedOptions();
    if (!r.ok) return false;
    status.textContent = `Simulating ${formatInt(r.options.steps)} steps and running the filters in the background worker\u2026`;
    status.classList.remove('field-error');
    job.track(engine.request('paperSim', { options: r.options }, { channel: 'teaching-sim' }),
      (v) => {
        sim = v;
        status.textContent = '';
        render();
      },
      (message) => {
        status.textContent = `Could not run the simulation: ${message}`;
        status.classList.add('field-error');
      });
    return true;
  }

  // ------------------------------------------------------------------ output

  function destroyCharts() { charts.forEach((c) => c.destroy()); charts = []; }

  /** Show in the charts the filters that are ticked (the gain charts have their own choice). */
  function applyShown() {
    const boxes = [...panel.querySelectorAll('input[name="tv-method"]')];
    for (const ch of charts) {
      if (ch.gainChart) continue;
      for (const cb of boxes) ch.setGroupVisible(cb.value, cb.checked);
    }
  }

  function render() {
    renderTable();
    renderNotes();
    renderGainOptions();
    drawCharts();
  }

  function renderTable() {
    clear(tableHost);
    const band = sim.nees_band95;
    const nisBand = chi2MeanBand(sim.nis_dof, sim.steps);
    const f4 = (x) => formatSci(x, 4);
    const verdict = (path, ok) => h('td', { class: ['tv-verdict', ok == null ? 'missing' : ok ? 'ok' : 'bad'], dataset: { out: path, value: ok == null ? '' : String(ok) }, text: ok == null ? '\u2014' : ok ? 'inside' : 'outside' });
    const rows = sim.runs.map((r) => {
      const m = METHOD[r.method] || { label: r.method };
      const base = `kf.${r.method}`;
      const neesOk = r.mean_nees == null ? null : r.mean_nees >= band[0] && r.mean_nees <= band[1];
      const nisOk = r.mean_nis == null ? null : r.mean_nis >= nisBand[0] && r.mean_nis <= nisBand[1];
      const dev = r.max_dev_sigma?.p;
      return h('tr', { class: [`tv-row-${r.method}`], dataset: { method: r.method } },
        h('th', { scope: 'row' }, h('span', { class: ['key', `kf-key-${r.method}`] }), ` ${m.label}`),
        outCell(`${base}.rms_p_m`, r.rms_p_m, f4(r.rms_p_m)),
        outCell(`${base}.rms_v_mps`, r.rms_v_mps, f4(r.rms_v_mps)),
        outCell(`${base}.rms_a_mps2`, r.rms_a_mps2, f4(r.rms_a_mps2)),
        outCell(`${base}.final_sd_p_m`, r.final_sd.p, f4(r.final_sd.p)),
        outCell(`${base}.mean_nees`, r.mean_nees, f4(r.mean_nees), { className: 'emph' }),
        verdict(`${base}.nees_ok`, neesOk),
        outCell(`${base}.nees_inside`, r.nees_inside, `${formatSci(100 * r.nees_inside, 3)} %`),
        outCell(`${base}.mean_nis`, r.mean_nis, f4(r.mean_nis)),
        verdict(`${base}.nis_ok`, nisOk),
        outCell(`${base}.dev_p_sigma`, dev, formatSci(dev, 2)),
        outCell(`${base}.max_cond_innov`, r.max_cond_innov, formatSci(r.max_cond_innov, 3)));
    });
    const col = (text, title, cls = 'num') => h('th', { scope: 'col', class: cls, attrs: { title } }, math(text));
    tableHost.append(h('div', { class: 'table-scroll' }, h('table', { class: 'data tv-compare' },
      h('caption', {},
        `${formatInt(sim.steps)} steps of ${formatSci(sim.dt_s, 3)} s, seed ${sim.options.seed}. NEES band (χ²(${sim.nees_dof}), 95 %, per step): `,
        h('span', { class: 'num', dataset: { out: 'kf.nees_band95.low', value: String(band[0]) }, text: f4(band[0]) }), ' \u2013 ',
        h('span', { class: 'num', dataset: { out: 'kf.nees_band95.high', value: String(band[1]) }, text: f4(band[1]) }),
        `; band of the mean NIS (χ²(${2 * sim.steps})/${sim.steps}, 95 %): `,
        h('span', { class: 'num', dataset: { out: 'kf.nis_mean_band.low', value: String(nisBand[0]) }, text: f4(nisBand[0]) }), ' \u2013 ',
        h('span', { class: 'num', dataset: { out: 'kf.nis_mean_band.high', value: String(nisBand[1]) }, text: f4(nisBand[1]) }),
        h('span', { class: 'visually-hidden', dataset: { out: 'kf.options', value: JSON.stringify(sim.options) } })),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col', text: 'Filter' }),
        col('RMS p (m)', 'Root mean square of the position estimate\u2019s error'),
        col('RMS v (m/s)', 'Root mean square of the velocity estimate\u2019s error'),
        col('RMS a (m/s²)', 'Root mean square of the acceleration estimate\u2019s error'),
        col('σ_{p} claimed, last step (m)', 'The filter\u2019s own standard deviation of p at the last step'),
        col('mean NEES', 'Mean over the steps of the normalised estimation error squared (3 for an exact filter)'),
        col('in band?', 'Mean NEES inside the per-step 95 % band of χ²(3)', ''),
        col('steps in band', 'Share of steps whose NEES is inside the band (about 95 % for an exact filter)'),
        col('mean NIS', 'Mean normalised innovation squared (2 for an exact filter)'),
        col('in band?', 'Mean NIS inside the 95 % band of its mean over N steps', ''),
        col('max |p\u0302 − p\u0302_{hybrid}| / σ', 'Largest difference from the hybrid\u2019s position estimate, in units of the hybrid\u2019s σ_p'),
        col('max cond S_{innov}', 'Largest condition number of the innovation covariance (the augmented filter\u2019s perfect measurement makes it large)'))),
      h('tbody', {}, rows))));
  }

  function renderNotes() {
    clear(notesHost);
    const by = Object.fromEntries(sim.runs.map((r) => [r.method, r]));
    const band = sim.nees_band95;
    const nisBand = chi2MeanBand(sim.nis_dof, sim.steps);
    const f = (x, d = 4) => formatSci(x, d);
    const li = (cls, ...parts) => notesHost.append(h('li', { class: cls }, parts.map((p) => (typeof p === 'string' ? math(p) : p))));
    const hy = by.hybrid, bh = by['bryson-henrikson'], au = by.augmented, nv = by.naive, pr = by['hybrid-printed'], rts = by.rts;
    if (hy && (bh || au)) {
      const same = [hy, bh, au].filter(Boolean);
      const parts = same.map((r) => `${METHOD[r.method].label} ${f(r.rms_p_m)} m`).join(', ');
      const devs = [bh && `Bryson\u2013Henrikson ${f(bh.max_dev_sigma.p, 2)} σ`, au && `augmented ${f(au.max_dev_sigma.p, 2)} σ (ε = ${f(sim.options.eps, 2)} m²)`].filter(Boolean).join(', ');
      li('tv-note-same', 'The same filter three ways. RMS position error: ', parts, `. Largest difference from the hybrid's estimate: ${devs}. Derived right, augmentation plus differencing, Bryson\u2013Henrikson differencing and augmentation with the perfect measurement compute the same conditional mean E[x(k) | z(0..k)].`);
    }
    if (nv) {
      li('tv-note-naive', `The naive filter is far outside its band: mean NEES ${f(nv.mean_nees)}, ${f(nv.mean_nees / band[1], 3)}× the band's upper end ${f(band[1])}; ${f(100 * nv.nees_inside, 3)} % of its steps are inside. At the last step it claims σ_{p} = ${f(nv.final_sd.p, 3)} m while its RMS error is ${f(nv.rms_p_m, 3)} m: treating a correlated error as white averages it away as if each epoch were new information.`);
    }
    if (pr) {
      const nisOut = pr.mean_nis < nisBand[0] || pr.mean_nis > nisBand[1];
      li('tv-note-printed', `The printed R (67) and S (68) count the driving noise v_{c} twice: the filter is the optimal one for a model with 2V. Its mean NIS is ${f(pr.mean_nis)}, ${nisOut ? 'outside' : 'inside'} the band ${f(nisBand[0])} \u2013 ${f(nisBand[1])} of a mean of ${formatInt(sim.steps)} white \u03c7\u00b2(2) values`,
        pr.max_dev_sigma ? `, and its position estimate differs from the optimal one by up to ${f(pr.max_dev_sigma.p, 2)} σ.` : '.',
        hy ? ` On one run its RMS error (${f(pr.rms_p_m)} m against the hybrid's ${f(hy.rms_p_m)} m) can be lower or higher: with a time constant of ${formatSpan(1 / (-Math.log(sim.options.psi) / sim.dt_s))} one run holds few independent errors. The hybrid is best on average, not in every run (try other seeds).` : '');
    }
    if (rts && hy) {
      li('tv-note-rts', `The RTS smoother uses the whole run (every measurement, before and after): RMS position error ${f(rts.rms_p_m)} m against the filter's ${f(hy.rms_p_m)} m, velocity ${f(rts.rms_v_mps)} against ${f(hy.rms_v_mps)} m/s. Only for logs processed afterwards, not in real time.`);
    }
  }

  function renderGainOptions() {
    const withGains = sim.runs.filter((r) => r.gain_rows > 0).map((r) => r.method);
    const first = gainSelect.options.length === 0;
    const fill = (sel, want, allowNone) => {
      const prev = first ? want : sel.value;
      clear(sel);
      if (allowNone) sel.append(h('option', { value: '', text: 'none' }));
      for (const m of withGains) sel.append(h('option', { value: m, text: METHOD[m]?.label || m }));
      sel.value = withGains.includes(prev) || (allowNone && prev === '') ? prev : (allowNone ? '' : withGains[0] || '');
    };
    fill(gainSelect, 'hybrid', false);
    fill(gainCompare, 'naive', true);
  }

  function traceFor(r, key, colors, extra = {}) {
    const m = METHOD[r.method] || { label: r.method, style: 'line' };
    return { label: m.label, group: r.method, color: colors[r.method] || '#888', x: sim.series.x, y: sim.series.cols[`${r.method}.${key}`], style: m.style, ...extra };
  }

  const decimationNote = () => (sim.series.decimated
    ? `${formatInt(sim.steps)} steps drawn as ${formatInt(sim.series.shown)} points (the smallest and largest value of each of 2 500 buckets, so no excursion is hidden).`
    : `All ${formatInt(sim.steps)} steps are drawn.`);

  function chart(key, opts) {
    clear(hosts[key]);
    const theme = chartTheme();
    const ch = new XYChart(hosts[key], {
      theme, xLog: false, yLog: false, xLabel: 'Time (s)', xName: 't', height: 260,
      formatX: (v) => `${formatSci(v, 5)} s`, formatY: (v) => formatSci(v, 4), note: decimationNote(), ...opts,
    });
    ch.gainChart = key.startsWith('k');
    charts.push(ch);
    return ch;
  }

  function drawCharts() {
    destroyCharts();
    if (!sim) return;
    const colors = kalmanColors();
    const c = sim.series.cols;
    const x = sim.series.x;
    const units = { p: 'm', v: 'm/s', a: 'm/s\u00b2' };
    const names = { p: 'position', v: 'velocity', a: 'acceleration' };
    for (const q of ['p', 'v', 'a']) {
      const traces = [{ label: 'truth', group: 'truth', color: colors.truth, x, y: c[`truth_${q}`], style: 'line' }];
      if (q === 'p') traces.push({ label: 'z_pos (measured)', group: 'meas', color: colors.meas, x, y: c.z_pos, style: 'thin' });
      if (q === 'v') traces.push({ label: 'z_vel (measured)', group: 'meas', color: colors.meas, x, y: c.z_vel, style: 'thin' });
      for (const r of sim.runs) traces.push(traceFor(r, q, colors));
      chart(q, {
        traces, yLabel: `${q} (${units[q]})`,
        describe: `Chart of the true ${names[q]} and each filter's estimate against time.`,
      });
      chart(`err_${q}`, {
        traces: sim.runs.map((r) => {
          const sd = c[`${r.method}.sd_${q}`];
          return traceFor(r, `err_${q}`, colors, { lo: sd.map((s) => -s), hi: sd, bandColor: withAlpha(colors[r.method] || '#888', 0.13) });
        }),
        yLabel: `error (${units[q]})`, bandLabel: 'shaded: \u00b1\u03c3 claimed by each filter',
        describe: `Chart of each filter's ${names[q]} error against time with its claimed plus and minus one sigma band.`,
      });
    }
    drawGains();
    const band = sim.nees_band95;
    const theme = chartTheme();
    const nees = sim.runs.map((r) => traceFor(r, 'nees', colors, { style: r.method === 'hybrid' ? 'line' : METHOD[r.method]?.style }));
    nees.push({
      label: `χ²(${sim.nees_dof}) mean ${sim.nees_dof}`, group: 'band', color: theme.muted, x, y: x.map(() => sim.nees_dof), style: 'dash',
      lo: x.map(() => band[0]), hi: x.map(() => band[1]), bandColor: withAlpha(theme.muted, 0.18), readout: false,
    });
    applyShown();
    chart('nees', {
      traces: nees, yLog: true, yLabel: 'NEES', height: 320, bandLabel: `shaded: χ²(${sim.nees_dof}) 95 % band ${formatSci(band[0], 4)} \u2013 ${formatSci(band[1], 4)}`,
      describe: 'Logarithmic chart of each filter\u2019s NEES per step against time with the chi-square 95 percent band shaded.',
    });
    applyShown();
  }

  function drawGains() {
    if (!sim) return;
    for (const k of ['k0', 'k1', 'k2']) {
      const i = charts.findIndex((ch) => ch.host === hosts[k]);
      if (i >= 0) { charts[i].destroy(); charts.splice(i, 1); }
      clear(hosts[k]);
    }
    const colors = kalmanColors();
    const main = gainSelect.value, other = gainCompare.value;
    const c = sim.series.cols, x = sim.series.x;
    const rowNames = ['p', 'v', 'a'];
    rowNames.forEach((rn, i) => {
      const traces = [];
      for (const [m, faint] of [[main, false], [other, true]]) {
        if (!m || (faint && m === main) || !c[`${m}.k${i}0`]) continue;
        const color = faint ? withAlpha(colors[m], 0.75) : colors[m];
        const label = METHOD[m]?.label || m;
        traces.push({ label: `${label}: position`, group: `${m}-pos`, color, x, y: c[`${m}.k${i}0`], style: faint ? 'thin' : 'line' });
        traces.push({ label: `${label}: velocity`, group: `${m}-vel`, color, x, y: c[`${m}.k${i}1`], style: 'dash' });
      }
      if (!traces.length) { hosts[`k${i}`].append(h('p', { class: 'missing', text: 'No filter with gains was run.' })); return; }
      chart(`k${i}`, {
        traces, yLabel: `K row ${rn}`, height: 240, note: undefined,
        describe: `Chart of the ${rn} row of the Kalman gain against time, for the position and velocity measurements.`,
      });
    });
  }

  // ------------------------------------------------------------------ the explanation

  function explanation() {
    const sec = (title, ...content) => h('section', { class: 'tv-explain-part' }, h('h3', { class: 'chart-title', text: title }), ...content);
    return card('How it works: the model, the filters and the paper\u2019s errata', 'Kim & Suk (2012), sections 3\u20134, derived again (see also D. Simon, Optimal State Estimation, 2006, \u00a77.1\u20137.2).',
      h('div', { class: 'tv-explain' },
        sec('The model (one axis)',
          para('Position p, velocity v and acceleration a with white jerk of PSD q (m²/s⁵), at step T = Δt:'),
          eq('x(k+1) = Φ x(k) + w(k),   Φ = ', matrix([['1', 'T', 'T²/2'], ['0', '1', 'T'], ['0', '0', '1']]),
            ',   Q = E[wwᵀ] = q', matrix([['T⁵/20', 'T⁴/8', 'T³/6'], ['T⁴/8', 'T³/3', 'T²/2'], ['T³/6', 'T²/2', 'T']])),
          para('The position is measured with a first-order Gauss\u2013Markov error e, the velocity with white noise d:'),
          eq('z_{pos}(k) = p(k) + e(k),   e(k+1) = Ψ e(k) + v_{c}(k),   v_{c} ~ N(0, V),   Ψ = e^{−βT}'),
          eq('z_{vel}(k) = v(k) + d(k),   d ~ N(0, D)'),
          para('The stationary variance of e is V/(1 − Ψ²). With the paper\u2019s Ψ = 0.999925 at T = 0.05 s, β = 0.0015 /s: a time constant of 11 minutes, so the position error of one epoch is almost that of the next.')),
        sec('The augmented state',
          para('Put e into the state: x_{a} = [p, v, a, e]ᵀ, Φ_{a} = diag(Φ, Ψ), Q_{a} = diag(Q, V), and'),
          eq('z(k) = C_{a} x_{a}(k) + [0; d(k)],   C_{a} = ', matrix([['1', '0', '0', '1'], ['0', '1', '0', '0']])),
          para('The position channel now has no noise at all: a perfect measurement, which the ordinary Kalman update handles badly (R singular).')),
        sec('Measurement differencing',
          para('Difference the correlated channel to remove e:'),
          eq('y(k) = [z_{pos}(k) − Ψ z_{pos}(k−1);  z_{vel}(k)] = H x_{a}(k) + s(k)'),
          eq('A = Ψ N C_{a} Φ_{a}^{−1}  (N = diag(1, 0) picks the correlated channel),   H = C_{a} − A'),
          eq('s(k) = A w_{a}(k−1) + [0; d(k)],   R = E[s sᵀ] = A Q_{a} Aᵀ + diag(0, D),   S = E[w_{a}(k−1) s(k)ᵀ] = Q_{a} Aᵀ'),
          para('H\u2019s e column is zero. The new measurement noise s(k) is white but correlated with the process noise of the step before, through S.')),
        sec('The gain with correlated process and measurement noise (Simon \u00a77.1)',
          eq('P^{−} = Φ_{a} P^{+} Φ_{a}ᵀ + Q_{a}'),
          eq('K = (P^{−}Hᵀ + S)(HP^{−}Hᵀ + HS + SᵀHᵀ + R)^{−1}'),
          eq('x\u0302^{+} = x\u0302^{−} + K(y − Hx\u0302^{−}),   P^{+} = P^{−} − K(HP^{−} + Sᵀ)'),
          para('This is the hybrid filter. Bryson\u2013Henrikson differencing does the same on p, v, a alone (the white channel is the Ψ = 0 case) as a one-step predictor; its gain equals the hybrid\u2019s kinematic rows. The augmented filter keeps z(k) and regularises the perfect measurement with R = diag(ε, D); as ε \u2192 0 it tends to the hybrid. The naive filter drops e from the state and uses R = diag(V/(1 − Ψ²), D) as if the error were white.')),
        sec('The start (the paper leaves it open)',
          para('Prior x(0) ~ N(x_{0}, P_{0}) for p, v, a; e(0) has zero mean and its stationary variance V/(1 − Ψ²). At k = 0 there is no z(k−1) to difference: an ordinary update with z(0), H_{0} = C_{a}, R_{0} = diag(0, D). From k = 1 the differenced measurement, after the time update. Here x_{0} = 0 and P_{0} = diag(1, 0.01, 0.0001), and the true start is drawn from that prior, so NEES is exactly χ²(3) at every step for a right filter.')),
        sec('Errata of the paper',
          h('ul', { class: 'tv-errata' },
            h('li', {}, math('The printed R (67) adds diag(V, 0) and S (68) adds V at (4, 1): v_{c}(k−1) is counted twice, because A w_{a}(k−1) already contains it through the e entry (Ψ·Ψ^{−1} = 1). With them the filter is optimal for a model with 2V, not V: its NIS is too small and its estimate is off by a fraction of σ (the \u201cHybrid, printed R/S\u201d row).')),
            h('li', {}, math('(51) must read K = (P^{−}Hᵀ + S)(HP^{−}Hᵀ + HS + SᵀHᵀ + R)^{−1}: with Sᵀ alone the shapes do not even match. (53), P^{+} = P^{−} − K(HP^{−} + Sᵀ), is right; (50) uses Φ_{a}, not Φ.')),
            h('li', {}, math('In section 4, Φ_{13} = T²/2 and Q_{32} = qT²/2 (lost in the printed matrices).')),
            h('li', {}, math('Eq. 12\u2019s gain (1/β)√(2σ²β)(1 − e^{−βΔt}) is a zero-order-hold approximation: with unit-variance input it gives variance σ²Δt, not σ² (equal only at Δt = 1 s). Exact: e(k+1) = Ψ e(k) + σ√(1 − Ψ²) u(k).')),
            h('li', {}, math('(36) should read y_{n}(k) = [0 I 0 0] x_{a}(k) + d(k). And differencing does not need every channel correlated: a white channel is Ψ = 0.')),
            h('li', {}, math('The start at k = 0 is not given; the one above is a choice, stated.')))),
        sec('Reading the checks',
          para('NEES(k) = (x − x\u0302)ᵀ P^{−1} (x − x\u0302) over p, v, a is χ²(3) at each step when the filter\u2019s covariance is right; its two-sided 95 % band is 0.216 \u2013 9.35. Consecutive NEES values are strongly correlated (so is the error), so the mean of one run is only loosely tied to 3. NIS(k), the innovation normalised by its covariance, is χ²(2) and white for a right filter: the mean over N steps has the narrow band of χ²(2N)/N, which is what exposes the printed equations.'))));
  }

  return {
    update() {},
    clear() {},
    refresh() { if (job.shown && sim) drawCharts(); },
    visible: (on) => job.visible(on),
  };
}
