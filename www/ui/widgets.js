// The page's recurring pieces, built once: a card, a view's empty state, form fields (select,
// number), key-value and data tables, a file download, and one warning of the core as a list item.
// Labels and help texts may be strings or nodes (e.g. from math() for sub- and superscripts).

import { h, uniqueId } from './dom.js';

/** A titled card: <section class="card"> labelled by its heading, with an optional subtitle. */
export function card(title, sub, ...content) {
  const id = uniqueId('card');
  return h('section', { class: 'card', attrs: { 'aria-labelledby': id } },
    h('h2', { id, text: title }),
    sub ? h('p', { class: 'card-sub', text: sub }) : null,
    ...content);
}

/** What a view shows when it has nothing to show: a title, a sentence, and "Try the sample" when `loadSample` is given. */
export function emptyState(title, text, loadSample) {
  return h('div', { class: 'empty' },
    h('h2', { text: title }),
    h('p', { text }),
    loadSample ? h('p', { class: 'empty-action' }, h('button', { type: 'button', class: 'btn', text: 'Try the sample', on: { click: loadSample } })) : null);
}

/** A labelled <select> of [value, text] options, `value` selected. */
export function selectField(id, label, options, value, help) {
  return h('div', { class: 'field' },
    h('label', { attrs: { for: id } }, label),
    h('select', { id, name: id },
      options.map(([v, text]) => h('option', { value: String(v), text, selected: String(v) === String(value) }))),
    help ? h('p', { class: 'field-help' }, help) : null);
}

/** A labelled number input (`value` null: empty). */
export function numberField(id, label, value, { help, step = 'any', min, max, placeholder } = {}) {
  return h('div', { class: 'field' },
    h('label', { attrs: { for: id } }, label),
    h('input', {
      id, name: id, type: 'number', step, min, max, placeholder,
      value: value == null ? '' : String(value), attrs: { inputmode: 'decimal', autocomplete: 'off' },
    }),
    help ? h('p', { class: 'field-help' }, help) : null);
}

/** A row of a key-value table: the label (with an optional hint under it) and the value's cell. */
export const kv = (label, cell, hint) => h('tr', {}, h('th', { scope: 'row' }, label, hint ? h('span', { class: 'hint', text: hint }) : null), cell);

/**
 * A wide table's horizontal scroller (classes `table-scroll` and `className`): focusable, so that
 * a keyboard can scroll it too, and a named region for screen readers.
 */
export const scroller = (className, ...children) => h('div', { class: ['table-scroll', className], attrs: { tabindex: '0', role: 'region', 'aria-label': 'table (scrolls sideways on a narrow screen)' } }, children);

/** A key-value table (class "data kv" and `className`) of kv() rows, with a caption unless it is null, in its horizontal scroller. */
export const kvTable = (className, caption, rows) => scroller(null, h('table', { class: ['data kv', className] },
  caption == null ? null : h('caption', {}, caption), h('tbody', {}, rows)));

/** A column heading of a data table: its text (or nodes), what it means (the tooltip), its class. */
export const colHead = (text, title, className = 'num') => h('th', { scope: 'col', class: className || null, title }, text);

/**
 * A data table in its horizontal scroller (so that a wide table scrolls inside its card): the
 * table's classes after `data`, an optional caption (text or nodes), the heading of the row-label
 * column `first`, the other column headings `cols` (colHead) and the body rows.
 */
export function dataTable({ className, caption, first, cols, rows }) {
  return scroller(null, h('table', { class: ['data', className] },
    caption == null ? null : h('caption', {}, caption),
    h('thead', {}, h('tr', {}, h('th', { scope: 'col', text: first }), cols)),
    h('tbody', {}, rows)));
}

/** Offer `text` as a file download. */
export function download(name, type, text) {
  downloadBlob(name, new Blob([text], { type }));
}

/** Offer a Blob as a file download (an object URL, revoked after a while). */
export function downloadBlob(name, blob) {
  const url = URL.createObjectURL(blob);
  const a = h('a', { href: url, download: name, hidden: true });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

/**
 * One warning of the core ({ code, message }: code a stable snake_case name of the core's
 * registry, src/codes.rs) as an <li>: its message (after `prefix: ` when given), data-code, and
 * with `out` the test hook data-out/data-value (the message).
 */
export function warningItem({ code, message }, { out, prefix, className } = {}) {
  const dataset = { code };
  if (out) Object.assign(dataset, { out, value: message });
  return h('li', { class: className, dataset, text: prefix ? `${prefix}: ${message}` : message });
}
