(function () {
  const D = JSON.parse(document.getElementById('report-data').textContent);
  const S = D.summary, L = D.labels;
  const CA = '#1f6fb2', CB = '#d9541e', CA_F = 'rgba(31,111,178,0.16)', CB_F = 'rgba(217,84,30,0.16)';
  const charts = [];
  Chart.defaults.animation = false;
  Chart.defaults.font.size = 11;
  Chart.defaults.maintainAspectRatio = false;
  const fmt = (v, d) => (v === null || v === undefined || !isFinite(v)) ? '–' : Number(v).toFixed(d);
  const el = (tag, attrs, html) => { const e = document.createElement(tag); Object.assign(e, attrs || {}); if (html !== undefined) e.innerHTML = html; return e; };
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;'}[c]));
  const pts = (xs, ys) => xs.map((x, i) => ({x: x, y: ys[i]}));
  function make(id, config) {
    const canvas = document.getElementById(id);
    canvas.parentElement.style.height = (canvas.getAttribute('height') || 200) + 'px';
    charts.push(new Chart(canvas, config));
  }
  const kfPct = D.keyframes.map((k) => k.pct);

  // Header and cards.
  document.getElementById('subtitle').textContent = 'model ' + S.model + ' · variant ' + S.variant + ' · m = ' + S.m +
    ' (explained variance ' + fmt(S.explained_variance, 3) + ') · ' + D.keyframes.length + ' key-frames at ' +
    kfPct.map((p) => fmt(p, 0) + '%').join(', ') + ' of the gait cycle';
  const cards = document.getElementById('cards');
  ['a', 'b'].forEach((side, i) => {
    const p = S.performers[side];
    let html = '<h3 class="' + side + '">' + esc(p.label) + '</h3><div class="big">' + p.strides_synchronised +
      ' strides</div><div class="muted">' + p.files.length + ' file(s); ' + p.strides_found + ' strides found, ' +
      p.strides_synchronised + ' synchronised</div><div class="muted">own p-action: ' + esc(p.own_paction) + '</div>' +
      '<div class="muted">units of inference: ' + p.units + ' ' + p.unit + '(s); walkers: ' +
      (p.walkers.some((w) => w.name != null) ? p.walkers.map((w) => esc(w.name == null ? 'unknown (' + w.file + ')' : w.name) + ' ' +
        w.trials + ' trial(s)').join(', ') : 'not known (each trial its own)') + '</div>';
    if (p.skipped.length) html += '<ul class="skipped">' + p.skipped.map((s) => '<li>' + esc(s.file) + ': ' + esc(s.reason) + '</li>').join('') + '</ul>';
    cards.appendChild(el('div', {className: 'card'}, html));
  });
  const top = S.ranking.slice(0, 3);
  cards.appendChild(el('div', {className: 'card'}, '<h3>Largest differences</h3>' + top.map((l) =>
    '<div><b>' + esc(l.limb.replace('_', ' ')) + '</b> ' + fmt(l.rms_diff_deg, 1) + '° RMS, ' + fmt(100 * l.significant_share, 0) + '% of cycle significant</div>').join('')));
  const ms = S.model_stability;
  cards.appendChild(el('div', {className: 'card'}, '<h3>Model stability</h3>' + (ms
    ? ms.resamples + ' resamples of the training trials: m ' + Math.min.apply(null, ms.m) + '–' + Math.max.apply(null, ms.m) +
      ', key-frames ' + Math.min.apply(null, ms.keyframe_counts) + '–' + Math.max.apply(null, ms.keyframe_counts) +
      ms.keyframes.map((k) => '<div>' + fmt(k.phase_pct, 1) + ' %: present in ' + fmt(100 * k.presence, 0) + ' %, [' +
        fmt(k.interval_pct[0], 1) + ', ' + fmt(k.interval_pct[1], 1) + '] %</div>').join('') +
      (ms.keyframe_presence_rule == null ? '<div class="muted">presence rule not applied: every detected key-frame kept</div>'
        : '<div class="muted">rule: key-frames present in &ge; ' + fmt(100 * ms.keyframe_presence_rule, 0) + ' % of resamples kept; ' +
          ms.dropped_keyframes.length + ' dropped</div>' +
          ms.dropped_keyframes.map((d) => '<div class="dropped">dropped: ' + fmt(d.phase_pct, 1) + ' % (detected key-frame ' + d.detected_index +
            '), present in ' + fmt(100 * d.presence, 0) + ' %, below the rule</div>').join(''))
    : '<div class="muted">not measured (aspace train --bootstrap N)</div>')));
  const al = S.alignment;
  if (al.keyframe && al.linear) cards.appendChild(el('div', {className: 'card'}, '<h3>Residual phase variance</h3>' +
    ['keyframe', 'linear', 'dtw'].filter((m) => al[m]).map((m) => '<div>' + m + ': <b>' + fmt(al[m].residual_phase_variance, 4) + '</b></div>').join('')));

  // Ranking chart and table.
  make('chart-ranking', {type: 'bar', data: {labels: S.ranking.map((l) => l.limb.replace('_', ' ')),
    datasets: [{label: 'RMS difference (°)', data: S.ranking.map((l) => l.rms_diff_deg), backgroundColor: '#8a5cd0'},
               {label: '% of cycle significant', data: S.ranking.map((l) => 100 * l.significant_share), backgroundColor: '#c9b6ea', xAxisID: 'x2'}]},
    options: {indexAxis: 'y', scales: {y: {ticks: {autoSkip: false}}, x: {title: {display: true, text: 'RMS difference (°)'}, position: 'bottom'},
      x2: {position: 'top', min: 0, max: 100, grid: {display: false}, title: {display: true, text: '% of cycle significant'}}}}});
  const byLimb = {};
  S.limbs.forEach((e) => { (byLimb[e.limb] = byLimb[e.limb] || {})[e.angle] = e; });
  const maxRms = Math.max.apply(null, S.ranking.map((l) => l.rms_diff_deg).concat([1e-9]));
  let t = '<tr><th>limb</th><th>RMS °</th><th></th><th>signif.</th>' + ['elevation', 'latitude', 'longitude'].map((a) =>
    '<th>' + a + ' RMS / max °</th><th>' + a + ' ROM <span class="a">' + esc(L[0]) + '</span> / <span class="b">' + esc(L[1]) + '</span> °</th>').join('') + '</tr>';
  S.ranking.forEach((l) => {
    t += '<tr><td>' + esc(l.limb.replace('_', ' ')) + '</td><td>' + fmt(l.rms_diff_deg, 2) + '</td><td style="width:90px"><span class="bar" style="width:' +
      Math.round(80 * l.rms_diff_deg / maxRms) + 'px"></span></td><td>' + fmt(100 * l.significant_share, 0) + '%</td>';
    ['elevation', 'latitude', 'longitude'].forEach((a) => {
      const e = (byLimb[l.limb] || {})[a];
      t += e ? '<td>' + fmt(e.rms_diff_deg, 1) + ' / ' + fmt(e.max_diff_deg, 1) + '</td><td>' + fmt(e.rom_a_deg, 1) + ' / ' + fmt(e.rom_b_deg, 1) + '</td>' : '<td>–</td><td>–</td>';
    });
    t += '</tr>';
  });
  document.getElementById('ranking-table').innerHTML = t;

  // Inference: what was possible, or why the comparison is descriptive.
  const inf = S.inference;
  document.getElementById('inference-note').innerHTML = inf.computed
    ? '<b>Inference</b> over ' + inf.units_a + ' ' + inf.unit_a + 's of <span class="a">' + esc(L[0]) + '</span> and ' + inf.units_b +
      ' ' + inf.unit_b + 's of <span class="b">' + esc(L[1]) + '</span> (' + inf.trials_a + ' / ' + inf.trials_b + ' trials, ' +
      inf.strides_a + ' / ' + inf.strides_b + ' strides): ' +
      inf.permutations + (inf.exhaustive ? ' relabellings (all)' : ' random relabellings') + ' of the ' + inf.units + ', smallest attainable p ' +
      fmt(inf.smallest_p, 4) + '; whole-body p ' + fmt(inf.whole_body_p, 4) + '; ' + inf.bootstrap_resamples + ' resamples of the ' +
      inf.units + ' for the intervals.'
    : '<b>Descriptive only</b>: ' + esc(inf.reason) + '. No part of the cycle is called significant.';
  // Offset vs shape: text, chart and table.
  const ovs = S.offset_vs_shape;
  document.getElementById('offset-shape-text').innerHTML = '<b>' + esc(ovs.text) + '.</b>';
  make('chart-offset-shape', {type: 'bar', data: {labels: S.ranking.map((l) => l.limb.replace('_', ' ')),
    datasets: [{label: 'offset (°)', data: S.ranking.map((l) => l.offset_deg), backgroundColor: '#b0a36b'},
               {label: 'shape RMS (°)', data: S.ranking.map((l) => l.shape_rms_deg), backgroundColor: '#3d8f74'}]},
    options: {indexAxis: 'y', scales: {y: {ticks: {autoSkip: false}}, x: {title: {display: true, text: 'degrees (limbs in RMS order)'}}}}});
  const ci = (c) => c ? ' <span class="muted">[' + fmt(c[0], 1) + ', ' + fmt(c[1], 1) + ']</span>' : '';
  let ot = '<tr><th>limb angle</th><th>RMS °</th><th>offset °</th><th>shape °</th><th>dominant</th><th>p (curve)</th><th>largest at % cycle</th></tr>';
  S.ranking.forEach((l) => ['elevation', 'latitude', 'longitude'].forEach((a) => {
    const e = (byLimb[l.limb] || {})[a]; if (!e) return;
    ot += '<tr><td>' + esc(l.limb.replace('_', ' ')) + ' ' + a + '</td><td>' + fmt(e.rms_diff_deg, 1) + ci(e.rms_diff_ci95_deg) + '</td><td>' +
      fmt(e.offset_deg, 1) + ci(e.offset_ci95_deg) + '</td><td>' + fmt(e.shape_rms_deg, 1) + ci(e.shape_rms_ci95_deg) + '</td><td>' + e.dominant +
      '</td><td>' + (e.p_value === null ? '–' : fmt(e.p_value, 3)) + '</td><td>' + fmt(e.max_diff_phase_pct, 0) + '</td></tr>'; }));
  const rk = (list, key) => list.slice(0, 4).map((l) => esc(l.limb.replace('_', ' ')) + ' ' + fmt(l[key], 1)).join(', ');
  ot += '<tr><td colspan="7" style="text-align:left">by RMS: ' + rk(S.ranking, 'rms_diff_deg') + ' · by offset: ' +
    rk(S.ranking_by_offset, 'offset_deg') + ' · by shape: ' + rk(S.ranking_by_shape, 'shape_rms_deg') + '</td></tr>';
  document.getElementById('offset-shape-table').innerHTML = ot;

  // Fig. 5: Mahalanobis profile with key-frames.
  make('chart-profile', {type: 'scatter', data: {datasets: [
    {label: 'd along the mean manifold', type: 'line', data: pts(D.profile.p, D.profile.d), borderColor: '#333', pointRadius: 0, borderWidth: 1.6},
    {label: 'key-frames', data: D.keyframes.map((k) => ({x: 100 * k.p, y: k.d})), pointRadius: 6, pointStyle: 'triangle', backgroundColor: '#8a5cd0', borderColor: '#8a5cd0'},
  ]}, options: {scales: {x: {type: 'linear', min: 0, max: 100, title: {display: true, text: 'p on the mean manifold (% of stride from right foot strike)'}},
    y: {title: {display: true, text: 'Mahalanobis distance d'}}}}});
  // Fig. 7: postures in the aSpace.
  const man = D.manifold;
  const closed = (cols, a, b) => cols.length > Math.max(a, b) ? pts(cols[a].concat([cols[a][0]]), cols[b].concat([cols[b][0]])) : [];
  make('chart-postures', {type: 'scatter', data: {datasets: [
    {label: L[0] + ' postures', data: D.performers[0].postures.length > 1 ? pts(D.performers[0].postures[0], D.performers[0].postures[1]) : [], backgroundColor: 'rgba(31,111,178,0.35)', pointRadius: 1.8},
    {label: L[1] + ' postures', data: D.performers[1].postures.length > 1 ? pts(D.performers[1].postures[0], D.performers[1].postures[1]) : [], backgroundColor: 'rgba(217,84,30,0.35)', pointRadius: 1.8},
    {label: 'mean manifold', type: 'line', data: closed(man, 0, 1), borderColor: '#111', borderWidth: 2, pointRadius: 0},
  ]}, options: {scales: {x: {title: {display: true, text: 'aSpace coordinate 1'}}, y: {title: {display: true, text: 'aSpace coordinate 2'}}}}});

  // Figs. 6, 8: p-actions.
  function pactionChart(id, a, b) {
    const ds = [{label: 'model p-action', type: 'line', data: closed(D.reference_paction, a, b), borderColor: '#111', borderWidth: 2, pointRadius: 0}];
    D.performers.forEach((p, i) => { if (p.paction.length > Math.max(a, b)) ds.push({label: p.label + ' own p-action', type: 'line',
      data: closed(p.paction, a, b), borderColor: i ? CB : CA, borderWidth: 2, pointRadius: 0, borderDash: [6, 3]}); });
    ds.push({label: 'key-frames', data: D.keyframes.filter((k) => k.y.length > Math.max(a, b)).map((k) => ({x: k.y[a], y: k.y[b]})),
      pointRadius: 6, pointStyle: 'triangle', backgroundColor: '#8a5cd0'});
    make(id, {type: 'scatter', data: {datasets: ds}, options: {scales: {x: {title: {display: true, text: 'aSpace coordinate ' + (a + 1)}},
      y: {title: {display: true, text: 'aSpace coordinate ' + (b + 1)}}}}});
  }
  pactionChart('chart-paction12', 0, 1);
  pactionChart('chart-paction13', 0, D.reference_paction.length > 2 ? 2 : 1);

  // Alignment table.
  let at = '<tr><th>alignment</th><th>residual phase variance ' + esc(L[0]) + '</th><th>' + esc(L[1]) + '</th><th>mean</th><th>mean share significant</th><th>top limbs (RMS °)</th></tr>';
  ['keyframe', 'linear', 'dtw'].forEach((m) => { const a = al[m]; if (!a) return;
    at += '<tr><td>' + (m === 'keyframe' ? 'key-frames + arc length' : m === 'linear' ? 'linear time normalisation' : 'DTW') + '</td><td>' +
      fmt(a.residual_phase_variance_a, 4) + '</td><td>' + fmt(a.residual_phase_variance_b, 4) + '</td><td>' + fmt(a.residual_phase_variance, 4) + '</td><td>' +
      fmt(100 * a.mean_significant_share, 0) + '%</td><td>' + a.ranking.slice(0, 3).map((l) => esc(l.limb.replace('_', ' ')) + ' ' + fmt(l.rms_diff_deg, 1)).join(', ') + '</td></tr>'; });
  document.getElementById('alignment-table').innerHTML = at;

  // Fig. 9: one row per limb (most different first), three angles.
  const sigShade = {id: 'sigShade', beforeDatasetsDraw(chart, args, opts) {
    const sig = opts.sig; if (!sig) return;
    const x = chart.scales.x, area = chart.chartArea, ctx = chart.ctx, ph = D.phase;
    ctx.save(); ctx.fillStyle = 'rgba(120,120,120,0.13)';
    for (let i = 0; i < sig.length; ++i) if (sig[i]) {
      const lo = i > 0 ? (ph[i - 1] + ph[i]) / 2 : ph[i], hi = i + 1 < ph.length ? (ph[i] + ph[i + 1]) / 2 : ph[i];
      ctx.fillRect(x.getPixelForValue(lo), area.top, Math.max(1, x.getPixelForValue(hi) - x.getPixelForValue(lo)), area.bottom - area.top);
    }
    // Key-frames of the model (training % of cycle): thin purple verticals.
    ctx.strokeStyle = 'rgba(138,92,208,0.55)'; ctx.setLineDash([2, 3]); ctx.lineWidth = 1;
    kfPct.forEach((p) => { const px = x.getPixelForValue(p); ctx.beginPath(); ctx.moveTo(px, area.top); ctx.lineTo(px, area.bottom); ctx.stroke(); });
    ctx.restore();
  }};
  Chart.register(sigShade);
  const limbsDiv = document.getElementById('limbs');
  const order = S.ranking.map((l) => l.limb);
  D.dimensions.forEach((d) => { if (order.indexOf(d.limb) < 0) order.push(d.limb); });
  let chartNo = 0;
  order.forEach((limb) => {
    const dims = D.dimensions.filter((d) => d.limb === limb);
    if (!dims.length) return;
    const rank = S.ranking.find((l) => l.limb === limb);
    const sec = el('div', {className: 'limb'});
    sec.appendChild(el('h3', {}, esc(limb === 'u' ? 'pelvis height (u)' : limb.replace('_', ' ')) +
      (rank ? ' <span class="muted">— ' + fmt(rank.rms_diff_deg, 1) + '° RMS, ' + fmt(100 * rank.significant_share, 0) + '% significant</span>' : '')));
    const row = el('div', {className: 'grid3'});
    sec.appendChild(row);
    limbsDiv.appendChild(sec);
    dims.forEach((d) => {
      const id = 'chart-dim-' + (chartNo++);
      const panel = el('div', {className: 'panel'});
      panel.appendChild(el('div', {className: 'muted'}, esc(d.angle) + ' · RMS ' + fmt(d.rms, 1) + ' · max ' + fmt(d.max, 1) +
        ' · ROM ' + fmt(d.romA, 1) + ' / ' + fmt(d.romB, 1) + (d.angular ? '°' : '')));
      const canvas = el('canvas', {id: id}); canvas.setAttribute('height', '170');
      panel.appendChild(canvas); row.appendChild(panel);
      const up = (m, s) => m.map((v, i) => v + s[i]), lo = (m, s) => m.map((v, i) => v - s[i]);
      // One stride on a side: its curve alone, no band (inference.bands is false).
      const band = (m, s, lab, fillC) => S.performers[lab].strides_synchronised > 1 ? [
        {label: 'SD+', data: pts(D.phase, up(m, s)), borderWidth: 0, pointRadius: 0, fill: false},
        {label: 'SD−', data: pts(D.phase, lo(m, s)), borderWidth: 0, pointRadius: 0, fill: '-1', backgroundColor: fillC}] : [];
      const ds = band(d.meanA, d.sdA, 'a', CA_F).concat([{label: L[0], data: pts(D.phase, d.meanA), borderColor: CA, borderWidth: 2, pointRadius: 0}],
        band(d.meanB, d.sdB, 'b', CB_F), [{label: L[1], data: pts(D.phase, d.meanB), borderColor: CB, borderWidth: 2, pointRadius: 0}]);
      d.own.forEach((c, i) => { if (c) ds.push({label: L[i] + ' p-action', data: pts(D.phase, c), borderColor: i ? CB : CA, borderWidth: 1.2, borderDash: [5, 3], pointRadius: 0}); });
      make(id, {type: 'line', data: {datasets: ds}, options: {
        plugins: {legend: {display: false}, sigShade: {sig: d.sig}},
        scales: {x: {type: 'linear', min: 0, max: 100, ticks: {stepSize: 20}, title: {display: true, text: '% gait cycle'}},
                 y: {title: {display: true, text: d.angular ? 'degrees' : 'u'}}}}});
    });
  });
  const legend = el('p', {className: 'note'}, '<span class="a">━ ' + esc(L[0]) + '</span> &nbsp; <span class="b">━ ' + esc(L[1]) +
    '</span> &nbsp; ' + (inf.bands ? 'bands ±1 SD' : 'no SD band: a performer has one stride') + ' · dashed: own p-action');
  limbsDiv.insertBefore(legend, limbsDiv.firstChild);


/*@@clinical_script@@*/
  // Render check for tests: every chart drawn with a non-empty canvas, no script error.
  const drawn = charts.filter((c) => c.canvas && c.canvas.width > 0 && c.canvas.height > 0 && c.data.datasets.length > 0).length;
  const root = document.documentElement;
  root.setAttribute('data-charts', String(charts.length));
  root.setAttribute('data-charts-drawn', String(drawn));
  root.setAttribute('data-rendered', drawn === charts.length && window.__errors.length === 0 ? 'ok' : 'failed');
})();
