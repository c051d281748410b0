// Equations in plain HTML (sub/superscripts, matrices as CSS grids): no MathJax, nothing from
// outside the page's origin, no innerHTML. Used by the Teaching and Filter views.

import { h } from './dom.js';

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
