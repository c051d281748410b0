// Tiny DOM helpers. No innerHTML anywhere: every node is built with createElement so that no
// markup or inline style attribute (blocked by the page's Content-Security-Policy) can sneak in.

/**
 * Create an element. `props` keys: class, text, dataset (object), attrs (object), on (object of
 * event listeners), hidden, and any other key is set as a DOM property (id, type, value, ...).
 * Children may be nodes, strings, arrays, or null/false (skipped).
 */
export function h(tag, props = {}, ...children) {
  const el = document.createElement(tag);
  for (const [key, value] of Object.entries(props || {})) {
    if (value == null || value === false) continue;
    switch (key) {
      case 'class': el.className = Array.isArray(value) ? value.filter(Boolean).join(' ') : value; break;
      case 'text': el.textContent = value; break;
      case 'dataset': Object.assign(el.dataset, value); break;
      case 'attrs': for (const [a, v] of Object.entries(value)) if (v != null && v !== false) el.setAttribute(a, v === true ? '' : String(v)); break;
      case 'on': for (const [ev, fn] of Object.entries(value)) el.addEventListener(ev, fn); break;
      default: el[key] = value;
    }
  }
  append(el, children);
  return el;
}

export function append(el, children) {
  for (const child of children.flat(Infinity)) {
    if (child == null || child === false) continue;
    el.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return el;
}

export function clear(el) {
  while (el.firstChild) el.firstChild.remove();
  return el;
}

export const $ = (sel, root = document) => root.querySelector(sel);

let uid = 0;
/** A page-unique id with a readable prefix, for aria-labelledby / aria-describedby wiring. */
export const uniqueId = (prefix) => `${prefix}-${++uid}`;
