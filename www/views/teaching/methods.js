// The filters of the Teaching view (its table, charts and key), and the χ² band of a mean.

export const METHODS = [
  { id: 'hybrid', label: 'Hybrid', style: 'line' },
  { id: 'bryson-henrikson', label: 'Bryson\u2013Henrikson', style: 'dash' },
  { id: 'augmented', label: 'Augmented', style: 'thin' },
  { id: 'naive', label: 'Naive', style: 'line' },
  { id: 'hybrid-printed', label: 'Hybrid, printed R/S', style: 'line' },
  { id: 'rts', label: 'RTS smoother', style: 'line' },
];
export const METHOD = Object.fromEntries(METHODS.map((m) => [m.id, m]));

/**
 * Upper 95 % two-sided band of the mean of n independent χ²(dof) values (Wilson–Hilferty:
 * χ²_p(k) ≈ k(1 − 2/(9k) + z√(2/(9k)))³, very close for the large k = n·dof here).
 */
export function chi2MeanBand(dof, n, z = 1.959963984540054) {
  const k = dof * n;
  const q = (zz) => k * (1 - 2 / (9 * k) + zz * Math.sqrt(2 / (9 * k))) ** 3;
  return [q(-z) / n, q(z) / n];
}
