// The "Teaching" view: the paper's section 4 simulation (Kim & Suk 2012), run by the core's
// paperSim() in the worker, with every filter side by side: the hybrid (the paper's method,
// derived right), Bryson–Henrikson differencing, state augmentation, the naive filter that treats
// the correlated position error as white, the hybrid with the paper's printed R and S, and the
// RTS smoother. The user moves q, D, V, Ψ (or β), Δt, the number of steps and the seed; the view
// shows Fig. 4 redrawn (estimates against the truth), the gains, the errors with ±σ bands, NEES
// per step with its χ² band, a table of RMS errors and mean NEES/NIS, and the equations with the
// paper's errata. The worker decimates the series (min/max per bucket) before sending them.
// Its parts: teaching/methods.js (the filters), teaching/table.js (the comparison table and its
// notes), teaching/explanation.js (the equations and errata).

import { h, clear } from '../ui/dom.js';
import { formatInt, formatSci, formatSpan } from '../ui/format.js';
import { card, numberField } from '../ui/widgets.js';
import { math } from '../ui/math.js';
import { XYChart, withAlpha } from '../charts/xy-chart.js';
import { chartTheme, kalmanColors } from '../ui/theme.js';
import { Computing } from '../ui/compute.js';
import { METHODS, METHOD } from './teaching/methods.js';
import { renderTable, renderNotes } from './teaching/table.js';
import { explanation } from './teaching/explanation.js';
import { exportBar, fileStem, downloadCsvText, downloadJsonDoc, downloadChartPngs } from '../ui/export.js';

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
  // The run as the core writes it (CSV: every step, computed again in the worker from the same
  // options and seed), its figures as JSON, the charts as PNG.
  const stem = () => fileStem(null, 'teaching');
  const exports = exportBar({
    label: 'Export the run',
    csv: async () => {
      const v = await engine.request('paperSimCsv', { options: sim.options }, { channel: 'teaching-csv' });
      if (!v?.cancelled) downloadCsvText(`${stem()}-seed${sim.options.seed}`, v);
    },
    json: () => downloadJsonDoc(`${stem()}-seed${sim.options.seed}`, { ...sim, series: undefined, convention: 'NEES over p, v, a; NIS over the two measurements; σ in metres, m/s, m/s²' }),
    png: () => downloadChartPngs(`${stem()}-seed${sim.options.seed}`, panel),
  });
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

  const noneShown = h('p', { class: 'field-error tv-none-shown', hidden: true, attrs: { role: 'status' }, text: 'No filter is ticked: the charts below show only the truth and the measurements. Tick a filter above to draw it (the table has them all).' });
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
      h('p', { class: 'field-help tv-methods-help', text: 'Every filter runs and is in the table. Bryson–Henrikson and augmented are hidden in the charts at first: they lie exactly on the hybrid.' }),
      noneShown),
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
  for (const [key, el] of Object.entries(hosts)) el.dataset.chart = key; // names the PNG exports
  const gainSelect = h('select', { id: 'tv-gains', name: 'tv-gains' });
  const gainCompare = h('select', { id: 'tv-gains-compare', name: 'tv-gains-compare' });
  const block = (title, host) => h('div', { class: 'chart-block' }, h('h3', { class: 'chart-title' }, math(title)), host);

  panel.append(
    h('div', { class: 'result-head' },
      exports,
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
    else if (psi === 0) $('tv-beta').value = ''; // Ψ = 0: β = ∞, a white error (said under the form)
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
    if (o.psi === 0) {
      el.textContent = `Ψ = 0: β = \u221e, the position error is white (σ_e = \u221aV = ${formatSci(sdE, 4)} m, new at every step) \u00b7 duration ${formatSpan(T)} \u00b7 ${formatSci(1 / o.dt_s, 4)} Hz`;
      return;
    }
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
        exports.enable(true);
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
    noneShown.hidden = boxes.some((cb) => cb.checked);
  }

  function render() {
    renderTable(tableHost, sim);
    renderNotes(notesHost, sim);
    renderGainOptions();
    drawCharts();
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

  return {
    update() {},
    clear() {},
    refresh() { if (job.shown && sim) drawCharts(); },
    visible: (on) => job.visible(on),
  };
}
