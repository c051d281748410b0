// The ground truth beside the log (issue 12), main thread: the "Add a ground truth…" input, the
// chip that names the truth (its × removes it), the truth's options (keep offsets, ignore its
// checksums), and for several files chosen or dropped at once which of them is the truth: a
// .pos or CSV is told by the core (the worker's truthFormats), an NMEA truth is marked by the
// user in a small log / truth choice per file. The worker reads the truth (work/truth.js).

import { h, clear, $ } from './ui/dom.js';
import { formatBytes } from './ui/format.js';

/** Formats only a truth has (an NMEA file may be either a log or a truth). */
const TRUTH_ONLY = new Set(['rtklib_pos', 'csv']);

/**
 * `engine`: the worker's client; `onChange({ logs? })` when the user changed the truth, its
 * options or the files' roles (`logs`: the files that are now the logs, after a role choice).
 */
export function createTruthInput({ engine, onChange }) {
  const els = {
    input: $('#truth-input'),
    chip: $('#truth-chip'),
    options: $('#truth-options'),
    keep: $('#truth-keep-offsets'),
    ignore: $('#truth-ignore-checksums'),
    roles: $('#roles'),
  };
  let file = null;
  let roleSeq = 0;

  function set(f) {
    file = f;
    clear(els.chip);
    els.chip.hidden = !f;
    els.options.hidden = !f;
    if (!f) return;
    const remove = h('button', { type: 'button', class: 'chip-remove', attrs: { 'aria-label': `Remove the ground truth ${f.name}` }, text: '\u00d7' });
    remove.addEventListener('click', () => { hideRoles(); set(null); els.input.focus(); onChange({}); });
    els.chip.append(h('span', { class: 'chip', dataset: { out: 'truth.file', value: f.name } },
      h('span', { class: 'chip-label', text: 'Ground truth' }),
      h('span', { class: 'chip-name', text: f.name }),
      h('span', { class: 'chip-size', text: formatBytes(f.size) }),
      remove));
  }

  function hideRoles() {
    roleSeq++;
    clear(els.roles);
    els.roles.hidden = true;
  }

  /** The log / truth choice for files none of which the core could tell to be a truth. */
  function showRoles(files) {
    hideRoles();
    const seq = roleSeq;
    els.roles.append(h('legend', { text: 'Is one of these files the ground truth?' }));
    files.forEach((f, i) => {
      const name = `role-${seq}-${i}`;
      const radio = (value, label) => {
        const input = h('input', { type: 'radio', name, value, id: `${name}-${value}`, checked: value === 'log' });
        input.addEventListener('change', () => choose(files, i, value));
        return h('span', { class: 'role-choice' }, input, h('label', { htmlFor: `${name}-${value}`, text: label }));
      };
      els.roles.append(h('div', { class: 'role-row', dataset: { file: f.name } },
        h('span', { class: 'role-name', text: f.name }), h('span', { class: 'role-choices' }, radio('log', 'log'), radio('truth', 'truth'))));
    });
    els.roles.hidden = false;
  }

  /** File i takes `role`; a second truth is not allowed, so the others become logs. */
  function choose(files, i, role) {
    if (role === 'truth') {
      els.roles.querySelectorAll('.role-row').forEach((row, k) => {
        if (k !== i) row.querySelector('input[value="log"]').checked = true;
      });
      set(files[i]);
    } else if (file === files[i]) {
      set(null);
    }
    const logs = files.filter((f) => f !== file);
    onChange({ logs });
  }

  /**
   * The logs among `files` (chosen or dropped together): a file the core reads as a .pos or CSV
   * becomes the truth (the first such; the others stay logs), several NMEA files get the role
   * choice. Resolves with the logs (maybe none: a truth alone waits for its log).
   */
  async function route(files) {
    hideRoles();
    let kinds;
    try {
      kinds = await engine.request('truthFormats', { files });
    } catch {
      return files; // the log's own reading will say what is wrong
    }
    if (!Array.isArray(kinds)) return files; // superseded
    const t = kinds.findIndex((k) => TRUTH_ONLY.has(k));
    if (t >= 0) {
      set(files[t]);
      return files.filter((_, i) => i !== t);
    }
    if (files.length > 1) showRoles(files);
    return files;
  }

  els.input.addEventListener('change', () => {
    const f = els.input.files?.[0];
    els.input.value = ''; // choosing the same file again still counts
    if (!f) return;
    hideRoles();
    set(f);
    onChange({});
  });
  for (const el of [els.keep, els.ignore]) el.addEventListener('change', () => { if (file) onChange({}); });

  return {
    /** The truth and its options for a run, or null. */
    current: () => (file ? { file, options: { keep_offsets: els.keep.checked, ignore_checksums: els.ignore.checked } } : null),
    /** Opens the file chooser (the moving-log notice's button). */
    open: () => els.input.click(),
    route,
    get ignoreChecksums() { return els.ignore.checked; },
  };
}
