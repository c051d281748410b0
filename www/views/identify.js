// The "Identification" view: first- and second-order Gauss–Markov models of the north/east/up
// position errors, fitted by the core's analyze() in the worker (Kim & Suk 2012, section 2.4,
// Tables 1–2, Fig. 2). Per axis: the log-binned PSD with its band and the fitted curves with theirs
// (the selected model in bold), the parameters in the paper's Table 2 form (σ ± se, β ± se) and
// Table 1 form (S(ω) and G(s) with numbers), the exact discrete model at Δt beside the paper's
// eq. 12 gain, χ²/AICc, the Cramér–Rao bound for β, the core's warnings, the identified model
// simulated beside the real error (Fig. 2d) with both autocorrelations; the Bode diagram of each
// selected model; the velocity noise as band-limited white noise. The table exports as CSV/JSON.
//
// This module lays the view out and asks the worker; its parts: identify/tables.js (the tables and
// each axis' card), identify/charts.js (PSD and fits, simulation, Bode), identify/export.js.

import { h, clear } from '../ui/dom.js';
import { againstTruth } from '../ui/truth.js';
import { card, emptyState, selectField, numberField, warningItem } from '../ui/widgets.js';
import { formatInt, formatSci } from '../ui/format.js';
import { countFinite } from '../charts/series.js';
import { Computing } from '../ui/compute.js';
import { AXES, renderParams, renderMethods, axisCard, renderVelocity } from './identify/tables.js';
import { psdCharts, simulationCharts, bodeCharts } from './identify/charts.js';
import { downloadCsv, downloadJson } from './identify/export.js';
import { ensembleBlock } from './identify/ensemble.js';
import { exportBar, fileStem, downloadChartPngs } from '../ui/export.js';
import { bridgeGapsInput, gridsText, segmentLengths } from './spectra/psd.js';

const MIN_SAMPLES = 16;

// ------------------------------------------------------------------ the view

export function createIdentifyView(panel, ctx) {
  const { engine } = ctx;
  const job = new Computing(panel, { run: request, settle: showOutcome });
  let result = null;
  let data = null; // the worker's identify value
  let error = null;
  let usedOptions = null;
  let requestedKey = null; // the options of the last request (an input and its change event ask twice)
  let charts = []; // all but the PSD charts
  let psd = [];
  let hosts = null;
  let els = null;
  let axes = []; // [key, label] with position data

  const destroyCharts = () => { [...charts, ...psd].forEach((c) => c.destroy()); charts = []; psd = []; };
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
    const keyed = axes.map(([k, l]) => [`${k}_m`, l]);
    const lengths = segmentLengths(result.meta.grids, keyed.map(([k]) => k), 256,
      'auto (\u2265 8 segments per axis, doubled, down to 4 segments, while the fitted \u03b2 lies below twice the lowest frequency fitted)');

    els = {
      form: h('form', { class: 'spectra-controls', attrs: { 'aria-label': 'Identification options', novalidate: true } },
        selectField('id-model', 'Model', [['auto', 'auto (AICc)'], ['gm1', 'first order'], ['gm2', 'second order']], 'auto'),
        selectField('id-white', 'White-noise floor', [['auto', 'auto (AICc)'], ['yes', 'yes'], ['no', 'no']], 'auto'),
        selectField('id-nperseg', 'Segment length (samples)', lengths, 'auto'),
        numberField('id-bridge', 'Bridge gaps up to (s)', null, { min: '0', placeholder: 'off (gaps kept)' }),
        numberField('id-dtmodel', 'Discrete model \u0394t (s)', null, { placeholder: 'each axis\u2019 own', min: '0' }),
        numberField('id-seed', 'Simulation seed', 0, { step: '1', min: '0' }),
        selectField('id-density', 'Density', [['two', 'S(\u03c9) two-sided, rad/s'], ['one', 'P(f) one-sided, Hz']], 'two')),
      status: h('p', { class: 'spectra-status', attrs: { 'aria-live': 'polite' } }),
      formError: h('p', { class: 'field-error', attrs: { 'aria-live': 'polite' } }),
    };
    els.form.addEventListener('submit', (e) => { e.preventDefault(); onControls(); });
    els.form.addEventListener('change', (e) => {
      if (e.target.name === 'id-density') { drawPsd(); return; }
      onControls();
    });
    els.form.addEventListener('input', (e) => { if (e.target.type === 'number') onControls(); });

    hosts = {
      table: h('div', { class: 'id-table' }),
      methods: h('div', { class: 'id-table' }),
      axes: h('div', { class: 'id-axes' }),
      bode: h('div', { class: 'cards-2 even inner' }),
      velocity: h('div', {}),
      ensemble: h('div', {}),
    };
    // Several logs of one rate (issue 13): the core pools them (app.js puts them in result.ensemble).
    const pool = result.ensemble;
    const subject = pool ? `an ensemble of ${pool.files.length} logs` : result.meta.kind === 'sample' ? 'the synthetic sample' : result.meta.name;
    els.exports = exportBar({ label: 'Export the fits', csv: () => exportCsv(), json: () => exportJson(), png: () => downloadChartPngs(fileStem(result.meta, 'identify'), panel) });

    panel.append(
      h('div', { class: 'result-head' },
        h('h2', { class: 'result-title', dataset: { out: 'ensemble.logs', value: pool ? String(pool.files.length) : '' }, text: `Error models of ${subject}${pool ? '' : againstTruth(result.summary)}` }),
        h('p', { class: 'result-meta', text: `${pool ? `${pool.files.map((f) => f.name).join(', ')}, every log\u2019s segments in one Welch average (never straddling two logs)` : gridsText(result.meta.grids, keyed.map(([k, l]) => [k, `${l.toLowerCase()} position`]))} \u00b7 fitted by the gpsnoise core in the background worker: Levenberg\u2013Marquardt on the log-binned, bias-corrected ln S of the sampled (aliased) model spectra, standard errors from the curvature, the model chosen by AICc` })),
      ...(pool ? [card(`The ensemble of ${pool.files.length} logs`, 'The logs are pooled: the fits below are the ensemble\u2019s. Before trusting them, see whether each log\u2019s spectrum lies within the others\u2019 and whether the sessions\u2019 mean positions agree.', hosts.ensemble)] : []),
      card('Fit options', 'The spectrum is Welch\u2019s (Hann, 50 % overlap, mean removed per segment); longer segments resolve lower frequencies, which a small \u03b2 needs, at the cost of fewer segments to average.',
        els.form, els.formError, els.status),
      card('PSD fit and maximum likelihood', 'Beside the paper\u2019s PSD fit, exact maximum likelihood of the same models on every sample of the same grid (gaps kept as gaps, the mean estimated inside the likelihood), each choosing its model by AICc. \u03c4_e, the lag where the autocorrelation falls to 1/e, compares models of either order. An axis uses the PSD fit when its \u03b2 is determined, else the ML model when that is determined.', hosts.methods),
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
    const bridge = bridgeGapsInput(panel.querySelector('#id-bridge'));
    if (!bridge.ok) return bridge;
    if (bridge.value !== undefined) options.psd = { ...options.psd, bridge_gaps_s: bridge.value };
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
    const asked = result.ensemble
      ? engine.request('ensemble', { files: result.ensemble.files, options: { ...result.ensemble.options, ...options } }, { channel: 'identify' })
      : engine.request('identify', { log_id: result.meta.log_id, options }, { channel: 'identify' });
    job.track(asked,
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
    els.exports.enable(!!data);
    if (!data) {
      hosts.table.append(h('p', { class: 'missing field-error', text: `Could not identify: ${error}` }));
      return;
    }
    // The axes the core analysed (or says why it could not).
    axes = AXES.filter(([k]) => data.fits?.[k] || data.errors?.[k]);
    renderParams(hosts.table, data, axes, usedOptions);
    const bridged = axes.filter(([k]) => data.fits?.[k]?.spectrum?.bridged?.note);
    if (bridged.length) hosts.table.append(h('ul', { class: 'tv-notes' }, bridged.map(([k, label]) => warningItem(data.fits[k].spectrum.bridged.note, { className: 'field-help', prefix: label, out: `fits.${k}.spectrum.bridged_note` }))));
    renderMethods(hosts.methods, data, axes);
    for (const [axis, label] of axes) hosts.axes.append(axisCard(data, axis, label, oneSided()));
    drawPsd();
    charts = [...simulationCharts(hosts.axes, data, axes), ...bodeCharts(hosts.bode, data, axes)];
    renderVelocity(hosts.velocity, data);
    if (data.ensemble) hosts.ensemble.append(...ensembleBlock(data.ensemble, axes).filter(Boolean));
  }

  /** The PSD charts alone (again, when the density convention changes). */
  function drawPsd() {
    if (!data || !hosts) return;
    psd.forEach((c) => c.destroy());
    psd = psdCharts(hosts.axes, data, axes, oneSided());
  }

  // ------------------------------------------------------------------ export

  const exportRows = () => axes.map(([axis]) => ({ axis, fit: data.fits?.[axis], error: data.errors?.[axis] }));
  const baseName = () => fileStem(result.meta, 'identify');
  const exportCsv = () => { if (data) downloadCsv(baseName(), exportRows()); };
  const exportJson = () => { if (data) downloadJson(baseName(), { meta: result.meta, options: usedOptions, data, rows: exportRows() }); };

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
