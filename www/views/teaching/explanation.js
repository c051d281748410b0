// The Teaching view's explanation, in plain HTML equations (ui/math.js): the model, the augmented
// state, measurement differencing, the gain with correlated noises (Simon §7.1), the start, the
// paper's errata and how to read NEES and NIS.

import { h } from '../../ui/dom.js';
import { card } from '../../ui/widgets.js';
import { math, matrix, eq, para } from '../../ui/math.js';

/** The explanation card: the model, the filters, the start, the paper\u2019s errata and how to read the checks. */
export function explanation() {
  const sec = (title, ...content) => h('section', { class: 'tv-explain-part' }, h('h3', { class: 'chart-title', text: title }), ...content);
  return card('How it works: the model, the filters and the paper\u2019s errata', 'Kim & Suk (2012), sections 3\u20134, derived again (see also D. Simon, Optimal State Estimation, 2006, \u00a77.1\u20137.2).',
    h('div', { class: 'tv-explain' },
      sec('The model (one axis)',
        para('Position p, velocity v and acceleration a with white jerk of PSD q (m²/s⁵), at step T = Δt:'),
        eq('x(k+1) = Φ x(k) + w(k),   Φ = ', matrix([['1', 'T', 'T²/2'], ['0', '1', 'T'], ['0', '0', '1']]),
          ',   Q = E[wwᵀ] = q', matrix([['T⁵/20', 'T⁴/8', 'T³/6'], ['T⁴/8', 'T³/3', 'T²/2'], ['T³/6', 'T²/2', 'T']])),
        para('The position is measured with a first-order Gauss\u2013Markov error e, the velocity with white noise d:'),
        eq('z_{pos}(k) = p(k) + e(k),   e(k+1) = Ψ e(k) + v_{c}(k),   v_{c} ~ N(0, V),   Ψ = e^{−βT}'),
        eq('z_{vel}(k) = v(k) + d(k),   d ~ N(0, D)'),
        para('The stationary variance of e is V/(1 − Ψ²). With the paper\u2019s Ψ = 0.999925 at T = 0.05 s, β = 0.0015 /s: a time constant of 11 minutes, so the position error of one epoch is almost that of the next.')),
      sec('The augmented state',
        para('Put e into the state: x_{a} = [p, v, a, e]ᵀ, Φ_{a} = diag(Φ, Ψ), Q_{a} = diag(Q, V), and'),
        eq('z(k) = C_{a} x_{a}(k) + [0; d(k)],   C_{a} = ', matrix([['1', '0', '0', '1'], ['0', '1', '0', '0']])),
        para('The position channel now has no noise at all: a perfect measurement, which the ordinary Kalman update handles badly (R singular).')),
      sec('Measurement differencing',
        para('Difference the correlated channel to remove e:'),
        eq('y(k) = [z_{pos}(k) − Ψ z_{pos}(k−1);  z_{vel}(k)] = H x_{a}(k) + s(k)'),
        eq('A = Ψ N C_{a} Φ_{a}^{−1}  (N = diag(1, 0) picks the correlated channel),   H = C_{a} − A'),
        eq('s(k) = A w_{a}(k−1) + [0; d(k)],   R = E[s sᵀ] = A Q_{a} Aᵀ + diag(0, D),   S = E[w_{a}(k−1) s(k)ᵀ] = Q_{a} Aᵀ'),
        para('H\u2019s e column is zero. The new measurement noise s(k) is white but correlated with the process noise of the step before, through S.')),
      sec('The gain with correlated process and measurement noise (Simon \u00a77.1)',
        eq('P^{−} = Φ_{a} P^{+} Φ_{a}ᵀ + Q_{a}'),
        eq('K = (P^{−}Hᵀ + S)(HP^{−}Hᵀ + HS + SᵀHᵀ + R)^{−1}'),
        eq('x\u0302^{+} = x\u0302^{−} + K(y − Hx\u0302^{−}),   P^{+} = P^{−} − K(HP^{−} + Sᵀ)'),
        para('This is the hybrid filter. Bryson\u2013Henrikson differencing does the same on p, v, a alone (the white channel is the Ψ = 0 case) as a one-step predictor; its gain equals the hybrid\u2019s kinematic rows. The augmented filter keeps z(k) and regularises the perfect measurement with R = diag(ε, D); as ε \u2192 0 it tends to the hybrid. The naive filter drops e from the state and uses R = diag(V/(1 − Ψ²), D) as if the error were white.')),
      sec('The start (the paper leaves it open)',
        para('Prior x(0) ~ N(x_{0}, P_{0}) for p, v, a; e(0) has zero mean and its stationary variance V/(1 − Ψ²). At k = 0 there is no z(k−1) to difference: an ordinary update with z(0), H_{0} = C_{a}, R_{0} = diag(0, D). From k = 1 the differenced measurement, after the time update. Here x_{0} = 0 and P_{0} = diag(1, 0.01, 0.0001), and the true start is drawn from that prior, so NEES is exactly χ²(3) at every step for a right filter.')),
      sec('Errata of the paper',
        h('ul', { class: 'tv-errata' },
          h('li', {}, math('The printed R (67) adds diag(V, 0) and S (68) adds V at (4, 1): v_{c}(k−1) is counted twice, because A w_{a}(k−1) already contains it through the e entry (Ψ·Ψ^{−1} = 1). With them the filter is optimal for a model with 2V, not V: its NIS is too small and its estimate is off by a fraction of σ (the \u201cHybrid, printed R/S\u201d row).')),
          h('li', {}, math('(51) must read K = (P^{−}Hᵀ + S)(HP^{−}Hᵀ + HS + SᵀHᵀ + R)^{−1}: with Sᵀ alone the shapes do not even match. (53), P^{+} = P^{−} − K(HP^{−} + Sᵀ), is right; (50) uses Φ_{a}, not Φ.')),
          h('li', {}, math('In section 4, Φ_{13} = T²/2 and Q_{32} = qT²/2 (lost in the printed matrices).')),
          h('li', {}, math('Eq. 12\u2019s gain (1/β)√(2σ²β)(1 − e^{−βΔt}) is a zero-order-hold approximation: with unit-variance input it gives variance σ²Δt, not σ² (equal only at Δt = 1 s). Exact: e(k+1) = Ψ e(k) + σ√(1 − Ψ²) u(k).')),
          h('li', {}, math('(36) should read y_{n}(k) = [0 I 0 0] x_{a}(k) + d(k). And differencing does not need every channel correlated: a white channel is Ψ = 0.')),
          h('li', {}, math('The start at k = 0 is not given; the one above is a choice, stated.')))),
      sec('Reading the checks',
        para('NEES(k) = (x − x\u0302)ᵀ P^{−1} (x − x\u0302) over p, v, a is χ²(3) at each step when the filter\u2019s covariance is right; its two-sided 95 % band is 0.216 \u2013 9.35. Consecutive NEES values are strongly correlated (so is the error), so the mean of one run is only loosely tied to 3. NIS(k), the innovation normalised by its covariance, is χ²(2) and white for a right filter: the mean over N steps has the narrow band of χ²(2N)/N, which is what exposes the printed equations.'))));
}
