// GPS Noise Lab, main thread: input (file picker, drag and drop, sample, options), progress,
// messages, and handing results to the views. All the work happens in worker.js.

import { Engine } from './engine.js';
import { mountViews } from './views/tabs.js';
import { createAlerts } from './ui/alerts.js';
import { onThemeChange } from './ui/theme.js';
import { $, h, clear } from './ui/dom.js';
import { formatBytes, formatHz, formatInt } from './ui/format.js';
import { selectField } from './ui/widgets.js';
import { lineBreakdown } from './views/log/health.js';
import { createTruthInput } from './truth-input.js';

const SAMPLE_PARAMS = { hours: 24, rate_hz: 1, seed: 1 };

const els = {
  fileInput: $('#file-input'),
  sampleBtn: $('#sample-btn'),
  form: $('#options'),
  lat: $('#ref-lat'), lon: $('#ref-lon'), height: $('#ref-height'),
  refError: $('#ref-error'),
  refClear: $('#ref-clear'),
  refFieldset: $('#ref-fieldset'),
  refTruthNote: $('#ref-truth-note'),
  ignore: $('#ignore-checksums'),
  estimated: $('#include-estimated'),
  winFrom: $('#win-from'),
  winTo: $('#win-to'),
  windowError: $('#window-error'),
  progress: $('#progress'), progressBar: $('#progress-bar'), progressLabel: $('#progress-label'),
  alerts: $('#alerts'),
  tabs: $('#tabs'),
  ensemblePick: $('#ensemble-pick'),
  views: $('#views'),
  overlay: $('#drop-overlay'),
  engineStatus: $('#engine-status'),
  srStatus: $('#sr-status'),
};

const alerts = createAlerts(els.alerts);

// Anything that escapes is still shown in the page, not only in the console.
window.addEventListener('error', (e) => {
  if (/ResizeObserver loop/.test(e.message || '')) return; // benign layout notice, not an error
  alerts.show({ kind: 'error', title: 'Something went wrong in the page', message: e.message || String(e.error) });
});
window.addEventListener('unhandledrejection', (e) => {
  alerts.show({ kind: 'error', title: 'Something went wrong in the page', message: e.reason?.message || String(e.reason) });
});

const engine = new Engine(new URL('./worker.js', import.meta.url), (status) => {
  if (status.state === 'loading') {
    els.engineStatus.textContent = 'Loading the WebAssembly core\u2026';
    document.body.dataset.engine = 'loading';
  } else if (status.state === 'ready') {
    els.engineStatus.textContent = `WebAssembly core gpsnoise ${status.version} ready, running in a background worker.`;
    document.body.dataset.engine = 'ready';
  } else if (status.state === 'restarted') {
    // The core failed beyond use and a new worker is loading it: the log it held is gone.
    views.clear();
    showReference(null);
    alerts.show({ kind: 'error', id: 'engine-restart', title: 'The analysis engine failed and was restarted', message: status.message, details: 'The page is ready for the next file.' });
  } else if (status.state === 'failed') {
    els.engineStatus.textContent = 'The WebAssembly core is not available.';
    document.body.dataset.engine = 'failed';
    hideProgress();
    alerts.show({ kind: 'error', id: 'engine', title: 'The analysis engine could not start', message: status.message, details: 'Reload the page to try again. A recent browser with WebAssembly and module workers is needed.' });
  }
});

// Offline: sw.js caches the site, so that after one visit it works with no network. A new build
// takes over during the visit that finds it; the page then says that a reload runs it.
if ('serviceWorker' in navigator) {
  const hadWorker = Boolean(navigator.serviceWorker.controller);
  navigator.serviceWorker.addEventListener('controllerchange', () => {
    if (hadWorker) alerts.show({ kind: 'info', id: 'update', title: 'A new version of GPS Noise Lab is ready', message: 'Reload the page to use it (it works offline too).' });
  });
  navigator.serviceWorker.register(new URL('./sw.js', import.meta.url)).catch((e) => console.warn(`No offline use: ${e.message}`));
}

// Views that compute (Spectra, Planner) ask the engine themselves.
// The ground truth (issue 12): its input, chip and options, and which chosen file is the truth.
const truth = createTruthInput({
  engine,
  onChange: ({ logs }) => {
    if (logs) selectLogs(logs);
    else if (source?.kind === 'file') analyse(source);
    else truthWaiting();
  },
});
const views = mountViews(els.tabs, els.views, { engine, alerts, loadSample: () => els.sampleBtn.click(), addTruth: () => truth.open() });
onThemeChange(() => views.refresh());

// ---------------------------------------------------------------- options

/** Read and validate the options form. Returns { ok, options } or { ok: false, error, field }. */
function readOptions() {
  const raw = [els.lat, els.lon, els.height].map((el) => el.value.trim());
  const options = { ignore_checksums: els.ignore.checked };
  if (els.estimated.checked) options.include_estimated = true;
  [els.lat, els.lon, els.height, els.winFrom, els.winTo].forEach((el) => el.removeAttribute('aria-invalid'));
  els.windowError.textContent = '';
  // The window's ends: a number of seconds, or UTC text the core reads (calendar::parse_utc);
  // refused here only when it is neither a number nor shaped like a date and time.
  for (const [el, key] of [[els.winFrom, 'from'], [els.winTo, 'to']]) {
    const v = el.value.trim();
    if (v === '') continue;
    if (/^[+-]?(\d+\.?\d*|\.\d+)$/.test(v)) options[key] = Number(v);
    else if (/^\d{4}-\d{2}-\d{2}[T ]\d{2}:\d{2}/.test(v)) options[key] = v;
    else {
      el.setAttribute('aria-invalid', 'true');
      els.windowError.textContent = `${key === 'from' ? 'From' : 'To'}: a number of seconds from the first fix, or a UTC time such as 2017-05-25T15:10:00Z.`;
      return { ok: false, field: el, error: '', window: true };
    }
  }
  if (raw.every((v) => v === '')) return { ok: true, options };
  const empty = raw.findIndex((v) => v === '');
  const fields = [els.lat, els.lon, els.height];
  if (empty >= 0) return { ok: false, field: fields[empty], error: 'Give latitude, longitude and height, or leave all three empty to use the mean position.' };
  const [lat, lon, height] = raw.map(Number);
  if (!Number.isFinite(lat) || lat < -90 || lat > 90) return { ok: false, field: els.lat, error: 'Latitude must be a number of degrees between \u221290 and 90.' };
  if (!Number.isFinite(lon) || lon < -180 || lon > 180) return { ok: false, field: els.lon, error: 'Longitude must be a number of degrees between \u2212180 and 180.' };
  if (!Number.isFinite(height) || Math.abs(height) > 1e7) return { ok: false, field: els.height, error: 'Height must be a number of metres (ellipsoidal).' };
  options.reference = { lat_deg: lat, lon_deg: lon, height_m: height };
  return { ok: true, options };
}

function onOptionsChange() {
  const r = readOptions();
  els.refError.textContent = r.ok ? '' : r.error;
  if (!r.ok) { r.field.setAttribute('aria-invalid', 'true'); return; }
  // Re-run when the options really changed (a blur and a submit may both report one edit).
  if (source && runKey(source, r.options) !== lastRunKey) analyse(source);
}

const runKey = (src, options) => `${src.id}|${JSON.stringify(options)}|${truthKey(src)}`;
/** The truth a run of `src` goes with (a log file only), and what identifies it in runKey. */
const runTruth = (src) => (src.kind === 'file' ? truth.current() : null);
const truthKey = (src) => { const t = runTruth(src); return t ? `${t.file.name}|${t.file.size}|${t.file.lastModified}|${JSON.stringify(t.options)}` : ''; };

els.form.addEventListener('submit', (e) => { e.preventDefault(); onOptionsChange(); });
els.form.addEventListener('change', onOptionsChange);
/**
 * The reference fields' placeholders: the loaded log's reference (the summary's, the mean position
 * unless one was entered), or a neutral hint before a log is loaded.
 */
function showReference(ref) {
  const ok = ref && Number.isFinite(ref.lat_deg);
  els.lat.placeholder = ok ? ref.lat_deg.toFixed(7) : 'lat';
  els.lon.placeholder = ok ? ref.lon_deg.toFixed(7) : 'lon';
  els.height.placeholder = ok ? ref.height_m.toFixed(3) : 'height';
}
showReference(null);

// The skip link moves focus to the results (the selected view's panel), not only the scroll.
$('#skip-link').addEventListener('click', (e) => { e.preventDefault(); views.focusPanel(); });

els.refClear.addEventListener('click', () => {
  [els.lat, els.lon, els.height].forEach((el) => { el.value = ''; });
  onOptionsChange();
});

// ---------------------------------------------------------------- progress

let progressTimer = 0;
function showProgress(text, loaded, total) {
  els.progressLabel.textContent = text;
  if (total > 0) {
    els.progressBar.max = total;
    els.progressBar.value = loaded;
  } else {
    els.progressBar.removeAttribute('value'); // indeterminate
  }
  if (els.progress.hidden && !progressTimer) {
    // Only show the bar when the work takes a moment, so small logs do not flash it.
    progressTimer = setTimeout(() => { progressTimer = 0; els.progress.hidden = false; }, 120);
  }
}
function hideProgress() {
  clearTimeout(progressTimer);
  progressTimer = 0;
  els.progress.hidden = true;
}

function progressText(name, p) {
  if (p.phase === 'truth') return `Reading the ground truth: ${formatBytes(p.loaded)} of ${formatBytes(p.total)}`;
  if (p.phase === 'generating') return 'Generating the synthetic 24-hour log in this browser\u2026';
  if (p.phase === 'finishing') return 'Computing errors and statistics\u2026';
  const pct = p.total > 0 ? ` (${Math.floor((100 * p.loaded) / p.total)} %)` : '';
  return `Reading ${name}: ${formatBytes(p.loaded)} of ${formatBytes(p.total)}${pct}`;
}

// ---------------------------------------------------------------- running

let source = null;
let runSeq = 0;
let lastRunKey = null;
let sourceSeq = 0;

async function analyse(src) {
  const opts = readOptions();
  if (!opts.ok) {
    els.refError.textContent = opts.error;
    opts.field.setAttribute('aria-invalid', 'true');
    opts.field.focus();
    return;
  }
  source = src;
  const truthRun = runTruth(src);
  // Against a truth the errors are about it: no reference position.
  els.refFieldset.disabled = Boolean(truthRun);
  els.refTruthNote.hidden = !truthRun;
  if (truthRun) delete opts.options.reference;
  lastRunKey = runKey(src, opts.options);
  const seq = ++runSeq;
  alerts.clear('error'); alerts.clear('warning'); alerts.clear('info');
  if (engine.fatal) {
    alerts.show({ kind: 'error', id: 'engine', title: 'The analysis engine could not start', message: engine.fatal.message });
    return;
  }
  const name = src.kind === 'file' ? src.file.name : 'the sample';
  els.views.setAttribute('aria-busy', 'true');
  document.body.dataset.state = 'running';
  showProgress(src.kind === 'sample' ? progressText(name, { phase: 'generating' }) : `Reading ${name}\u2026`, 0, src.kind === 'file' ? src.file.size : 0);
  try {
    const res = await engine.run(
      src.kind === 'file' ? { kind: 'file', file: src.file, truth: truthRun } : { kind: 'sample', params: SAMPLE_PARAMS },
      opts.options,
      (p) => { if (seq === runSeq) showProgress(progressText(name, p), p.loaded, p.total); },
    );
    if (res.cancelled || seq !== runSeq) return;
    hideProgress();
    views.update(res);
    compareLogs(src, opts.options, seq);
    poolLogs(res, src, opts.options, seq);
    showReference(res.summary.reference);
    els.srStatus.textContent = `Analysed ${name}: ${formatInt(res.summary.fixed_epochs)} fixed epochs of ${formatInt(res.summary.epochs)}.`;
    reportProblems(res, name);
    if (src.kind === 'sample' && truth.current()) alerts.show({ kind: 'info', id: 'truth', title: 'The ground truth is not used with the sample', message: 'The synthetic sample is a static receiver with its own errors; choose or drop the log the truth belongs to.' });
    document.body.dataset.state = 'done';
  } catch (err) {
    if (seq !== runSeq) return;
    hideProgress();
    views.clear();
    els.ensemblePick.hidden = true;
    showReference(null);
    document.body.dataset.state = 'error';
    if (!err.fatal) alerts.show({ kind: 'error', title: `Could not analyse ${name}`, message: err.message });
  } finally {
    if (seq === runSeq) els.views.removeAttribute('aria-busy');
  }
}

// Several logs at once (issue 13): the Compare view shows them side by side (its tab appears),
// the other views the first one.
function compareLogs(src, options, seq) {
  const files = src.files || [];
  const cmp = views.view('compare');
  views.available('compare', files.length > 1);
  if (files.length < 2) { cmp.show(null); return; }
  alerts.show({ kind: 'info', id: 'several', title: `${files.length} logs loaded`, message: `The Compare view shows them side by side, and the Spectra and Identification views pool the logs of one sampling rate as an ensemble; the other views show the first, ${files[0].name}.` });
  cmp.computing(files.length);
  engine.request('compare', { files, options }).then((v) => {
    if (seq === runSeq && !v?.cancelled) cmp.show(v);
  }, (err) => {
    if (seq !== runSeq) return;
    cmp.failed();
    alerts.show({ kind: 'error', title: 'Could not compare the logs', message: err.message });
  });
}

// Several logs of one receiver (issue 13): the core groups them by sampling interval and the
// Spectra and Identification views pool one group, the first log's unless the user picks another.
function poolLogs(res, src, options, seq) {
  const files = src.files || [];
  clear(els.ensemblePick);
  els.ensemblePick.hidden = true;
  if (files.length < 2) return;
  const pool = (group) => {
    const ensemble = { files: group.logs.map((i) => files[i]), options };
    for (const id of ['spectra', 'identify']) views.view(id).update({ ...res, ensemble });
  };
  engine.request('rateGroups', { files, options }, { channel: 'rateGroups' }).then((groups) => {
    if (seq !== runSeq || groups?.cancelled) return;
    if (groups.length > 1) showGroups(groups, files, pool);
    pool(groups[0]);
  }, (err) => {
    if (seq !== runSeq) return;
    alerts.show({ kind: 'error', title: 'Could not group the logs by rate', message: err.message });
  });
}

/** The rate groups as a select (logs at different rates are not pooled): the chosen one is pooled. */
function showGroups(groups, files, pool) {
  const label = (g) => `${g.interval_s > 0 ? `${formatHz(1 / g.interval_s)} (every ${g.interval_s} s)` : 'no sampling interval'}: ${g.logs.map((i) => files[i].name).join(', ')}`;
  const field = selectField('ensemble-group', 'Logs pooled in the Spectra and Identification views', groups.map((g, k) => [k, label(g)]), 0,
    `These ${formatInt(files.length)} logs were recorded at ${formatInt(groups.length)} different rates; only logs of one rate are pooled.`);
  field.querySelector('select').addEventListener('change', (e) => pool(groups[Number(e.target.value)]));
  els.ensemblePick.append(h('form', { attrs: { 'aria-label': 'Ensemble' } }, field));
  els.ensemblePick.hidden = false;
}

function reportProblems({ summary }, name) {
  const b = lineBreakdown(summary);
  if (!(summary.fixed_epochs > 0)) {
    let message;
    if (!summary.lines) message = 'The file is empty: it has no text lines.';
    else if (!Object.keys(summary.sentences || {}).length) {
      message = `None of its ${formatInt(summary.lines)} lines is an NMEA 0183 sentence (text lines such as $GPGGA,\u2026*hh). Is this an NMEA log?`;
    } else {
      message = `${formatInt(summary.lines)} lines read (${formatInt(b.rejected)} rejected, ${formatInt(b.notUsed)} not used) and ${formatInt(summary.epochs)} epochs found, but none has a position fix (GGA quality \u2265 1, RMC status A, \u2026).`;
    }
    alerts.show({ kind: 'error', title: `No usable positions in ${name}`, message, details: 'The log health below shows what was read and why lines were dropped.' });
    return;
  }
  // The truth's velocity (issue 12): without its own, the page names the option that may give it.
  const noVelocity = summary.warnings?.find((w) => w.code === 'truth_velocity_from_differences');
  const truthBad = summary.truth?.diagnostics?.some((d) => d.reason === 'bad_checksum');
  if (noVelocity && truthBad && !truth.ignoreChecksums) {
    alerts.show({ kind: 'warning', id: 'truth-velocity', title: 'The ground truth has no velocity of its own', message: noVelocity.message, details: 'Tick \u201cIgnore the truth\u2019s checksums\u201d (under the ground truth above) to use its lines that failed their checksums.' });
  }
  const bad = summary.rejected?.bad_checksum || 0;
  if (!els.ignore.checked && bad > 0 && bad >= 0.2 * summary.lines) {
    alerts.show({ kind: 'warning', title: `${formatInt(bad)} lines failed the checksum`, message: 'If the logger altered the lines but the data are good, tick \u201cIgnore checksums\u201d to use them.' });
  }
}

// ---------------------------------------------------------------- input

/** Files chosen or dropped: the truth among them (truth-input.js), then the logs. */
async function selectFiles(files) {
  if (!files.length) return;
  selectLogs(await truth.route(files));
}

/** One log, or several (the first in every view, all of them in the Compare view). */
function selectLogs(files) {
  if (!files.length) { truthWaiting(); return; }
  analyse({ kind: 'file', file: files[0], files, id: ++sourceSeq });
}

/** A truth with no log file to go with yet. */
function truthWaiting() {
  const t = truth.current();
  if (t) alerts.show({ kind: 'info', id: 'truth', title: `Ground truth ${t.file.name} added`, message: 'Now choose or drop the log of the receiver it is the truth of: its errors are then against this truth.' });
}

els.fileInput.addEventListener('change', () => {
  selectFiles([...(els.fileInput.files || [])]);
  els.fileInput.value = ''; // choosing the same file again still triggers a run
});

els.sampleBtn.addEventListener('click', () => analyse({ kind: 'sample', id: ++sourceSeq }));

// Drag and drop anywhere on the page.
const hasFiles = (e) => !!e.dataTransfer && Array.from(e.dataTransfer.types || []).includes('Files');
let dragDepth = 0;
document.addEventListener('dragenter', (e) => {
  if (!hasFiles(e)) return;
  e.preventDefault();
  dragDepth++;
  els.overlay.hidden = false;
});
document.addEventListener('dragover', (e) => {
  if (!hasFiles(e)) return;
  e.preventDefault();
  e.dataTransfer.dropEffect = 'copy';
});
document.addEventListener('dragleave', (e) => {
  if (!hasFiles(e)) return;
  dragDepth = Math.max(0, dragDepth - 1);
  if (!dragDepth) els.overlay.hidden = true;
});
document.addEventListener('drop', (e) => {
  e.preventDefault(); // never let the browser navigate to the dropped file
  dragDepth = 0;
  els.overlay.hidden = true;
  const files = e.dataTransfer?.files;
  if (!files || !files.length) {
    alerts.show({ kind: 'warning', title: 'Nothing to read', message: 'Drop a log file (not text or a link).' });
    return;
  }
  selectFiles([...files]);
});
