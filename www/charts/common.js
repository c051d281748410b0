// What the uPlot charts share: the device pixel ratio, axis styles and widths, tick labels with
// the decimals their step needs, watching a host's width, and canvas text with a halo.

export const dpr = () => window.devicePixelRatio || 1;

const tickFormats = new Map();
/** Tick labels with as many decimals as the tick step needs (2.5 -> 1, 0.02 -> 2, 100 -> 0). */
export function formatTicks(splits, incr) {
  let dec = 0; // the fewest decimals that write the step exactly (2.5 -> 1, 0.25 -> 2, 5 -> 0)
  while (dec < 9 && Math.abs(Math.round(incr * 10 ** dec) - incr * 10 ** dec) > 1e-6 * incr * 10 ** dec) dec++;
  let f = tickFormats.get(dec);
  if (!f) tickFormats.set(dec, (f = new Intl.NumberFormat(undefined, { minimumFractionDigits: dec, maximumFractionDigits: dec })));
  return splits.map((v) => (v == null ? '' : f.format(Math.abs(v) < incr * 1e-9 ? 0 : v).replace('-', '\u2212')));
}

/** Width of a value axis from its longest tick label. */
export function axisSize(u, values, axisIdx, cycleNum) {
  const axis = u.axes[axisIdx];
  if (cycleNum > 1) return axis._size;
  let size = axis.ticks.size + axis.gap;
  const longest = (values ?? []).reduce((acc, v) => (String(v).length > acc.length ? String(v) : acc), '');
  if (longest !== '') {
    u.ctx.font = axis.font[0];
    size += u.ctx.measureText(longest).width / dpr();
  }
  return Math.ceil(size) + (axis.label != null ? axis.labelSize : 0);
}

export function baseAxis(theme) {
  return {
    stroke: theme.axis,
    font: theme.font,
    labelFont: theme.font,
    grid: { stroke: theme.grid, width: 1 },
    ticks: { stroke: theme.grid, width: 1, size: 4 },
  };
}

export function watchWidth(el, fn) {
  let last = el.clientWidth, frame = 0;
  const ro = new ResizeObserver(() => {
    cancelAnimationFrame(frame);
    frame = requestAnimationFrame(() => {
      const w = el.clientWidth;
      if (w > 0 && w !== last) { last = w; fn(w); }
    });
  });
  ro.observe(el);
  return () => { cancelAnimationFrame(frame); ro.disconnect(); };
}

/** Canvas text with a halo in the background colour, readable over dense points. */
export function haloText(ctx, text, x, y, color, halo, k) {
  ctx.textAlign = 'left'; // uPlot leaves the context right-aligned after drawing its axes
  ctx.textBaseline = 'bottom';
  ctx.lineJoin = 'round';
  ctx.lineWidth = 3 * k;
  ctx.strokeStyle = halo;
  ctx.strokeText(text, x, y);
  ctx.fillStyle = color;
  ctx.fillText(text, x, y);
}

