// Shared pieces of the Teaching and Filter views: the filters' names and colours, small layout
// helpers, and equations written in plain HTML (sub/superscripts, matrices as CSS grids): no
// MathJax, nothing from outside the page's origin, no innerHTML.

import { h, uniqueId } from '../ui/dom.js';

export const METHODS = [
  { id: 'hybrid', label: 'Hybrid', long: 'Hybrid (augmentation + differencing, derived right)', color: '--kf-hybrid', style: 'line' },
  { id: 'bryson-henrikson', label: 'Bryson\u2013Henrikson', long: 'Bryson\u2013Henrikson measurement differencing', color: '--kf-bh', style: 'dash' },
  { id: 'augmented', label: 'Augmented', long: 'State augmentation, perfect measurement regularised by \u03b5', color: '--kf-augmented', style: 'thin' },
  { id: 'naive', label: 'Naive', long: 'Naive: e treated as white noise', color: '--kf-naive', style: 'line' },
  { id: 'hybrid-printed', label: 'Hybrid, printed R/S', long: 'Hybrid with the paper\u2019s printed R (67) and S (68)', color: '--kf-printed', style: 'line' },
  { id: 'rts', label: 'RTS smoother', long: 'Rauch\u2013Tung\u2013Striebel smoother on the hybrid (whole run)', color: '--kf-rts', style: 'line' },
];
export const METHOD = Object.fromEntries(METHODS.map((m) => [m.id, m]));

/** Colours of the filters (CSS custom properties, light/dark), plus truth and measurements. */
export function kalmanColors() {
  const cs = getComputedStyle(document.documentElement);
  const get = (v, fallback) => cs.getPropertyValue(v).trim() || fallback;
  const c = { truth: get('--kf-truth', '#222'), meas: get('--kf-meas', '#999') };
  for (const m of METHODS) c[m.id] = get(m.color, '#888');
  return c;
}

export function card(title, sub, ...content) {
  const id = uniqueId('card');
  return h('section', { class: 'card', attrs: { 'aria-labelledby': id } },
    h('h2', { id, text: title }),
    sub ? h('p', { class: 'card-sub', text: sub }) : null,
    ...content);
}

/**
 * Text with subscripts and superscripts: "z_{c}(k) − Ψ z_{c}(k−1)", "e^{−βΔt}". Only braced
 * groups are raised or lowered; everything else is literal Unicode.
 */
export function math(text) {
  const out = [];
  const re = /([_^])\{([^}]*)\}/g;
  let last = 0, m;
  while ((m = re.exec(text))) {
    if (m.index > last) out.push(text.slice(last, m.index));
    out.push(h(m[1] === '_' ? 'sub' : 'sup', { text: m[2] }));
    last = re.lastIndex;
  }
  if (last < text.length) out.push(text.slice(last));
  return out;
}

/** A matrix as a bracketed CSS grid: rows of cell strings (each through math()). */
export function matrix(rows) {
  const n = Math.max(...rows.map((r) => r.length));
  return h('span', { class: ['mat', `mat-c${n}`], attrs: { role: 'math' } },
    rows.flatMap((r) => r.map((cell) => h('span', { class: 'mat-cell' }, math(String(cell))))));
}

/** One displayed equation: parts are strings (through math()) or nodes (matrices). */
export function eq(...parts) {
  return h('div', { class: 'eq' }, parts.map((p) => (typeof p === 'string' ? math(p) : p)));
}

/** A paragraph whose strings go through math(). */
export function para(...parts) {
  return h('p', { class: 'prose' }, parts.map((p) => (typeof p === 'string' ? math(p) : p)));
}

export function numberField(id, label, value, { help, step = 'any', min, max } = {}) {
  return h('div', { class: 'field' },
    h('label', { attrs: { for: id } }, math(label)),
    h('input', { id, name: id, type: 'number', step, min, max, value: value == null ? '' : String(value), attrs: { inputmode: 'decimal', autocomplete: 'off' } }),
    help ? h('p', { class: 'field-help' }, math(help)) : null);
}

/**
 * Upper 95 % two-sided band of the mean of n independent χ²(dof) values (Wilson–Hilferty:
 * χ²_p(k) ≈ k(1 − 2/(9k) + z√(2/(9k)))³, very close for the large k = n·dof here).
 */
export function chi2MeanBand(dof, n, z = 1.959963984540054) {
  const k = dof * n;
  const q = (zz) => k * (1 - 2 / (9 * k) + zz * Math.sqrt(2 / (9 * k))) ** 3;
  return [q(-z) / n, q(z) / n];
}
