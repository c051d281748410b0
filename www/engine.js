// Main-thread client of worker.js. Jobs are grouped in channels ('run' for reading a log, one per
// kind of computation otherwise): a new job supersedes the pending one of its channel, whose promise
// resolves with { cancelled: true }. The worker works through its queue in order and skips jobs that
// a newer one of the same channel has superseded. When the core fails beyond use (a trap: a panic or
// a failed allocation; an exhausted memory: the worker's error says `restart`) or the worker dies
// after it was ready, the worker is replaced by a new one (the wasm loaded again): the jobs in
// flight are rejected with the reason, onStatus hears { state: 'restarted', message }, and the page
// stays usable for the next file.

export class EngineError extends Error {
  constructor(message, { fatal = false } = {}) {
    super(message);
    this.name = 'EngineError';
    this.fatal = fatal;
  }
}

export class Engine {
  /** `onStatus({ state: 'loading'|'ready'|'failed'|'restarted', version?, message? })` */
  constructor(workerUrl, onStatus = () => {}) {
    this.workerUrl = workerUrl;
    this.onStatus = onStatus;
    this.jobs = new Map();
    this.nextId = 1;
    this.fatal = null;
    this.version = null;
    /** The core's constants, once it is ready: { version, table2 } (the paper's Table 2 from wasm table2()). */
    this.ready = new Promise((resolve, reject) => { this.readyFns = { resolve, reject }; });
    this.ready.catch(() => {}); // a failure is reported through onStatus
    this.start();
  }

  /** Starts a worker (the first, or one replacing a broken one). */
  start() {
    this.onStatus({ state: 'loading' });
    this.started = false;
    let worker;
    try {
      worker = new Worker(this.workerUrl, { type: 'module', name: 'gpsnoise' });
    } catch (e) {
      this.fail(`This browser could not start the background worker (${e.message}). A recent Chrome, Edge, Firefox or Safari is needed.`);
      return;
    }
    this.worker = worker;
    // Events of a replaced worker are ignored.
    worker.addEventListener('message', (ev) => { if (worker === this.worker) this.onMessage(ev.data || {}); });
    worker.addEventListener('error', (ev) => {
      ev.preventDefault?.();
      if (worker !== this.worker) return;
      const detail = ev.message ? `: ${ev.message}` : ' (its script could not be loaded)';
      if (this.started) this.restart(`The background worker failed${detail}; it has been restarted.`);
      else this.fail(`The background worker failed${detail}.`);
    });
    worker.addEventListener('messageerror', () => {
      if (worker === this.worker) this.rejectAll(new EngineError('A message from the background worker could not be read.'));
    });
  }

  /** Replaces a broken worker: the jobs in flight fail with `message`, a new worker loads the core. */
  restart(message) {
    this.worker.terminate();
    this.rejectAll(new EngineError(message));
    this.onStatus({ state: 'restarted', message });
    this.start();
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
        this.started = true;
        this.version = msg.version;
        this.readyFns.resolve({ version: msg.version, table2: msg.table2 });
        this.onStatus({ state: 'ready', version: msg.version });
        return;
      case 'fatal':
        this.fail(msg.message);
        return;
      default: break;
    }
    if (msg.type === 'error' && msg.restart) { this.restart(msg.message); return; } // rejects the job too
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
