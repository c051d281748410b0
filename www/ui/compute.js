// The compute lifecycle of a view that asks the worker (Spectra, Planner, Identification, Filter,
// Teaching). What is to be computed is marked dirty (a new log, an input changed); it is computed
// only while the view is visible, DEBOUNCE_MS after the last change (at once when the view is
// shown); the requests are tracked until none is pending and no change waits, when the view
// settles: 'done', or 'error' when a request failed or the inputs were invalid. Replies to requests
// made before the last reset (an older log) and jobs superseded in their channel are dropped. The
// state is shown on the panel and the page (WorkState: data-state, aria-busy).

import { WorkState } from './busy.js';

export const DEBOUNCE_MS = 250;

export class Computing {
  /**
   * run(parts): compute `parts` (the Set of what is dirty, in the view's own names), asking the
   * worker through track(); return false when the inputs are invalid (nothing is asked).
   * settle(failed): optional, called when the last reply is in, before the state is set.
   * dirty: what is to be computed before anything changes (default: nothing, until reset()).
   */
  constructor(panel, { run, settle = () => {}, dirty = [] }) {
    this.panel = panel;
    this.work = new WorkState(panel);
    this.run = run;
    this.onSettle = settle;
    this.dirty = new Set(dirty);
    this.shown = false;
    this.timer = 0;
    this.pending = 0;
    this.failed = false;
    this.generation = 0;
  }

  /** A new log (or none): drop what is in flight and waiting, and compute `parts` (once visible). */
  reset(parts = []) {
    clearTimeout(this.timer);
    this.timer = 0;
    this.generation++;
    this.dirty = new Set(parts);
    // After the caller's own bookkeeping (app.js marks the run done right after update()).
    if (this.shown && this.dirty.size) queueMicrotask(() => this.compute());
  }

  /** The view has nothing to compute for this log: it is done. */
  idle() {
    if (this.work.running) this.work.finish('done');
    else this.panel.dataset.state = 'done';
  }

  /** An input changed: compute `part` after the debounce (the view shows it is working at once). */
  changed(part = 'all') {
    this.dirty.add(part);
    if (!this.shown) return;
    this.work.start();
    clearTimeout(this.timer);
    this.timer = setTimeout(() => { this.timer = 0; this.compute(); }, DEBOUNCE_MS);
  }

  /**
   * The view's tab was selected (true) or left (false). Leaving it drops a computation still
   * waiting for its debounce (its parts stay dirty, computed when the view is shown again), so
   * a hidden view never computes.
   */
  visible(on) {
    this.shown = on;
    if (!on && this.timer) {
      clearTimeout(this.timer);
      this.timer = 0;
      if (!this.pending) this.settle();
    }
    if (on && this.dirty.size) {
      this.work.start();
      this.compute();
    }
  }

  compute() {
    clearTimeout(this.timer);
    this.timer = 0;
    if (!this.dirty.size) { if (!this.pending) this.settle(); return; }
    const parts = this.dirty;
    this.dirty = new Set();
    this.failed = false;
    this.work.start();
    if (this.run(parts) === false) this.failed = true;
    if (!this.pending && !this.timer) this.settle();
  }

  /**
   * Follow a request: onValue(value) when it answers (unless superseded or for an older log),
   * onError(message) when it fails (unless stale); the view settles when the last one is in.
   */
  track(promise, onValue, onError) {
    const generation = this.generation;
    this.pending++;
    this.work.start();
    return promise
      .then((v) => { if (!v?.cancelled && generation === this.generation) onValue(v); })
      .catch((e) => {
        if (e?.stale || generation !== this.generation) return;
        this.failed = true;
        onError(e?.message || String(e));
      })
      .finally(() => {
        this.pending--;
        if (!this.pending && !this.timer) this.settle();
      });
  }

  settle() {
    this.onSettle(this.failed);
    this.work.finish(this.failed ? 'error' : 'done');
  }
}
