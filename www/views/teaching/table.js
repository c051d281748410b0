// The Teaching view's comparison of the filters: the table (every value with data-out) and the notes
// that read it (the same filter three ways, the naive filter's NEES, the printed R and S, the RTS
// smoother).

import { h, clear } from '../../ui/dom.js';
import { formatInt, formatSci, formatSpan, outCell } from '../../ui/format.js';
import { math } from '../../ui/math.js';
import { colHead, dataTable } from '../../ui/widgets.js';
import { METHOD } from './methods.js';

/** The filters side by side (RMS, claimed σ, NEES/NIS and their χ² verdicts) into `host`. */
export function renderTable(host, sim) {
  clear(host);
  const meanBand = sim.mean_nees_band95;
  const nisBand = sim.mean_nis_band95;
  const f4 = (x) => formatSci(x, 4);
  const verdict = (path, ok) => h('td', { class: ['tv-verdict', ok == null ? 'missing' : ok ? 'ok' : 'bad'], dataset: { out: path, value: ok == null ? '' : String(ok) }, text: ok == null ? '\u2014' : ok ? 'inside' : 'outside' });
  const rows = sim.runs.map((r) => {
    const m = METHOD[r.method] || { label: r.method };
    const base = `kf.${r.method}`;
    const dev = r.max_dev_sigma?.p;
    return h('tr', { class: [`tv-row-${r.method}`], dataset: { method: r.method } },
      h('th', { scope: 'row' }, h('span', { class: ['key', `kf-key-${r.method}`] }), ` ${m.label}`),
      outCell(`${base}.rms_p_m`, r.rms_p_m, f4(r.rms_p_m)),
      outCell(`${base}.rms_v_mps`, r.rms_v_mps, f4(r.rms_v_mps)),
      outCell(`${base}.rms_a_mps2`, r.rms_a_mps2, f4(r.rms_a_mps2)),
      outCell(`${base}.final_sd_p_m`, r.final_sd.p, f4(r.final_sd.p)),
      outCell(`${base}.mean_nees`, r.mean_nees, f4(r.mean_nees), { className: 'emph' }),
      verdict(`${base}.nees_ok`, r.mean_nees_inside),
      outCell(`${base}.nees_inside`, r.nees_inside, `${formatSci(100 * r.nees_inside, 3)} %`),
      outCell(`${base}.mean_nis`, r.mean_nis, f4(r.mean_nis)),
      verdict(`${base}.nis_ok`, r.mean_nis_inside),
      outCell(`${base}.dev_p_sigma`, dev, formatSci(dev, 2)),
      outCell(`${base}.max_cond_innov`, r.max_cond_innov, formatSci(r.max_cond_innov, 3)));
  });
  const col = (text, title, cls = 'num') => colHead(math(text), title, cls);
  host.append(dataTable({
    className: 'tv-compare',
    caption: [
      `${formatInt(sim.steps)} steps of ${formatSci(sim.dt_s, 3)} s, seed ${sim.options.seed}. NEES band (χ²(${sim.nees_dof}), 95 %, per step): `,
      h('span', { class: 'num', dataset: { out: 'kf.nees_band95.low', value: String(sim.nees_band95[0]) }, text: f4(sim.nees_band95[0]) }), ' \u2013 ',
      h('span', { class: 'num', dataset: { out: 'kf.nees_band95.high', value: String(sim.nees_band95[1]) }, text: f4(sim.nees_band95[1]) }),
      ...(meanBand ? [`; band of the mean NEES over ${formatInt(sim.steps)} steps (95 %, the exact filter's mean NEES over ${formatInt(sim.mean_nees_band_runs)} Monte Carlo runs: successive NEES values are correlated, so this is far wider than χ²(${sim.nees_dof * sim.steps})/${sim.steps}): `,
        h('span', { class: 'num', dataset: { out: 'kf.mean_nees_band.low', value: String(meanBand[0]) }, text: f4(meanBand[0]) }), ' \u2013 ',
        h('span', { class: 'num', dataset: { out: 'kf.mean_nees_band.high', value: String(meanBand[1]) }, text: f4(meanBand[1]) })] : []),
      `; band of the mean NIS (χ²(${2 * sim.steps})/${sim.steps}, 95 %): `,
      h('span', { class: 'num', dataset: { out: 'kf.nis_mean_band.low', value: String(nisBand[0]) }, text: f4(nisBand[0]) }), ' \u2013 ',
      h('span', { class: 'num', dataset: { out: 'kf.nis_mean_band.high', value: String(nisBand[1]) }, text: f4(nisBand[1]) }),
      h('span', { class: 'visually-hidden', dataset: { out: 'kf.options', value: JSON.stringify(sim.options) } })],
    first: 'Filter',
    cols: [
      col('RMS p (m)', 'Root mean square of the position estimate\u2019s error'),
      col('RMS v (m/s)', 'Root mean square of the velocity estimate\u2019s error'),
      col('RMS a (m/s²)', 'Root mean square of the acceleration estimate\u2019s error'),
      col('σ_{p} claimed, last step (m)', 'The filter\u2019s own standard deviation of p at the last step'),
      col('mean NEES', 'Mean over the steps of the normalised estimation error squared (3 for an exact filter)'),
      col('in band?', 'Mean NEES inside the 95 % band of a mean over this many steps (Monte Carlo of the exact filter); the smoother is not tested against the filter\u2019s band', ''),
      col('steps in band', 'Share of steps whose NEES is inside the band (about 95 % for an exact filter)'),
      col('mean NIS', 'Mean normalised innovation squared (2 for an exact filter)'),
      col('in band?', 'Mean NIS inside the 95 % band of its mean over N steps', ''),
      col('max |p\u0302 − p\u0302_{hybrid}| / σ', 'Largest difference from the hybrid\u2019s position estimate, in units of the hybrid\u2019s σ_p'),
      col('max cond S_{innov}', 'Largest condition number of the innovation covariance (the augmented filter\u2019s perfect measurement makes it large)')],
    rows,
  }));
}

/** What the run shows, in sentences with its numbers, into the list `host`. */
export function renderNotes(host, sim) {
  clear(host);
  const by = Object.fromEntries(sim.runs.map((r) => [r.method, r]));
  const band = sim.nees_band95;
  const nisBand = sim.mean_nis_band95;
  const f = (x, d = 4) => formatSci(x, d);
  const li = (cls, ...parts) => host.append(h('li', { class: cls }, parts.map((p) => (typeof p === 'string' ? math(p) : p))));
  const hy = by.hybrid, bh = by['bryson-henrikson'], au = by.augmented, nv = by.naive, pr = by['hybrid-printed'], rts = by.rts;
  if (hy && (bh || au)) {
    const same = [hy, bh, au].filter(Boolean);
    const parts = same.map((r) => `${METHOD[r.method].label} ${f(r.rms_p_m)} m`).join(', ');
    const devs = [bh && `Bryson\u2013Henrikson ${f(bh.max_dev_sigma.p, 2)} σ`, au && `augmented ${f(au.max_dev_sigma.p, 2)} σ (ε = ${f(sim.options.eps, 2)} m²)`].filter(Boolean).join(', ');
    li('tv-note-same', 'The same filter three ways. RMS position error: ', parts, `. Largest difference from the hybrid's estimate: ${devs}. Derived right, augmentation plus differencing, Bryson\u2013Henrikson differencing and augmentation with the perfect measurement compute the same conditional mean E[x(k) | z(0..k)].`);
  }
  if (nv) {
    const top = (sim.mean_nees_band95 ?? band)[1];
    li('tv-note-naive', `The naive filter is far outside its band: mean NEES ${f(nv.mean_nees)}, ${f(nv.mean_nees / top, 3)}× the upper end ${f(top)} of the band ${sim.mean_nees_band95 ? 'of a mean over the run' : 'per step'}; ${f(100 * nv.nees_inside, 3)} % of its steps are inside the per-step band. At the last step it claims σ_{p} = ${f(nv.final_sd.p, 3)} m while its RMS error is ${f(nv.rms_p_m, 3)} m: treating a correlated error as white averages it away as if each epoch were new information.`);
  }
  if (pr) {
    const nisOut = pr.mean_nis < nisBand[0] || pr.mean_nis > nisBand[1];
    li('tv-note-printed', `The printed R (67) and S (68) count the driving noise v_{c} twice: the filter is the optimal one for a model with 2V. Its mean NIS is ${f(pr.mean_nis)}, ${nisOut ? 'outside' : 'inside'} the band ${f(nisBand[0])} \u2013 ${f(nisBand[1])} of a mean of ${formatInt(sim.steps)} white \u03c7\u00b2(2) values`,
      pr.max_dev_sigma ? `, and its position estimate differs from the optimal one by up to ${f(pr.max_dev_sigma.p, 2)} σ.` : '.',
      hy ? ` On one run its RMS error (${f(pr.rms_p_m)} m against the hybrid's ${f(hy.rms_p_m)} m) can be lower or higher: with a time constant of ${formatSpan(1 / (-Math.log(sim.options.psi) / sim.dt_s))} one run holds few independent errors. The hybrid is best on average, not in every run (try other seeds).` : '');
  }
  if (rts && hy) {
    li('tv-note-rts', `The RTS smoother uses the whole run (every measurement, before and after): RMS position error ${f(rts.rms_p_m)} m against the filter's ${f(hy.rms_p_m)} m, velocity ${f(rts.rms_v_mps)} against ${f(hy.rms_v_mps)} m/s. Only for logs processed afterwards, not in real time.`);
  }
}
