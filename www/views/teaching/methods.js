// The filters of the Teaching view (its table, charts and key).

export const METHODS = [
  { id: 'hybrid', label: 'Hybrid', style: 'line' },
  { id: 'bryson-henrikson', label: 'Bryson\u2013Henrikson', style: 'dash' },
  { id: 'augmented', label: 'Augmented', style: 'thin' },
  { id: 'naive', label: 'Naive', style: 'line' },
  { id: 'hybrid-printed', label: 'Hybrid, printed R/S', style: 'line' },
  { id: 'rts', label: 'RTS smoother', style: 'line' },
];
export const METHOD = Object.fromEntries(METHODS.map((m) => [m.id, m]));
