// The "Log" view: log health, statistics and the three charts for one analysed log.

import { h, clear, uniqueId } from '../ui/dom.js';
import { card, emptyState } from '../ui/widgets.js';
import { formatInt, formatBytes, formatDuration, formatFixed } from '../ui/format.js';
import { renderHealth } from './log/health.js';
import { renderStats } from './log/stats.js';
import { renderReceiver, renderQualityTable, renderCalibration, renderExport } from './log/quality.js';
import { renderTruth } from './log/truth.js';
import { trackChart } from './log/track.js';
import { aboutWhat, againstTruth } from '../ui/truth.js';
import { TimeChart, ZoomGroup, timeOfDay } from '../charts/time-chart.js';
import { ScatterChart } from '../charts/scatter-chart.js';
import { CdfChart } from '../charts/distribution-chart.js';
import { fileStem } from '../ui/export.js';
import { prepareTimeSeries, prepareScatter, radialCdf } from '../charts/series.js';
import { chartTheme } from '../ui/theme.js';

function describeSource(meta, summary) {
  if (meta.kind === 'sample') {
    return `Synthetic sample log \u00b7 ${formatBytes(meta.bytes)} generated in this browser`;
  }
  const truth = meta.truth ? ` against truth ${meta.truth.name}` : '';
  return `${meta.name} \u00b7 ${formatBytes(meta.bytes)}${truth}`;
}

export function createLogView(panel, ctx = {}) {
  let result = null;
  let charts = [];
  let chartHosts = null;

  const empty = emptyState('No log yet', 'Choose or drop an NMEA 0183 log above, or try the synthetic sample. Results appear here: the log\u2019s health, North/East/Up position errors, velocities and accuracy statistics.');
  panel.append(empty);

  function destroyCharts() {
    charts.forEach((c) => c.destroy());
    charts = [];
  }

  function render() {
    destroyCharts();
    clear(panel);
    if (!result) { panel.append(empty); return; }
    const { summary, meta } = result;

    panel.append(h('div', { class: 'result-head' },
      h('h2', { class: 'result-title', text: describeSource(meta, summary) }),
      h('p', { class: 'result-meta' },
        `${formatInt(summary.fixed_epochs)} fixed of ${formatInt(summary.epochs)} epochs`,
        summary.duration_s != null ? ` over ${formatDuration(summary.duration_s)}` : '',
        ` \u00b7 analysed in ${formatFixed(meta.ms / 1000, 2)} s by the gpsnoise core ${meta.version}, in this browser`)));
    const receiver = renderReceiver(summary, { addTruth: ctx.addTruth });
    if (receiver) panel.append(receiver);

    const vs = againstTruth(summary);
    if (summary.truth) {
      panel.append(card('Ground truth', 'What the errors are against: the truth, how the log\u2019s fixes were matched to it, and what was taken out before anything else.', renderTruth(summary)));
    }
    panel.append(h('div', { class: 'cards-2' },
      card('Log health', 'Every line is accounted for: used, valid but not used, or rejected (with the reason).', renderHealth(summary)),
      card('Statistics', 'Errors are North/East/Up metres about the reference; velocities in metres per second.', renderStats(summary))));

    chartHosts = {
      position: h('div', { class: 'chart-host' }),
      scatter: h('div', { class: 'chart-host chart-host-square' }),
      cdf: h('div', { class: 'chart-host' }),
      velocity: h('div', { class: 'chart-host' }),
      quality: h('div', { class: 'chart-host' }),
      track: h('div', { class: 'chart-host track-host' }),
    };
    for (const [key, el] of Object.entries(chartHosts)) el.dataset.chart = key; // names the PNG exports
    const hasFix = summary.fixed_epochs > 0;
    if (hasFix) {
      if (result.track) panel.append(card('Track against truth', 'The log\u2019s matched fixes in local East/North metres, coloured by their horizontal error against the truth, over the truth\u2019s path.', chartHosts.track));
      panel.append(card(`Position error${vs || ' against time'}`, `North, east and up errors ${aboutWhat(summary, 'about the reference')} against time, in metres.`, chartHosts.position));
      panel.append(h('div', { class: 'cards-2 even' },
        card(`Horizontal scatter${vs}`, `North against east error, with the CEP50 and CEP95 circles about the ${summary.truth ? 'truth' : 'reference'} (+).`, chartHosts.scatter),
        card('Horizontal error distribution', 'Share of fixed epochs whose horizontal error is within a distance: it crosses 50 % at CEP50 and 95 % at CEP95.', chartHosts.cdf)));
      panel.append(card(summary.truth ? 'Velocity error against truth' : 'Velocity against time', `North, east and up velocity${summary.truth ? ' errors against the truth\u2019s velocity' : ''}, in metres per second.`, chartHosts.velocity));
      panel.append(card('What the log says about its quality', 'As the receiver reported it: satellites used, dilution of precision, signal strength.', renderQualityTable(summary)));
      panel.append(card('Is the receiver\u2019s own \u03c3 honest?', 'GST: the receiver\u2019s standard deviation of its errors, held against the errors observed.', renderCalibration(summary)));
      panel.append(card('Quality against time', 'Satellites used, HDOP/VDOP/PDOP and the mean C/N0 of the satellites used, per fixed epoch.', chartHosts.quality));
      panel.append(card('Per-epoch export', 'One row per fixed epoch, the same columns as gpsnoise series.', renderExport(ctx.engine, result, fileStem(meta, 'log'), panel)));
    } else {
      panel.append(card('Charts', null, h('p', { class: 'missing', text: 'No fixed epochs in this log, so there is nothing to plot. The log health above shows what was read.' })));
    }
    buildCharts();
  }

  function buildCharts() {
    destroyCharts();
    if (!result || !chartHosts || !(result.summary.fixed_epochs > 0)) return;
    for (const host of Object.values(chartHosts)) clear(host);
    const { summary, series } = result;
    const vs = againstTruth(summary);
    const theme = chartTheme();
    const interval = summary.rate_hz > 0 ? 1 / summary.rate_hz : NaN;
    const startTod = timeOfDay(summary.start_utc);
    const group = new ZoomGroup(`time-${uniqueId('sync')}`);
    const axisCols = [['North', theme.north], ['East', theme.east], ['Up', theme.up]];
    const span = summary.duration_s != null ? formatDuration(summary.duration_s) : '';

    const timeChart = (host, cols, title, yLabel, unit, decimals, what) => {
      const prepared = prepareTimeSeries(series.t_s, cols, interval);
      const keep = prepared.finite.map((n) => n > 0);
      if (!keep.some(Boolean)) {
        host.append(h('p', { class: 'missing', text: `No ${what} in this log.` }));
        return;
      }
      const columns = axisCols.filter((_, i) => keep[i]).map(([label, color]) => ({ label, color }));
      prepared.ys = prepared.ys.filter((_, i) => keep[i]);
      const missing = axisCols.filter((_, i) => !keep[i]).map(([l]) => l.toLowerCase());
      if (missing.length) host.append(h('p', { class: 'chart-note', text: `No ${missing.join(' or ')} ${what} in this log.` }));
      charts.push(new TimeChart(host, {
        title, yLabel, unit, decimals, columns, prepared, theme, group, startTod, interval,
        describe: `Line chart of ${columns.map((c) => c.label.toLowerCase()).join(', ')} ${what} against time over ${span}, ${formatInt(prepared.points)} epochs. The numbers are in the statistics table.`,
      }));
    };

    timeChart(chartHosts.position, [series.north_m, series.east_m, series.up_m], `Position error${vs}`, 'Error', 'm', 3, `position errors${vs}`);
    const sc = prepareScatter(series.east_m, series.north_m);
    if (sc.count) {
      const pos = summary.position || {};
      charts.push(new ScatterChart(chartHosts.scatter, {
        prepared: sc, cep50: pos.cep50_m, cep95: pos.cep95_m, theme,
        describe: `Scatter plot of ${formatInt(sc.count)} horizontal errors, north against east, with CEP50 ${formatFixed(pos.cep50_m, 2)} m and CEP95 ${formatFixed(pos.cep95_m, 2)} m circles.`,
      }));
      const cdf = radialCdf(sc.ex, sc.ny);
      charts.push(new CdfChart(chartHosts.cdf, {
        cdf, cep50: pos.cep50_m, cep95: pos.cep95_m, theme,
        describe: `Cumulative distribution of ${formatInt(sc.count)} horizontal errors; 50 % are within ${formatFixed(pos.cep50_m, 2)} m and 95 % within ${formatFixed(pos.cep95_m, 2)} m.`,
      }));
    } else {
      chartHosts.scatter.append(h('p', { class: 'missing', text: 'No horizontal positions to plot.' }));
      chartHosts.cdf.append(h('p', { class: 'missing', text: 'No horizontal positions.' }));
    }
    timeChart(chartHosts.velocity, [series.vel_north_mps, series.vel_east_mps, series.vel_up_mps], summary.truth ? 'Velocity error against truth' : 'Velocity', 'Velocity', 'm/s', 3, summary.truth ? 'velocity errors against truth' : 'velocity');
    if (result.track && result.track.north_m?.length) {
      const pos = summary.position || {};
      charts.push(trackChart(chartHosts.track, {
        track: result.track, scaleMax_m: pos.cep95_m > 0 ? pos.cep95_m : 1, theme,
        describe: `Map of ${formatInt(result.track.north_m.length)} matched fixes in local East/North metres over the truth\u2019s path, coloured by horizontal error against truth from 0 to ${formatFixed(pos.cep95_m, 2)} m (CEP95). The numbers are in the statistics table.`,
      }));
    }
    qualityCharts(series.t_s, result.epochs, theme, group, startTod, interval, span);
  }

  /** Satellites, DOPs and C/N0 against time `t_s` (the epochs' columns), each where the log has it. */
  function qualityCharts(t_s, epochs, theme, group, startTod, interval, span) {
    const host = chartHosts.quality;
    const sets = [
      ['Satellites used', 'Satellites', 'count', 0, [['satellites_used', 'Satellites', theme.north]]],
      ['Dilution of precision', 'DOP', 'ratio', 2, [['hdop', 'HDOP', theme.north], ['vdop', 'VDOP', theme.up], ['pdop', 'PDOP', theme.east]]],
      ['Mean C/N0 of the satellites used', 'C/N0', 'dB-Hz', 1, [['cn0_mean_dbhz', 'C/N0', theme.east]]],
    ];
    let drawn = 0;
    for (const [title, yLabel, unit, decimals, cols] of sets) {
      const prepared = prepareTimeSeries(t_s, cols.map(([k]) => epochs?.[k]), interval);
      const present = cols.filter((_, i) => prepared.finite[i] > 0);
      if (!present.length) continue;
      prepared.ys = prepared.ys.filter((_, i) => prepared.finite[i] > 0);
      const sub = h('div', { class: 'chart-host', dataset: { out: `quality-chart-${present[0][0]}` } });
      host.append(sub);
      charts.push(new TimeChart(sub, {
        title, yLabel, unit, decimals, prepared, theme, group, startTod, interval,
        columns: present.map(([, label, color]) => ({ label, color })),
        describe: `Line chart of ${present.map(([, l]) => l).join(', ')} against time over ${span}, ${formatInt(prepared.points)} epochs.`,
      }));
      drawn++;
    }
    if (!drawn) host.append(h('p', { class: 'missing', text: 'This log reports no satellites, DOPs or C/N0 per epoch.' }));
  }

  return {
    update(r) { result = r; render(); },
    clear() { result = null; render(); },
    refresh() { if (result) buildCharts(); },
  };
}
