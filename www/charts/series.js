// Turning the worker's Float64Array series into arrays uPlot can draw, and decimating them so
// that a day of 1 Hz epochs (86 400 points per axis) stays responsive. No DOM: the worker's jobs
// (work/) use these too.

/** A numeric column as a Float64Array (NaN for null), the array itself when it is one; null stays null. */
export const f64 = (a) => (a == null ? null : a instanceof Float64Array ? a : Float64Array.from(a, (v) => (v == null ? NaN : Number(v))));

/** How many values of a column are finite (0 for none). */
export function countFinite(a) {
  let n = 0;
  if (a) for (let i = 0; i < a.length; i++) if (Number.isFinite(a[i])) n++;
  return n;
}

/**
 * Prepare a time series for display.
 * - drops epochs with a non-finite time,
 * - sorts by time when the log's time went backwards (uPlot needs an ascending x),
 * - inserts a NaN break at each gap longer than 1.5 nominal intervals, so lines do not bridge gaps.
 * Returns { x: Float64Array, ys: Float64Array[] (NaN = missing; the columns themselves, not copies,
 *           when nothing had to change: treat them as read only), sorted: boolean, breaks: number,
 *           breakX: Float64Array (x of the inserted breaks), finite: number[] (finite values per
 *           column), points: number (epochs) }.
 */
export function prepareTimeSeries(t, columns, nominalInterval) {
  const n = t ? t.length : 0;
  let idx = [];
  for (let i = 0; i < n; i++) if (Number.isFinite(t[i])) idx.push(i);
  let sorted = false;
  for (let k = 1; k < idx.length; k++) {
    if (t[idx[k]] < t[idx[k - 1]]) { sorted = true; break; }
  }
  if (sorted) idx = idx.slice().sort((a, b) => t[a] - t[b] || a - b);

  let interval = nominalInterval;
  if (!(interval > 0)) interval = medianPositiveDt(t, idx);
  const gapLimit = interval > 0 ? 1.5 * interval : Infinity;

  let breaks = 0;
  for (let k = 1; k < idx.length; k++) if (t[idx[k]] - t[idx[k - 1]] > gapLimit) breaks++;

  const m = idx.length + breaks;
  if (m === n && !sorted && t instanceof Float64Array && columns.every((c) => c instanceof Float64Array && c.length === n)) {
    // Ordered, without gaps or missing times: the columns are drawn as they are (read only), not
    // copied (a 24 h 10 Hz log's charts would otherwise hold every column twice).
    return { x: t, ys: [...columns], sorted, breaks, breakX: new Float64Array(0), finite: columns.map(countFinite), points: n };
  }
  const x = new Float64Array(m);
  const ys = columns.map(() => new Float64Array(m));
  const finite = columns.map(() => 0);
  const breakX = new Float64Array(breaks);
  let j = 0, b = 0;
  for (let k = 0; k < idx.length; k++) {
    const i = idx[k];
    if (k > 0 && t[i] - t[idx[k - 1]] > gapLimit) {
      x[j] = breakX[b++] = (t[i] + t[idx[k - 1]]) / 2;
      for (const y of ys) y[j] = NaN;
      j++;
    }
    x[j] = t[i];
    columns.forEach((col, c) => {
      const v = col ? col[i] : NaN;
      ys[c][j] = v;
      if (Number.isFinite(v)) finite[c]++;
    });
    j++;
  }
  return { x, ys, sorted, breaks, breakX, finite, points: idx.length };
}

function medianPositiveDt(t, idx) {
  const d = [];
  for (let k = 1; k < idx.length; k++) {
    const dt = t[idx[k]] - t[idx[k - 1]];
    if (dt > 0) d.push(dt);
  }
  if (!d.length) return NaN;
  d.sort((a, b) => a - b);
  const mid = d.length >> 1;
  return d.length % 2 ? d[mid] : (d[mid - 1] + d[mid]) / 2;
}

const nn = (v) => (Number.isFinite(v) ? v : null);

/** First index with x[i] >= v (x ascending). */
export function lowerBound(x, v) {
  let lo = 0, hi = x.length;
  while (lo < hi) { const mid = (lo + hi) >> 1; if (x[mid] < v) lo = mid + 1; else hi = mid; }
  return lo;
}

/**
 * Min/max decimation of several y columns sharing one ascending x, over the window [x0, x1],
 * into `buckets` equal-width buckets (one per pixel column). Each bucket contributes at most two
 * points; each column keeps its minimum and maximum in the order they occurred, so every spike
 * survives. The raw points just outside the window are kept so lines run to the edges.
 * When the window holds no more than 2 points per bucket the raw points are returned.
 * Returns { data: [x[], ...y[]] for uPlot (null = gap), shown, inWindow, decimated }.
 */
export function decimateMinMax(x, ys, x0, x1, buckets) {
  const n = x.length;
  if (n === 0) return { data: [[], ...ys.map(() => [])], shown: 0, inWindow: 0, decimated: false };
  let i0 = lowerBound(x, x0);
  let i1 = lowerBound(x, x1);
  if (i1 < n && x[i1] === x1) i1++;
  while (i1 < n && x[i1] <= x1) i1++;
  const inWindow = i1 - i0;
  const a = Math.max(0, i0 - 1), b = Math.min(n, i1 + 1); // include neighbours outside

  buckets = Math.max(1, Math.floor(buckets));
  if (inWindow <= 2 * buckets || !(x1 > x0)) {
    const data = [Array.from(x.subarray(a, b))];
    for (const y of ys) data.push(Array.from(y.subarray(a, b), nn));
    return { data, shown: inWindow, inWindow, decimated: false };
  }

  const X = [];
  const Y = ys.map(() => []);
  const pushRaw = (i) => { X.push(x[i]); ys.forEach((y, c) => Y[c].push(nn(y[i]))); };
  if (a < i0) pushRaw(a);

  const width = (x1 - x0) / buckets;
  const C = ys.length;
  const mn = new Float64Array(C), mx = new Float64Array(C);
  const imn = new Int32Array(C), imx = new Int32Array(C);
  let i = i0;
  while (i < i1) {
    let bucket = Math.min(buckets - 1, Math.floor((x[i] - x0) / width));
    // Rounding can put x[i] at the computed end of its bucket (e.g. on a 0.1 s grid): it belongs to
    // the next one (else i never advanced below: an endless loop).
    if (bucket < buckets - 1 && !(x[i] < x0 + (bucket + 1) * width)) bucket++;
    const end = x0 + (bucket + 1) * width;
    const first = i;
    mn.fill(Infinity); mx.fill(-Infinity); imn.fill(-1); imx.fill(-1);
    let hasBreak = false;
    while (i < i1 && (x[i] < end || bucket === buckets - 1)) {
      let allNaN = true;
      for (let c = 0; c < C; c++) {
        const v = ys[c][i];
        if (v === v) { // not NaN
          allNaN = false;
          if (v < mn[c]) { mn[c] = v; imn[c] = i; }
          if (v > mx[c]) { mx[c] = v; imx[c] = i; }
        }
      }
      if (allNaN) hasBreak = true;
      i++;
    }
    const last = i - 1;
    if (last === first) { pushRaw(first); continue; }
    X.push(x[first], x[last]);
    for (let c = 0; c < C; c++) {
      if (imn[c] < 0) { Y[c].push(null, null); continue; }
      if (imn[c] <= imx[c]) Y[c].push(mn[c], mx[c]); else Y[c].push(mx[c], mn[c]);
    }
    if (hasBreak && i < i1) { // keep a data gap visible even when it is narrower than a bucket
      X.push(x[last]);
      Y.forEach((col) => col.push(null));
    }
  }
  if (b > i1) pushRaw(b - 1);
  return { data: [X, ...Y], shown: X.length, inWindow, decimated: true };
}

/**
 * Named columns sharing one ascending x, min/max-decimated over their whole range into `buckets`,
 * as Float64Arrays (NaN for the breaks) to transfer: { x, cols: { name: Float64Array }, decimated,
 * points (before), shown (after) }.
 */
export function decimateColumns(x, named, buckets) {
  const names = Object.keys(named);
  const d = decimateMinMax(x, names.map((k) => named[k]), x[0], x[x.length - 1], buckets);
  const cols = {};
  names.forEach((k, i) => { cols[k] = f64(d.data[i + 1]); });
  return { x: f64(d.data[0]), cols, decimated: d.decimated, points: x.length, shown: d.shown };
}

/**
 * Scatter thinning for display: keep the first point in each pixel cell of the current view
 * (cell = `metresPerPx` square). Points outside the view (with a margin) are dropped; the result
 * is sorted by x (east) as uPlot's mode 1 requires. Input must already be sorted by x.
 */
export function thinScatter(ex, ny, view, metresPerPx, maxRaw = 4000) {
  const { x0, x1, y0, y1 } = view;
  const mx = (x1 - x0) * 0.05, my = (y1 - y0) * 0.05;
  const lo = lowerBound(ex, x0 - mx), hi = lowerBound(ex, x1 + mx + Number.EPSILON);
  let inView = 0;
  for (let i = lo; i < hi; i++) if (ny[i] >= y0 - my && ny[i] <= y1 + my) inView++;
  const X = [], Y = [];
  if (inView <= maxRaw) {
    for (let i = lo; i < hi; i++) if (ny[i] >= y0 - my && ny[i] <= y1 + my) { X.push(ex[i]); Y.push(ny[i]); }
    return { data: [X, Y], shown: X.length, inView, thinned: false };
  }
  const cols = Math.ceil((x1 - x0 + 2 * mx) / metresPerPx) + 1;
  const rows = Math.ceil((y1 - y0 + 2 * my) / metresPerPx) + 1;
  const seen = new Uint8Array(cols * rows);
  for (let i = lo; i < hi; i++) {
    const y = ny[i];
    if (!(y >= y0 - my && y <= y1 + my)) continue;
    const cx = Math.floor((ex[i] - x0 + mx) / metresPerPx);
    const cy = Math.floor((y - y0 + my) / metresPerPx);
    const k = cy * cols + cx;
    if (seen[k]) continue;
    seen[k] = 1;
    X.push(ex[i]); Y.push(y);
  }
  return { data: [X, Y], shown: X.length, inView, thinned: true };
}

/** (east, north) pairs where both are finite, sorted by east. */
export function prepareScatter(east, north) {
  const idx = [];
  const n = east ? Math.min(east.length, north.length) : 0;
  for (let i = 0; i < n; i++) if (Number.isFinite(east[i]) && Number.isFinite(north[i])) idx.push(i);
  idx.sort((a, b) => east[a] - east[b]);
  const ex = new Float64Array(idx.length), ny = new Float64Array(idx.length);
  idx.forEach((i, k) => { ex[k] = east[i]; ny[k] = north[i]; });
  let minX = Infinity, maxX = -Infinity, minY = Infinity, maxY = -Infinity;
  for (let k = 0; k < ex.length; k++) {
    if (ex[k] < minX) minX = ex[k]; if (ex[k] > maxX) maxX = ex[k];
    if (ny[k] < minY) minY = ny[k]; if (ny[k] > maxY) maxY = ny[k];
  }
  return { ex, ny, bounds: { minX, maxX, minY, maxY }, count: ex.length };
}

/**
 * Empirical distribution of the horizontal radial error r = sqrt(e^2 + n^2): the k-th smallest of
 * n values is plotted at k / (n - 1), the same linear interpolation numpy's percentile uses, so the
 * curve crosses 50 % at CEP50 and 95 % at CEP95. Thinned to at most `maxPoints` by rank.
 */
export function radialCdf(ex, ny, maxPoints = 2000) {
  const n = ex.length;
  const r = new Float64Array(n);
  for (let i = 0; i < n; i++) r[i] = Math.hypot(ex[i], ny[i]);
  r.sort();
  const X = [], Y = [];
  if (n === 1) { X.push(r[0]); Y.push(100); }
  const K = Math.min(n - 1, maxPoints);
  let prev = -1;
  for (let k = 0; k <= K && n > 1; k++) {
    const i = Math.round((k * (n - 1)) / K);
    if (i === prev) continue;
    prev = i;
    X.push(r[i]);
    Y.push((100 * i) / (n - 1));
  }
  return { data: [X, Y], count: n, shown: X.length };
}
