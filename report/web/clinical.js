  // Clinical kinematics: key-frame stick figures, then one row of charts per joint.
  (function () {
    const C = D.clinical, box = document.getElementById('clinical');
    if (!C || !C.computed) { box.appendChild(el('p', {className: 'note'}, esc(C ? C.note : 'not computed'))); return; }
    const P = C.performers, pc = C.percent;
    const t = (e) => e ? fmt(e.mean, 1) + ' ± ' + fmt(e.sd, 1) + ' %' : 'unknown';
    box.appendChild(el('p', {className: 'note'}, [0, 1].map((i) => '<span class="' + (i ? 'b' : 'a') + '">' + esc(L[i]) + '</span>: ' +
      esc(P[i].models || 'no angle model') + '; right foot off ' + t(P[i].rfo) + ', left foot off ' + t(P[i].lfo) +
      ', left foot strike ' + t(P[i].lfs) + (P[i].source ? ' (' + esc(P[i].source) + ')' : '')).join('<br>')));
    const missing = P[0].unavailable.concat(P[1].unavailable);
    if (missing.length) box.appendChild(el('ul', {className: 'skipped'}, missing.slice(0, 12).map((m) => '<li>' + esc(m) + '</li>').join('') +
      (missing.length > 12 ? '<li>… ' + (missing.length - 12) + ' more</li>' : '')));

    // Key-frame postures, side view (walking to the right), both performers overlaid, numbered.
    const figs = el('div', {className: 'panel', id: 'clinical-keyframes'});
    figs.appendChild(el('h3', {}, 'Postures at the model\'s key-frames (side view, walking to the right)'));
    const row = el('div', {}); row.style.display = 'flex'; row.style.flexWrap = 'wrap'; row.style.gap = '6px';
    figs.appendChild(row); box.appendChild(figs);
    let zmin = Infinity, zmax = -Infinity, ymin = Infinity, ymax = -Infinity;
    P.forEach((p) => p.keyframes.forEach((k) => k.joints.forEach((j) => { if (j) {
      zmin = Math.min(zmin, j[0]); zmax = Math.max(zmax, j[0]); ymin = Math.min(ymin, j[1]); ymax = Math.max(ymax, j[1]); } })));
    const W = 130, H = 200, pad = 10;
    const scale = Math.min((W - 2 * pad) / Math.max(zmax - zmin, 0.3), (H - 2 * pad - 16) / Math.max(ymax - ymin, 0.3));
    const sx = (z) => W / 2 + (z - (zmin + zmax) / 2) * scale, sy = (y) => H - pad - (y - ymin) * scale;
    const count = Math.max(P[0].keyframes.length, P[1].keyframes.length);
    for (let k = 0; k < count; ++k) {
      const canvas = el('canvas', {className: 'stick'});
      canvas.width = W; canvas.height = H;
      canvas.style.setProperty('width', W + 'px', 'important');  // not the panels' full-width charts
      canvas.style.setProperty('height', H + 'px', 'important');
      canvas.style.background = '#fff'; canvas.style.border = '1px solid #dde2ea'; canvas.style.borderRadius = '6px';
      const g = canvas.getContext('2d');
      g.lineCap = 'round';
      P.forEach((p, i) => {
        const kf = p.keyframes[k]; if (!kf) return;
        g.strokeStyle = g.fillStyle = i ? CB : CA; g.lineWidth = 2.2;
        C.bones.forEach((b) => { const u = kf.joints[b[0]], v = kf.joints[b[1]]; if (!u || !v) return;
          g.beginPath(); g.moveTo(sx(u[0]), sy(u[1])); g.lineTo(sx(v[0]), sy(v[1])); g.stroke(); });
        kf.joints.forEach((j) => { if (!j) return; g.beginPath(); g.arc(sx(j[0]), sy(j[1]), 2.2, 0, 2 * Math.PI); g.fill(); });
      });
      const kf = P[0].keyframes[k] || P[1].keyframes[k];
      g.fillStyle = '#1d2430'; g.font = '600 12px system-ui, sans-serif';
      g.fillText((k + 1) + ' · ' + fmt(kf.pct, 0) + ' %', 6, 14);
      row.appendChild(canvas);
    }
    box.setAttribute('data-stick-figures', String(count));

    // Curves.
    const marks = {id: 'clinicalMarks', beforeDatasetsDraw(chart, args, opts) {
      if (!opts.on) return;  // registered globally: only the clinical charts ask for it
      const x = chart.scales.x, area = chart.chartArea, ctx = chart.ctx;
      ctx.save();
      if (opts.sig) { ctx.fillStyle = 'rgba(120,120,120,0.13)';
        for (let i = 0; i < opts.sig.length; ++i) if (opts.sig[i]) {
          const lo = x.getPixelForValue(Math.max(0, pc[i] - 0.5)), hi = x.getPixelForValue(Math.min(100, pc[i] + 0.5));
          ctx.fillRect(lo, area.top, Math.max(1, hi - lo), area.bottom - area.top); } }
      [0, 1].forEach((i) => [['rfo', []], ['lfo', [4, 3]]].forEach((m) => { const e = P[i][m[0]]; if (!e) return;
        const px = x.getPixelForValue(e.mean); ctx.strokeStyle = i ? CB : CA; ctx.lineWidth = 1.2; ctx.setLineDash(m[1]);
        ctx.beginPath(); ctx.moveTo(px, area.top); ctx.lineTo(px, area.bottom); ctx.stroke(); }));
      ctx.restore();
    }};
    Chart.register(marks);
    const meaning = (name) => {
      if (name.endsWith('ankle_flexion')) return 'dorsiflexion +';
      if (name.endsWith('_flexion')) return 'flexion +';
      if (name.endsWith('knee_abduction')) return 'varus +';
      if (name.endsWith('ankle_abduction')) return 'about the foot axis';
      if (name.endsWith('_abduction')) return 'adduction +';
      if (name.endsWith('_rotation') && name.startsWith('pelvis')) return 'right side forward +';
      if (name.endsWith('_rotation')) return 'internal +';
      if (name.endsWith('tilt')) return 'anterior +';
      if (name.endsWith('obliquity')) return 'right side up +';
      if (name.endsWith('progression')) return 'toe-in +';
      return '';
    };
    const up = (m, s) => m.map((v, i) => v + s[i]), lo = (m, s) => m.map((v, i) => v - s[i]);
    let n = 0, ids = 0;  // n: charts drawn (a curve not compared has no difference chart)
    const joints = ['pelvis', 'left_hip', 'right_hip', 'left_knee', 'right_knee', 'left_ankle', 'right_ankle', 'left_foot', 'right_foot'];
    const rows = {};
    joints.forEach((j) => { rows[j] = C.curves.filter((c) => c.joint === j); });
    const ordered = joints.filter((j) => j.indexOf('foot') < 0).map((j) => [j, rows[j]]).concat([['foot progression', rows.left_foot.concat(rows.right_foot)]]);
    ordered.forEach(([title, curves]) => {
      if (!curves.some((c) => c.meanA.length || c.meanB.length)) return;
      const sec = el('div', {className: 'limb'});
      sec.appendChild(el('h3', {}, esc(title.replace('_', ' '))));
      const grid = el('div', {className: 'grid3'}); sec.appendChild(grid); box.appendChild(sec);
      curves.forEach((c) => {
        const panel = el('div', {className: 'panel'}); grid.appendChild(panel);
        panel.appendChild(el('div', {className: 'muted'}, esc(c.name.replace(/_/g, ' ')) + ' (' + meaning(c.name) + ')' +
          (c.compared ? ' · RMS diff ' + fmt(c.rms, 1) + '° · max ' + fmt(c.max, 1) + '° at ' + fmt(c.maxPct, 0) + ' % · ' + fmt(100 * c.share, 0) + '% signif.'
                      : ' · ' + esc(c.note))));
        const id = 'chart-clin-' + (ids++), idd = 'chart-clin-' + (ids++);
        // Each canvas in a box of its own: make() sizes the canvas' parent to the canvas' height.
        const holder = (canvas) => { const d = el('div', {}); d.appendChild(canvas); panel.appendChild(d); };
        const c1 = el('canvas', {id: id}); c1.setAttribute('height', '170'); holder(c1);
        const ds = [];
        [[c.meanA, c.sdA, CA, CA_F, L[0]], [c.meanB, c.sdB, CB, CB_F, L[1]]].forEach((s) => { if (!s[0].length) return;
          ds.push({label: s[4] + ' +SD', data: pts(pc, up(s[0], s[1])), borderWidth: 0, pointRadius: 0, fill: false},
                  {label: s[4] + ' −SD', data: pts(pc, lo(s[0], s[1])), borderWidth: 0, pointRadius: 0, fill: '-1', backgroundColor: s[3]},
                  {label: s[4], data: pts(pc, s[0]), borderColor: s[2], borderWidth: 2, pointRadius: 0}); });
        make(id, {type: 'line', data: {datasets: ds}, options: {plugins: {legend: {display: false}, clinicalMarks: {on: true, sig: c.sig}},
          scales: {x: {type: 'linear', min: 0, max: 100, ticks: {stepSize: 20}}, y: {title: {display: true, text: 'degrees'}}}}});
        ++n;
        if (!c.compared) return;
        const c2 = el('canvas', {id: idd}); c2.setAttribute('height', '110'); holder(c2);
        make(idd, {type: 'line', data: {datasets: [
          {label: '95 % high', data: pts(pc, c.hi), borderWidth: 0, pointRadius: 0, fill: false},
          {label: '95 % low', data: pts(pc, c.lo), borderWidth: 0, pointRadius: 0, fill: '-1', backgroundColor: 'rgba(138,92,208,0.18)'},
          {label: 'A − B', data: pts(pc, c.diff), borderColor: '#8a5cd0', borderWidth: 1.6, pointRadius: 0},
          {label: 'zero', data: [{x: 0, y: 0}, {x: 100, y: 0}], borderColor: '#999', borderWidth: 1, pointRadius: 0, borderDash: [3, 3]}]},
          options: {plugins: {legend: {display: false}, clinicalMarks: {on: true, sig: c.sig}},
            scales: {x: {type: 'linear', min: 0, max: 100, ticks: {stepSize: 20}, title: {display: true, text: '% gait cycle'}},
                     y: {title: {display: true, text: 'A − B °'}}}}});
        ++n;
      });
    });
    box.setAttribute('data-clinical-charts', String(n));
  })();
