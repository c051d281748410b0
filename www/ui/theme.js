// Chart colours come from CSS custom properties so that light and dark themes
// (prefers-color-scheme) are defined in one place: styles.css.

const VARS = {
  text: '--text', muted: '--text-muted', grid: '--chart-grid', axis: '--chart-axis',
  north: '--series-north', east: '--series-east', up: '--series-up',
  points: '--series-points', cep50: '--cep50', cep95: '--cep95', select: '--chart-select',
  surface: '--surface',
};

export function chartTheme() {
  const cs = getComputedStyle(document.documentElement);
  const theme = {};
  for (const [k, v] of Object.entries(VARS)) theme[k] = cs.getPropertyValue(v).trim() || '#888';
  theme.font = `12px ${cs.getPropertyValue('--font-ui').trim() || 'system-ui, sans-serif'}`;
  return theme;
}

const darkQuery = matchMedia('(prefers-color-scheme: dark)');

/** Call `fn` whenever the colour scheme changes. Returns an unsubscribe function. */
export function onThemeChange(fn) {
  darkQuery.addEventListener('change', fn);
  return () => darkQuery.removeEventListener('change', fn);
}
