// Chart colours come from CSS custom properties so that light and dark themes
// (prefers-color-scheme) are defined in one place: styles.css.

const CHART_VARS = {
  text: '--text', muted: '--text-muted', grid: '--chart-grid', axis: '--chart-axis',
  north: '--series-north', east: '--series-east', up: '--series-up',
  points: '--series-points', cep50: '--cep50', cep95: '--cep95', select: '--chart-select',
  surface: '--surface',
};

// The Kalman filters' colours (Teaching and Filter views) by method id, and the truth and measurements'.
const KALMAN_VARS = {
  truth: '--kf-truth', meas: '--kf-meas', hybrid: '--kf-hybrid', 'bryson-henrikson': '--kf-bh',
  augmented: '--kf-augmented', naive: '--kf-naive', 'hybrid-printed': '--kf-printed', rts: '--kf-rts',
};

function colours(vars, cs) {
  const out = {};
  for (const [k, v] of Object.entries(vars)) out[k] = cs.getPropertyValue(v).trim() || '#888';
  return out;
}

export function chartTheme() {
  const cs = getComputedStyle(document.documentElement);
  const theme = colours(CHART_VARS, cs);
  theme.font = `12px ${cs.getPropertyValue('--font-ui').trim() || 'system-ui, sans-serif'}`;
  return theme;
}

export const kalmanColors = () => colours(KALMAN_VARS, getComputedStyle(document.documentElement));

const darkQuery = matchMedia('(prefers-color-scheme: dark)');

/** Call `fn` whenever the colour scheme changes. Returns an unsubscribe function. */
export function onThemeChange(fn) {
  darkQuery.addEventListener('change', fn);
  return () => darkQuery.removeEventListener('change', fn);
}
