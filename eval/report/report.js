// The report page's script: reads the JSON data block, draws every plot with Chart.js
// (inlined above it) and the paper's tables, and marks each missing part with its reason.
// When it is done it writes #render-result (errors, plots and their point counts, render
// time) for the browser test; with the URL hash #png it also puts each plot's PNG there.
(function () {
  'use strict';
  const started = performance.now();
  const root = document.getElementById('report');
  const charts = [];
  const missing = [];
  const pngMode = location.hash === '#png';
  const palette = {gt: '#222222', lidar: '#1f77b4', radar: '#d62728', map: '#9aa0a6',
                   lateral: '#1f77b4', longitudinal: '#ff7f0e', heading: '#2ca02c'};

  function el(tag, attrs, text) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function section(parent, title, level) {
    const s = el('section');
    s.appendChild(el(level || 'h2', {}, title));
    parent.appendChild(s);
    return s;
  }
  function markMissing(parent, what, reason) {
    missing.push(what + ': ' + reason);
    parent.appendChild(el('p', {class: 'missing'}, 'missing: ' + what + ' \u2014 ' + reason));
  }
  function fmt(v, digits) {
    return (v === null || v === undefined || !isFinite(v)) ? 'n/a' : Number(v).toFixed(digits);
  }
  function pairs(flat) {
    const out = [];
    for (let i = 0; i + 1 < flat.length; i += 2) out.push({x: flat[i], y: flat[i + 1]});
    return out;
  }
  // Equal metres per pixel on both axes of a square plot seen from above.
  function squareLimits(sets) {
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const s of sets) for (const p of s) {
      x0 = Math.min(x0, p.x); x1 = Math.max(x1, p.x); y0 = Math.min(y0, p.y); y1 = Math.max(y1, p.y);
    }
    if (!isFinite(x0)) return {};
    const half = 0.55 * Math.max(x1 - x0, y1 - y0, 1);
    const cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    return {x: {min: cx - half, max: cx + half}, y: {min: cy - half, max: cy + half}};
  }

  // Plugins: a white background (PNGs are not transparent) and shaded "lost" stretches.
  Chart.register({
    id: 'whiteBackground',
    beforeDraw(c) {
      const ctx = c.ctx;
      ctx.save(); ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, c.width, c.height); ctx.restore();
    }
  }, {
    id: 'lostBands',
    beforeDatasetsDraw(c, args, opts) {
      const bands = (opts && opts.bands) || [];
      if (!bands.length) return;
      const x = c.scales.x, a = c.chartArea, ctx = c.ctx;
      ctx.save();
      ctx.fillStyle = 'rgba(214, 39, 40, 0.16)';
      for (const [t0, t1] of bands) {
        const left = Math.max(a.left, x.getPixelForValue(t0) - 1);
        const right = Math.min(a.right, x.getPixelForValue(t1) + 1);
        if (right > left) ctx.fillRect(left, a.top, Math.max(2, right - left), a.bottom - a.top);
      }
      ctx.restore();
    }
  });
  Chart.defaults.animation = false;
  Chart.defaults.responsive = false;
  Chart.defaults.font.size = 11;
  Chart.defaults.devicePixelRatio = pngMode ? 2 : 1;

  function plot(parent, name, title, config, width, height) {
    const box = el('figure', {class: 'plot', 'data-plot': name});
    const canvas = el('canvas', {width: width || 560, height: height || 320});
    box.appendChild(canvas);
    box.appendChild(el('figcaption', {}, title));
    parent.appendChild(box);
    config.options = config.options || {};
    config.options.plugins = Object.assign({title: {display: true, text: title}},
                                           config.options.plugins || {});
    charts.push({name: name, chart: new Chart(canvas.getContext('2d'), config)});
  }
  function linear(title) {
    return {type: 'linear', title: {display: true, text: title}, ticks: {includeBounds: false}};
  }
  function fromAbove(parent, name, title, datasets, size) {
    const limits = squareLimits(datasets.map(d => d.data));
    const x = Object.assign(linear('x (m)'), limits.x || {});
    const y = Object.assign(linear('y (m)'), limits.y || {});
    plot(parent, name, title, {type: 'scatter', data: {datasets: datasets},
                               options: {scales: {x: x, y: y}}}, size || 480, size || 480);
  }
  function line(label, points, color, extra) {
    return Object.assign({label: label, data: points, showLine: true, borderColor: color,
                          backgroundColor: color, pointRadius: 0, borderWidth: 1.5}, extra || {});
  }
  function dots(label, points, color, radius) {
    return {label: label, data: points, showLine: false, borderColor: color,
            backgroundColor: color, pointRadius: radius, borderWidth: 0};
  }

  function odometry(d) {
    const s = section(root, 'Odometry');
    if (d.missing) return markMissing(s, 'odometry', d.missing);
    for (const sensor of d.sensors) {
      const sub = section(s, sensor.sensor + ' odometry', 'h3');
      if (sensor.missing) { markMissing(sub, sensor.sensor + ' odometry', sensor.missing); continue; }
      const paper = DATA.paper.odometry[sensor.sensor] || [null, null];
      sub.appendChild(el('p', {}, 'Boreas devkit drift, SE(' + sensor.dim + '): ' +
          fmt(sensor.t_err_percent, 2) + ' % / ' + fmt(sensor.r_err_deg_per_100m, 3) +
          ' deg/100 m (paper: ' + fmt(paper[0], 2) + ' % / ' + fmt(paper[1], 2) + ' deg/100 m)' +
          (sensor.ms_per_frame ? '; ' + fmt(1000 / sensor.ms_per_frame, 1) + ' frames/s' : '')));
      if (sensor.fps_missing) markMissing(sub, sensor.sensor + ' odometry frame rate', sensor.fps_missing);
      for (const seq of sensor.sequences) {
        fromAbove(sub, 'odometry-' + sensor.sensor + '-' + seq.name,
                  sensor.sensor + ' odometry from above, ' + seq.name + ' (first frame at 0)',
                  [line('ground truth', pairs(seq.gt), palette.gt),
                   line(sensor.sensor + ' CT-ICP', pairs(seq.pred), palette[sensor.sensor])]);
      }
      if (!sensor.by_length.length) {
        markMissing(sub, sensor.sensor + ' drift by segment length', 'no 100 m segment in the run');
        continue;
      }
      const labels = sensor.by_length.map(b => b.length_m);
      plot(sub, 'drift-' + sensor.sensor, sensor.sensor + ' drift against segment length', {
        type: 'line',
        data: {datasets: [
          line('translation (%)', sensor.by_length.map(b => ({x: b.length_m, y: b.t_err_percent})),
               palette[sensor.sensor], {pointRadius: 4, yAxisID: 'y'}),
          line('rotation (deg/100 m)', sensor.by_length.map(b => ({x: b.length_m, y: b.r_err_deg_per_100m})),
               palette.gt, {pointRadius: 4, borderDash: [4, 3], yAxisID: 'y2'})]},
        options: {scales: {
          x: Object.assign(linear('segment length (m)'), {min: 0, max: Math.max(800, ...labels) + 50}),
          y: Object.assign(linear('translation error (%)'), {beginAtZero: true}),
          y2: Object.assign(linear('rotation error (deg/100 m)'),
                            {beginAtZero: true, position: 'right', grid: {drawOnChartArea: false}})}}
      });
    }
  }

  // Counts of several series over shared bins, symmetric about zero.
  function histogram(series, bins) {
    let m = 0;
    for (const values of series) for (const v of values) if (isFinite(v)) m = Math.max(m, Math.abs(v));
    m = m > 0 ? m : 1;
    const labels = [];
    for (let i = 0; i < bins; ++i) labels.push((-m + (i + 0.5) * 2 * m / bins).toPrecision(2));
    const counts = series.map(values => {
      const c = new Array(bins).fill(0);
      for (const v of values)
        if (isFinite(v)) c[Math.min(bins - 1, Math.floor((v + m) / (2 * m) * bins))] += 1;
      return c;
    });
    return {labels: labels, counts: counts};
  }
  // Points of a time series with a break (null) across every lost stretch, so that the
  // line does not bridge frames that were never localized.
  function withBreaks(ts, ys, lost) {
    const pts = [];
    let k = 0;
    for (let i = 0; i < ts.length; ++i) {
      while (k < lost.length && lost[k][1] < ts[i]) {
        if (i > 0 && lost[k][0] > ts[i - 1]) pts.push({x: 0.5 * (lost[k][0] + lost[k][1]), y: null});
        ++k;
      }
      pts.push({x: ts[i], y: ys[i]});
    }
    return pts;
  }

  function localization(d) {
    const s = section(root, 'Localization');
    if (d.missing) markMissing(s, 'localization', d.missing);
    for (const p of d.pipelines) {
      const sub = section(s, p.name, 'h3');
      if (p.missing) { markMissing(sub, p.name + ' localization', p.missing); continue; }
      sub.appendChild(el('p', {}, 'RMSE against map sequence ' + p.ref_sequence +
          (p.se2 ? ' (SE(2))' : '') + ': lateral ' + fmt(p.rmse[0], 3) + ' m, longitudinal ' +
          fmt(p.rmse[1], 3) + ' m, heading ' + fmt(p.rmse[2], 3) + ' deg' +
          (p.consistency !== undefined ? '; consistency ' + fmt(p.consistency, 2) : '') + '.'));
      if (p.fps_missing) markMissing(sub, p.name + ' localization frame rate', p.fps_missing);
      for (const seq of p.sequences) {
        const lostSeconds = seq.lost.reduce((a, b) => a + (b[1] - b[0]), 0);
        sub.appendChild(el('p', {class: 'localized'}, seq.name + ': ' + seq.num_estimates + ' of ' +
            seq.num_frames + ' live frames localized (' + fmt(seq.localized_percent, 1) + ' %); ' +
            seq.lost.length + ' lost stretch' + (seq.lost.length === 1 ? '' : 'es') +
            (seq.lost.length ? ' (' + fmt(lostSeconds, 1) + ' s, shaded red)' : '') + '.'));
        for (const [key, unit, label] of [['lateral_m', 'm', 'lateral'],
                                          ['longitudinal_m', 'm', 'longitudinal'],
                                          ['heading_deg', 'deg', 'heading']]) {
          const pts = withBreaks(seq.t_s, seq[key], seq.lost);
          plot(sub, 'loc-' + p.name + '-' + label + '-' + seq.name,
               p.name + ' ' + label + ' error against time, ' + seq.name, {
            type: 'scatter',
            data: {datasets: [line(label + ' error (' + unit + ')', pts, palette[label],
                                   {pointRadius: 1.5, spanGaps: false})]},
            options: {scales: {x: linear('time since the first live frame (s)'),
                               y: linear(label + ' error (' + unit + ')')},
                      plugins: {lostBands: {bands: seq.lost}}}
          }, 560, 220);
        }
        const bars = (keys, labels) => {
          const h = histogram(keys.map(k => seq[k]), 31);
          return {labels: h.labels, datasets: h.counts.map((c, i) => ({
            label: labels[i], data: c, backgroundColor: palette[labels[i]],
            barPercentage: 1.0, categoryPercentage: 0.9}))};
        };
        const axes = unit => ({x: {type: 'category', title: {display: true, text: 'error (' + unit + ')'}},
                               y: linear('frames')});
        plot(sub, 'hist-' + p.name + '-m-' + seq.name, p.name + ' error histogram (m), ' + seq.name, {
          type: 'bar', data: bars(['lateral_m', 'longitudinal_m'], ['lateral', 'longitudinal']),
          options: {scales: axes('m')}
        }, 420, 260);
        plot(sub, 'hist-' + p.name + '-deg-' + seq.name, p.name + ' heading error histogram (deg), ' + seq.name, {
          type: 'bar', data: bars(['heading_deg'], ['heading']),
          options: {scales: axes('deg')}
        }, 420, 260);
      }
    }
  }

  function maps(d, scan) {
    const s = section(root, 'Maps');
    for (const m of d.maps) {
      const sub = section(s, m.sensor + ' map', 'h3');
      if (m.missing) { markMissing(sub, m.sensor + ' map', m.missing); continue; }
      sub.appendChild(el('p', {}, m.num_vertices + ' vertices over ' + fmt(m.path_length_m, 0) +
          ' m of teach path, ' + fmt(m.mb_per_km, 1) + ' MB/km.'));
      const sets = [dots('vertices (odometry)', pairs(m.vertices), palette[m.sensor], 3.5)];
      if (m.route) sets.unshift(line('teach route (ground truth, ' + m.route_sequence + ')', pairs(m.route), palette.gt));
      else markMissing(sub, m.sensor + ' map route', m.route_missing);
      fromAbove(sub, 'map-' + m.sensor, m.sensor + ' map from above (first vertex at 0)', sets);
    }
    const sub = section(s, 'A live scan on its submap', 'h3');
    if (scan.missing) return markMissing(sub, 'scan on submap', scan.missing);
    const live = scan.pipeline.split('-to-')[0];
    sub.appendChild(el('p', {}, scan.pipeline + ': the live ' + live + ' scan of ' + scan.sequence +
        ' at ' + scan.t_test_us + ' us, placed by its localization estimate on the submap of vertex ' +
        scan.vertex + ' (' + scan.submap_points + ' map points, ' + scan.scan_points + ' scan points).'));
    fromAbove(sub, 'scan-on-submap', scan.pipeline + ': live scan on the submap of vertex ' + scan.vertex,
              [dots('submap', pairs(scan.submap), palette.map, 1),
               dots('live ' + live + ' scan', pairs(scan.scan), palette[live], 1.8)], 560);
  }

  function table(parent, caption, head, rows) {
    const t = el('table');
    t.appendChild(el('caption', {}, caption));
    const tr = el('tr');
    for (const h of head) tr.appendChild(el('th', {}, h));
    t.appendChild(tr);
    for (const r of rows) {
      const row = el('tr');
      r.forEach((c, i) => row.appendChild(el(i === 0 ? 'th' : 'td', {}, c)));
      t.appendChild(row);
    }
    parent.appendChild(t);
  }

  function tables() {
    const s = section(root, 'The paper\u2019s tables beside whiteout\u2019s');
    const names = ['lidar-to-lidar', 'radar-to-radar', 'radar-to-lidar'];
    const loc = {}, odo = {}, mapOf = {};
    for (const p of (DATA.localization.pipelines || [])) loc[p.name] = p;
    for (const o of (DATA.odometry.sensors || [])) odo[o.sensor] = o;
    for (const m of (DATA.maps.maps || [])) mapOf[m.sensor] = m;
    const cell = (ours, paper, digits) => fmt(ours, digits) + ' | ' + fmt(paper, digits);
    table(s, 'Table I: metric localization RMSE, whiteout | paper (paper: mean of six repeats ' +
          'against the 2020-11-26 map; whiteout: this run)',
          ['', 'lateral (m)', 'longitudinal (m)', 'heading (deg)'],
          names.map(n => {
            const p = loc[n], paper = DATA.paper.table1[n];
            const ok = p && !p.missing;
            return [n].concat([0, 1, 2].map(i => cell(ok ? p.rmse[i] : null, paper[i], 3)));
          }));
    table(s, 'Table II: computation and storage, whiteout | paper (paper: i7-9750H laptop; ' +
          'whiteout: this machine; Loc. counts the localization step of a repeat frame)',
          ['', 'Odom. (FPS)', 'Loc. (FPS)', 'Storage (MB/km)'],
          names.map(n => {
            const [live, map] = n.split('-to-');
            const paper = DATA.paper.table2[n];
            const o = odo[live], p = loc[n], m = mapOf[map];
            // The paper lists no odometry for radar-to-lidar: it is radar-to-radar's.
            const odomFps = (paper[0] !== null && o && o.ms_per_frame) ? 1000 / o.ms_per_frame : null;
            const locFps = (p && p.ms_per_frame) ? 1000 / p.ms_per_frame : null;
            const mb = (m && !m.missing) ? m.mb_per_km : null;
            return [n, paper[0] === null ? 'N/A' : cell(odomFps, paper[0], 1),
                    cell(locFps, paper[1], 1), cell(mb, paper[2], 1)];
          }));
  }

  function config(d) {
    const s = section(root, 'Configuration of the run');
    if (d.missing) markMissing(s, 'configuration', d.missing);
    for (const f of d.files) {
      const det = el('details');
      det.appendChild(el('summary', {}, f.path));
      if (f.missing) markMissing(det, f.path, f.missing);
      else det.appendChild(el('pre', {}, f.text));
      s.appendChild(det);
    }
  }

  let DATA = null;
  function guarded(name, fn) {
    try { fn(); } catch (e) {
      window.WHITEOUT_ERRORS.push(name + ': ' + (e && e.stack ? e.stack : String(e)));
      root.appendChild(el('p', {class: 'missing'}, 'missing: ' + name + ' \u2014 the page could not draw it: ' + e));
    }
  }
  guarded('data', () => { DATA = JSON.parse(document.getElementById('report-data').textContent); });
  if (DATA) {
    document.title = DATA.title;
    root.appendChild(el('h1', {}, DATA.title));
    root.appendChild(el('p', {class: 'folder'}, 'Results folder ' + DATA.folder + '; ground truth from ' +
        DATA.gt_root + '. Open this file in any browser; it needs no network.'));
    if (DATA.folder_missing) markMissing(root, 'results folder', DATA.folder_missing);
    guarded('tables', tables);
    guarded('odometry', () => odometry(DATA.odometry));
    guarded('localization', () => localization(DATA.localization));
    guarded('maps', () => maps(DATA.maps, DATA.scan_on_submap));
    guarded('configuration', () => config(DATA.config));
  }
  const result = {
    errors: window.WHITEOUT_ERRORS,
    plots: charts.map(c => ({name: c.name,
                             points: c.chart.data.datasets.reduce((n, d) => n + d.data.filter(v => v !== null && !(v && v.y === null)).length, 0)})),
    missing: missing,
    render_ms: performance.now() - started
  };
  if (pngMode) result.png = charts.map(c => ({name: c.name, data: c.chart.toBase64Image('image/png')}));
  const out = el('pre', {id: 'render-result', hidden: 'hidden'});
  out.textContent = JSON.stringify(result);
  document.body.appendChild(out);
  document.body.setAttribute('data-rendered', window.WHITEOUT_ERRORS.length ? 'with-errors' : 'ok');
})();
