// Work state of the views that compute in the worker (through compute.js), for people (aria-busy) and
// tests: the view's panel gets data-state="running"|"done"|"error", and so does body[data-state]
// (running while any view works; the last outcome afterwards), as app.js does for reading a log.

const active = new Set();

export class WorkState {
  constructor(el) { this.el = el; }

  /** Mark the view as working (idempotent until finish). */
  start() {
    active.add(this);
    this.el.dataset.state = 'running';
    this.el.setAttribute('aria-busy', 'true');
    document.body.dataset.state = 'running';
  }

  /** outcome: 'done' | 'error' */
  finish(outcome = 'done') {
    if (!active.has(this)) return;
    active.delete(this);
    this.el.dataset.state = outcome;
    this.el.removeAttribute('aria-busy');
    if (!active.size) document.body.dataset.state = outcome;
  }

  get running() { return active.has(this); }
}
