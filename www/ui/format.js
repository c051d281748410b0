// Number and value formatting, and the "field cell" convention used by tests:
// every displayed Summary value carries data-field="dotted.path.into.summary" and
// data-value="<full-precision value>" next to its human-friendly text.

import { h } from './dom.js';

const intFmt = new Intl.NumberFormat(undefined, { maximumFractionDigits: 0 });

export const DASH = '\u2014';

/** Look up a dotted path ("position.north.std_m", "diagnostics.0.count") in an object. */
export function getPath(obj, path) {
  let cur = obj;
  for (const key of path.split('.')) {
    if (cur == null) return undefined;
    cur = cur[key];
  }
  return cur;
}

export function formatInt(n) {
  return Number.isFinite(n) ? intFmt.format(n) : DASH;
}

/** Fixed decimals, but switch to fewer decimals for large magnitudes so numbers stay readable. */
export function formatFixed(x, decimals) {
  if (!Number.isFinite(x)) return DASH;
  const a = Math.abs(x);
  let d = decimals;
  if (a >= 1e5) d = 0; else if (a >= 1e3) d = Math.min(d, 1);
  const s = new Intl.NumberFormat(undefined, { minimumFractionDigits: d, maximumFractionDigits: d }).format(x);
  // Avoid "-0.000".
  return /^-[0.,\s]*$/.test(s) ? s.slice(1) : s.replace('-', '\u2212');
}

/** `x` with `digits` significant digits (at most 9 decimals, none from 10⁵ on). */
export function formatSignificant(x, digits = 3) {
  if (!Number.isFinite(x)) return DASH;
  const a = Math.abs(x);
  const d = a === 0 ? 0 : Math.min(9, Math.max(0, digits - 1 - Math.floor(Math.log10(a))));
  return formatFixed(x, d);
}

/**
 * A length in metres in the unit its size calls for, with `digits` significant digits: metres
 * from 1 m (4.31 m, 707 m), kilometres from 10 km, centimetres from 1 cm (48.3 cm), millimetres
 * below (4.80 mm, 0.480 mm). A cm-level receiver's CEP reads "1.23 cm", never "0.00 m".
 */
export function formatLength(m, digits = 3) {
  return scaled(m, digits, 'm');
}

/** A speed in m/s the same way: m/s, cm/s, mm/s. */
export function formatSpeed(mps, digits = 3) {
  return scaled(mps, digits, 'm/s');
}

/**
 * The unit for metres (`base` 'm') or metres per second ('m/s') of size `x`: { k, unit } with
 * the value in that unit x·k. A table whose column shares one unit takes it from its largest value.
 */
export function lengthUnit(x, base = 'm') {
  const a = Math.abs(x);
  const [k, prefix] = a >= 1e4 && base === 'm' ? [1e-3, 'k'] : !(a > 0) || a >= 1 ? [1, ''] : a >= 0.01 ? [100, 'c'] : [1000, 'm'];
  return { k, unit: prefix + base };
}

function scaled(x, digits, base) {
  if (!Number.isFinite(x)) return DASH;
  const { k, unit } = lengthUnit(x, base);
  return `${formatSignificant(x * k, digits)} ${unit}`;
}

export function formatBytes(n) {
  if (!Number.isFinite(n)) return DASH;
  if (n < 1024) return `${intFmt.format(n)} B`;
  const units = ['KiB', 'MiB', 'GiB', 'TiB'];
  let v = n, i = -1;
  do { v /= 1024; i++; } while (v >= 1024 && i < units.length - 1);
  return `${v.toFixed(v < 10 ? 2 : 1)} ${units[i]}`;
}

/** Seconds as "1 d 2 h 03 min 04.5 s" style, compact. */
export function formatDuration(s) {
  if (!Number.isFinite(s)) return DASH;
  const neg = s < 0; s = Math.abs(s);
  const d = Math.floor(s / 86400); s -= d * 86400;
  const hh = Math.floor(s / 3600); s -= hh * 3600;
  const mm = Math.floor(s / 60); s -= mm * 60;
  const secs = Number.isInteger(Math.round(s * 1000) / 1000) ? String(Math.round(s)) : s.toFixed(3).replace(/0+$/, '');
  const parts = [];
  if (d) parts.push(`${d} d`);
  if (d || hh) parts.push(`${hh} h`);
  if (d || hh || mm) parts.push(`${mm} min`);
  parts.push(`${secs} s`);
  return (neg ? '\u2212' : '') + parts.join(' ');
}

export function formatHz(hz) {
  if (!Number.isFinite(hz)) return DASH;
  return `${Number(hz.toPrecision(4))} Hz`;
}

/** Value kinds: how a Summary value is shown. */
const KINDS = {
  count: (v) => formatInt(v),
  bytes: (v) => `${formatInt(v)} (${formatBytes(v)})`,
  m: (v) => formatLength(v),
  height_m: (v) => `${formatFixed(v, 3)} m`, // a coordinate, to the millimetre
  mps: (v) => formatSpeed(v),
  deg: (v) => `${formatFixed(v, 8)}\u00b0`,
  seconds: (v) => formatDuration(v),
  secondsShort: (v) => `${formatFixed(v, v % 1 === 0 ? 0 : 3)} s`,
  hz: (v) => formatHz(v),
  bool: (v) => (v ? 'yes' : 'no'),
  text: (v) => String(v),
};

export function formatValue(value, kind = 'text') {
  if (value == null || (typeof value === 'number' && Number.isNaN(value))) return DASH;
  return (KINDS[kind] || KINDS.text)(value);
}

/** The raw value as stored in data-value: full precision (JS shortest round-trip form). */
export function rawValue(value) {
  if (value == null) return '';
  return String(value);
}

/**
 * A cell (td by default) showing summary[path] formatted as `kind`, with data-field / data-value.
 * `display` overrides the text (e.g. a friendlier wording of an enum).
 */
export function fieldCell(summary, path, kind, { tag = 'td', display, className } = {}) {
  const value = getPath(summary, path);
  const cell = h(tag, {
    class: ['num', className, value == null ? 'missing' : null],
    dataset: { field: path, value: rawValue(value) },
    text: display ?? formatValue(value, kind),
  });
  if (value == null) cell.title = 'not available in this log';
  return cell;
}

const SUP = { '-': '\u207b', 0: '\u2070', 1: '\u00b9', 2: '\u00b2', 3: '\u00b3', 4: '\u2074', 5: '\u2075', 6: '\u2076', 7: '\u2077', 8: '\u2078', 9: '\u2079' };
/** An integer as superscript digits: -4 -> "⁻⁴". */
export const superscript = (n) => String(n).split('').map((c) => SUP[c] ?? c).join('');

/**
 * A number with `digits` significant digits, in scientific notation ("1.23 × 10⁻⁴") when it is
 * very small or large and plainly ("0.0123", "4 512") otherwise.
 */
export function formatSci(x, digits = 3) {
  if (x == null || !Number.isFinite(x)) return DASH;
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e-3 && a < 1e6) {
    const e = Math.floor(Math.log10(a));
    const d = Math.max(0, digits - 1 - e);
    return formatFixed(x, Math.min(d, 9)).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '');
  }
  const [m, e] = x.toExponential(digits - 1).split('e');
  return `${m.replace('-', '\u2212')} \u00d7 10${superscript(Number(e))}`;
}

/** A span of time in the unit that reads best: "45.0 s", "12.3 min", "54.8 h", "3.21 days". */
export function formatSpan(s) {
  if (s == null || !Number.isFinite(s)) return DASH;
  const a = Math.abs(s);
  const three = (v) => formatSci(v, 3);
  if (a < 120) return `${three(s)} s`;
  if (a < 7200) return `${three(s / 60)} min`;
  if (a < 172800) return `${three(s / 3600)} h`;
  return `${three(s / 86400)} days`;
}

/**
 * An output cell for computed (non-Summary) values: data-out="dotted.path" and data-value with the
 * full-precision value. Summary values use data-field (fieldCell); these use data-out, so that the
 * two kinds of hook never mix.
 */
export function outCell(path, value, text, { tag = 'td', className } = {}) {
  const missing = value == null || (typeof value === 'number' && !Number.isFinite(value));
  return h(tag, {
    class: ['num', className, missing ? 'missing' : null],
    dataset: { out: path, value: rawValue(missing ? null : value) },
    text: missing ? DASH : text,
  });
}
