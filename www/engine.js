// Main-thread client of worker.js. One job at a time: starting a new run supersedes the previous
// one (its promise resolves with { cancelled: true }).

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
      job.resolve({ summary: msg.summary, series: msg.series, meta: msg.meta });
    } else if (msg.type === 'error') {
      this.jobs.delete(msg.id);
      job.reject(new EngineError(msg.message));
    }
  }

  /**
   * source: { kind: 'file', file: File } | { kind: 'sample', params }
   * options: { reference?: { lat_deg, lon_deg, height_m }, ignore_checksums?: boolean }
   */
  run(source, options, onProgress) {
    if (this.fatal) return Promise.reject(this.fatal);
    for (const job of this.jobs.values()) job.resolve({ cancelled: true });
    this.jobs.clear();
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.jobs.set(id, { resolve, reject, onProgress });
      try {
        this.worker.postMessage({ type: 'run', id, source, options });
      } catch (e) {
        this.jobs.delete(id);
        reject(new EngineError(`Could not hand the log to the worker (${e.message}).`));
      }
    });
  }
}
