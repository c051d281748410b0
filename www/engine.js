// Main-thread client of worker.js. Jobs are grouped in channels ('run' for reading a log, one per
// kind of computation otherwise): a new job supersedes the pending one of its channel, whose promise
// resolves with { cancelled: true }. The worker works through its queue in order and skips jobs that
// a newer one of the same channel has superseded.

export class EngineError extends Error {
  constructor(message, { fatal = false } = {}) {
    super(message);
    this.name = 'EngineError';
    this.fatal = fatal;
  }
}

export class Engine {
  /** `onStatus({ state: 'loading'|'ready'|'failed', version?, message? })` */
  constructor(workerUrl, onStatus = () => {}) {
    this.onStatus = onStatus;
    this.jobs = new Map();
    this.nextId = 1;
    this.fatal = null;
    this.version = null;
    /** The core's constants, once it is ready: { version, table2 } (the paper's Table 2 from wasm table2()). */
    this.ready = new Promise((resolve, reject) => { this.readyFns = { resolve, reject }; });
    this.ready.catch(() => {}); // a failure is reported through onStatus
    onStatus({ state: 'loading' });
    try {
      this.worker = new Worker(workerUrl, { type: 'module', name: 'gpsnoise' });
    } catch (e) {
      this.fail(`This browser could not start the background worker (${e.message}). A recent Chrome, Edge, Firefox or Safari is needed.`);
      return;
    }
    this.worker.addEventListener('message', (ev) => this.onMessage(ev.data || {}));
    this.worker.addEventListener('error', (ev) => {
      ev.preventDefault?.();
      const detail = ev.message ? `: ${ev.message}` : ' (its script could not be loaded)';
      this.fail(`The background worker failed${detail}.`);
    });
    this.worker.addEventListener('messageerror', () => {
      this.rejectAll(new EngineError('A message from the background worker could not be read.'));
    });
  }

  fail(message) {
    this.fatal = new EngineError(message, { fatal: true });
    this.readyFns.reject(this.fatal);
    this.rejectAll(this.fatal);
    this.onStatus({ state: 'failed', message });
  }

  rejectAll(err) {
    for (const job of this.jobs.values()) job.reject(err);
    this.jobs.clear();
  }

  onMessage(msg) {
    switch (msg.type) {
      case 'ready':
        this.version = msg.version;
        this.readyFns.resolve({ version: msg.version, table2: msg.table2 });
        this.onStatus({ state: 'ready', version: msg.version });
        return;
      case 'fatal':
        this.fail(msg.message);
        return;
      default: break;
    }
    const job = this.jobs.get(msg.id);
    if (!job) return; // superseded
    if (msg.type === 'progress') {
      job.onProgress?.(msg);
    } else if (msg.type === 'result') {
      this.jobs.delete(msg.id);
      job.resolve(job.channel === 'run' ? { summary: msg.summary, series: msg.series, epochs: msg.epochs, track: msg.track, meta: msg.meta } : msg.value);
    } else if (msg.type === 'error') {
      this.jobs.delete(msg.id);
      const err = new EngineError(msg.message);
      err.stale = !!msg.stale;
      job.reject(err);
    }
  }

  /**
   * source: { kind: 'file', file: File, truth?: { file: File, options } } | { kind: 'sample', params }
   * options: { reference?: { lat_deg, lon_deg, height_m }, ignore_checksums?: boolean }
   */
  run(source, options, onProgress) {
    return this.post('run', { source, options }, { onProgress, what: 'the log' });
  }

  /**
   * A computation on the worker's current log or on given numbers:
   *   'psd' | 'allan' | 'acf'  { log_id, axes: ['north_m', …], options }  → { log_id, dt_s, results: { axis: object | { error } } }
   *   'plan' { options } (an options object, or an array of them) → the plan (or an array of plans)
   *   'planFigure' { options } | 'planMonteCarlo' { options } → their objects
   *   'paperSim' { options } → the simulation for the Teaching view (work/kalman.js)
   *   'filterLog' { log_id, options } → the filtered log for the Filter view (work/kalman.js)
   *   'compare' { files: [File, …], options } → { comparison, logs } for the Compare view (work/compare.js)
   * Resolves with the worker's value, or { cancelled: true } when a newer job of `channel` came first.
   */
  request(type, payload = {}, { channel = type } = {}) {
    return this.post(type, payload, { channel, what: 'the request' });
  }

  post(type, payload, { channel = type, onProgress, what }) {
    if (this.fatal) return Promise.reject(this.fatal);
    for (const [jid, job] of this.jobs) {
      if (job.channel !== channel) continue;
      job.resolve({ cancelled: true });
      this.jobs.delete(jid);
    }
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.jobs.set(id, { resolve, reject, onProgress, channel });
      try {
        this.worker.postMessage({ ...payload, type, id, channel });
      } catch (e) {
        this.jobs.delete(id);
        reject(new EngineError(`Could not hand ${what} to the worker (${e.message}).`));
      }
    });
  }
}
