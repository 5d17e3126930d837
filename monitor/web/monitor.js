// aspace monitor page: one Server-Sent Events stream (/events) carries every update; updates are
// merged into `state` as they arrive and drawn once per animation frame. The overview table is
// virtualised (only visible rows exist), so hundreds of sessions scroll smoothly; a session view
// (panel) per watched session shows phase, trajectory, deviation, stick figure, dropout, ledger and
// events. The server is told which sessions are watched by POST /api/watch. Reconnects by itself.
'use strict';
(() => {
  const ROW_HEIGHT = 24;
  const EVENTS_SHOWN = 10;
  const TRAIL_SHOWN = 90;
  const PANEL_BUDGET_MS = 10;  // session-view drawing per animation frame, at most (one view always drawn)
  const LEDGER_ROWS = [
    ['capture → online', 'capture_to_online'], ['online compute', 'online_compute'], ['online → bus', 'online_to_bus'],
    ['bus → monitor', 'bus_to_monitor'], ['monitor → send', 'monitor_to_tick'], ['send → paint', 'paint'], ['total', 'total'],
  ];
  const COLUMNS = [
    ['session', 'session'], ['status', 'status'], ['phase', 'phase'], ['stride', 'stride'], ['cadence', 'cadence'],
    ['last_stride_s', 'last stride s'], ['confidence', 'conf.'], ['lag_p50_ms', 'lag p50'], ['lag_p99_ms', 'lag p99'],
    ['frames_lost', 'lost'], ['missing', 'missing'], ['problems', 'problems'],
  ];

  const state = {
    client: null, model: null, body: null, startedMs: null, updateHz: 30,
    rows: new Map(),        // session -> overview row
    order: [],              // sessions in display order (sorted, filtered)
    details: new Map(),     // session -> latest detail
    labels: new Map(),      // session -> marker labels in frame order (sent once per label set)
    events: new Map(),      // session -> events, oldest first (the last EVENTS_SHOWN * 3)
    trails: new Map(),      // session -> {gen, points: [[seq, phase, a0, a1, a2, status], ...]}
    lastEventSeq: new Map(),
    watch: new Set(),
    stats: null, clientStats: null,
    sortKey: 'session', sortOrder: 'asc', filter: '', problemsOnly: false,
  };
  const perf = {
    updates: 0, bytes: 0, frames: 0, lags: [], rowUpdates: new Map(), connects: 0, hellos: 0, pageErrors: [],
    overviewMs: 0, panelsMs: 0, parseMs: 0, panelDraws: 0, panelsDeferred: 0,  // main-thread time drawing the overview, the panels; parsing updates
  };
  const panels = new Map();  // session -> panel object
  let source = null;
  let scheduled = false;
  let rowsDirty = true, orderDirty = true, scrolled = true;
  const pendingStamps = [];
  const dirtyPanels = new Set();
  let deviationBudget = 2;  // Chart.js bar updates per frame (each costs milliseconds of text layout)
  // Panels scrolled out of view are not drawn; they are drawn as soon as they come into view.
  const visibility = new IntersectionObserver((entries) => {
    for (const e of entries) {
      const p = panels.get(e.target.dataset.session);
      if (!p) continue;
      if (p.visible !== e.isIntersecting) sendWatch();
      p.visible = e.isIntersecting;
      if (p.visible) { dirtyPanels.add(p.name); schedule(); }
    }
  });

  // ---------------------------------------------------------------- connection
  function setConnection(what) {
    const el = document.getElementById('connection');
    el.textContent = what;
    el.className = 'connection ' + what;
    el.dataset.state = what;
  }

  function connect() {
    ++perf.connects;
    setConnection(perf.hellos ? 'reconnecting' : 'connecting');
    source = new EventSource('events');
    source.addEventListener('hello', (e) => onHello(JSON.parse(e.data)));
    source.addEventListener('update', (e) => {
      const t0 = performance.now();
      perf.bytes += e.data.length;
      onUpdate(JSON.parse(e.data));
      perf.parseMs += performance.now() - t0;
    });
    source.onerror = () => {
      setConnection('reconnecting');
      // EventSource retries by itself unless the server answered with an error status.
      if (source.readyState === EventSource.CLOSED) {
        source.close();
        setTimeout(connect, 1000);
      }
    };
  }

  function onHello(hello) {
    ++perf.hellos;
    const newServer = state.startedMs !== hello.started_ms;
    state.client = hello.client;
    state.model = hello.model;
    state.body = hello.body;
    state.updateHz = hello.update_hz;
    state.startedMs = hello.started_ms;
    // A new connection receives every row and the watched sessions' history again.
    state.rows.clear();
    if (newServer) {
      state.modelMismatch = null;
      state.events.clear();
      state.lastEventSeq.clear();
      state.trails.clear();
      state.details.clear();
      for (const p of panels.values()) {
        p.modelDrawn = false;
        p.eventsEl.textContent = '';
        p.lastEventSeq = 0;
      }
    }
    document.getElementById('model-name').textContent = hello.model.loaded
      ? `model ${hello.model.file.split('/').pop()} (${hello.model.variant}, m = ${hello.model.m}, ${hello.model.keyframes.length} key-frames)`
      : 'no model (start the monitor with --model for key-frames and the mean manifold)';
    setConnection('live');
    sendWatch();
    orderDirty = rowsDirty = true;
    schedule();
  }

  // The server details only the session views in sight: a view scrolled into sight is watched
  // again and gets its history (last events and trajectory) in the next update.
  let watchTimer = null;
  function sendWatch() {
    try { localStorage.setItem('aspace.watch', JSON.stringify([...state.watch])); } catch (_) { /* private mode */ }
    if (watchTimer !== null) return;
    watchTimer = setTimeout(() => {  // at most five messages a second while scrolling
      watchTimer = null;
      if (state.client === null) return;
      const inSight = [...state.watch].filter((name) => { const p = panels.get(name); return p && p.visible; });
      const body = JSON.stringify({ client: state.client, sessions: inSight });
      fetch('api/watch', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body })
        .catch(() => { /* the stream's reconnect sends it again */ });
    }, 200);
  }

  // ---------------------------------------------------------------- updates
  function onUpdate(u) {
    ++perf.updates;
    pendingStamps.push(u.server_ms);
    for (const row of u.rows) {
      const old = state.rows.get(row.session);
      state.rows.set(row.session, row);
      perf.rowUpdates.set(row.session, (perf.rowUpdates.get(row.session) || 0) + 1);
      if (!old || old.status !== row.status || old[state.sortKey] !== row[state.sortKey] ||
          old.problems.length !== row.problems.length) orderDirty = true;
    }
    if (u.rows.length) rowsDirty = true;
    for (const [name, labels] of Object.entries(u.labels)) state.labels.set(name, labels);
    for (const d of u.details) {
      state.details.set(d.session, d);
      dirtyPanels.add(d.session);
    }
    for (const [name, t] of Object.entries(u.trails)) {
      let trail = state.trails.get(name);
      if (!trail || trail.gen !== t.gen) { trail = { gen: t.gen, points: [] }; state.trails.set(name, trail); }
      const last = trail.points.length ? trail.points[trail.points.length - 1][0] : 0;
      for (const p of t.points) if (p[0] > last) trail.points.push(p);
      if (trail.points.length > TRAIL_SHOWN * 2) trail.points.splice(0, trail.points.length - TRAIL_SHOWN);
      dirtyPanels.add(name);
    }
    for (const e of u.events) {
      if ((state.lastEventSeq.get(e.session) || 0) >= e.seq) continue;  // resent after a reconnect
      state.lastEventSeq.set(e.session, e.seq);
      let list = state.events.get(e.session);
      if (!list) { list = []; state.events.set(e.session, list); }
      const d = state.details.get(e.session);
      e.phase_seen = d && d.phase !== undefined ? d.phase : null;
      e.seen_ms = Date.now();
      list.push(e);
      if (list.length > EVENTS_SHOWN * 3) list.splice(0, list.length - EVENTS_SHOWN * 3);
      // A key-frame the monitor's model does not have: the online stage runs another model.
      if (e.type === 'keyframe' && state.model && state.model.loaded && e.keyframe >= state.model.keyframes.length) {
        state.modelMismatch = `key-frame K${e.keyframe} from the stage, but the monitor's model has ${state.model.keyframes.length}: give the monitor the stage's --model`;
      }
      dirtyPanels.add(e.session);
    }
    state.stats = u.stats;
    state.clientStats = u.client;
    schedule();
  }

  function schedule() {
    if (scheduled) return;
    scheduled = true;
    requestAnimationFrame(paint);
  }

  // One paint per animation frame, however many updates arrived since the last.
  function paint() {
    scheduled = false;
    const t0 = performance.now();
    renderOverview();
    const t1 = performance.now();
    deviationBudget = 2;
    // A frame budget for the session views: when many are in view and drawing is slow, the ones not
    // drawn this frame stay dirty and go first next frame (a Set keeps insertion order: round robin),
    // so the page keeps its frame rate and each view its latest state.
    for (const name of dirtyPanels) {
      if (performance.now() - t1 > PANEL_BUDGET_MS) { ++perf.panelsDeferred; break; }
      const p = panels.get(name);
      if (p && !renderPanel(p)) continue;  // left for the next frame
      dirtyPanels.delete(name);
      if (p && p.visible) ++perf.panelDraws;
    }
    renderStats();
    perf.overviewMs += t1 - t0;
    perf.panelsMs += performance.now() - t1;
    if (dirtyPanels.size) schedule();
    ++perf.frames;
    const now = Date.now();
    for (const t of pendingStamps) perf.lags.push(now - t);
    if (pendingStamps.length) state.lastPaintLag = now - pendingStamps[pendingStamps.length - 1];
    pendingStamps.length = 0;
    if (perf.lags.length > 20000) perf.lags.splice(0, 10000);
  }

  // ---------------------------------------------------------------- overview
  const tableBody = document.getElementById('table-body');
  const tableRows = document.getElementById('table-rows');
  const spacer = document.getElementById('table-spacer');
  const rowPool = [];

  function buildHead() {
    const head = document.getElementById('table-head');
    for (const [key, label] of COLUMNS) {
      const cell = document.createElement('span');
      cell.textContent = label;
      cell.dataset.key = key;
      cell.addEventListener('click', () => {
        state.sortOrder = state.sortKey === key && state.sortOrder === 'asc' ? 'desc' : 'asc';
        state.sortKey = key;
        for (const c of head.children) delete c.dataset.order;
        cell.dataset.order = state.sortOrder;
        orderDirty = rowsDirty = true;
        schedule();
      });
      head.appendChild(cell);
    }
    head.firstChild.dataset.order = 'asc';
  }

  function matches(row) {
    if (state.problemsOnly && row.problems.length === 0) return false;
    if (!state.filter) return true;
    const f = state.filter;
    return row.session.toLowerCase().includes(f) || row.status.includes(f) || row.problems.some((p) => p.includes(f));
  }

  function sortValue(row, key) {
    const v = key === 'problems' ? row.problems.length : row[key];
    return v === null || v === undefined ? -Infinity : v;
  }

  function reorder() {
    const key = state.sortKey, sign = state.sortOrder === 'asc' ? 1 : -1;
    const rows = [...state.rows.values()].filter(matches);
    rows.sort((a, b) => {
      const x = sortValue(a, key), y = sortValue(b, key);
      if (x < y) return -sign;
      if (x > y) return sign;
      return a.session < b.session ? -1 : a.session > b.session ? 1 : 0;
    });
    state.order = rows.map((r) => r.session);
    spacer.style.height = state.order.length * ROW_HEIGHT + 'px';
    const problems = [...state.rows.values()].filter((r) => r.problems.length).length;
    document.getElementById('counts').textContent =
      `${state.rows.size} sessions, ${problems} with problems` + (state.order.length !== state.rows.size ? `, ${state.order.length} shown` : '');
  }

  function rowElement(i) {
    while (rowPool.length <= i) {
      const el = document.createElement('div');
      el.className = 'row';
      el.cells = COLUMNS.map(() => {
        const c = document.createElement('span');
        el.appendChild(c);
        return c;
      });
      el.cells[2].bar = document.createElement('i');
      el.cells[2].bar.className = 'bar';
      el.cells[2].text = document.createTextNode('');
      el.cells[2].append(el.cells[2].bar, el.cells[2].text);
      el.addEventListener('click', () => toggle(el.dataset.session));
      tableRows.appendChild(el);
      rowPool.push(el);
    }
    return rowPool[i];
  }

  function setText(cell, text, cls) {
    if (cell.textContent !== text) cell.textContent = text;
    if (cls !== undefined && cell.className !== cls) cell.className = cls;
  }

  const fixed = (v, d) => (v === null || v === undefined ? '–' : v.toFixed(d));

  function renderOverview() {
    if (orderDirty) { reorder(); orderDirty = false; rowsDirty = true; }
    if (!rowsDirty && !scrolled) return;
    rowsDirty = scrolled = false;
    const first = Math.max(0, Math.floor(tableBody.scrollTop / ROW_HEIGHT) - 2);
    const count = Math.min(state.order.length - first, Math.ceil(tableBody.clientHeight / ROW_HEIGHT) + 4);
    tableRows.style.transform = `translateY(${first * ROW_HEIGHT}px)`;
    for (let i = 0; i < Math.max(count, 0); ++i) {
      const row = state.rows.get(state.order[first + i]);
      const el = rowElement(i);
      el.style.display = '';
      el.dataset.session = row.session;
      const c = el.cells;
      const cls = 'row' + (row.problems.length ? ' problem' : '') + (state.watch.has(row.session) ? ' open' : '');
      if (el.className !== cls) el.className = cls;
      setText(c[0], row.session);
      setText(c[1], row.status, 'st-' + row.status);
      c[2].bar.style.width = row.phase === null ? '0' : Math.round(row.phase * 50) + 'px';
      if (c[2].text.data !== fixed(row.phase, 2)) c[2].text.data = fixed(row.phase, 2);
      setText(c[3], row.stride === null ? '–' : String(row.stride));
      setText(c[4], fixed(row.cadence, 1));
      setText(c[5], fixed(row.last_stride_s, 3));
      setText(c[6], fixed(row.confidence, 2), row.confidence !== null && row.confidence < 0.5 ? 'hot' : '');
      setText(c[7], fixed(row.lag_p50_ms, 1));
      setText(c[8], fixed(row.lag_p99_ms, 1), row.lag_p99_ms > 100 ? 'hot' : '');
      setText(c[9], String(row.frames_lost + row.bus_lost), row.problems.includes('frames lost') ? 'hot' : '');
      setText(c[10], `${row.missing}/${row.markers}`, row.missing > 0 ? 'hot' : '');
      setText(c[11], row.problems.join(', '), 'hot');
    }
    for (let i = Math.max(count, 0); i < rowPool.length; ++i) rowPool[i].style.display = 'none';
  }

  tableBody.addEventListener('scroll', () => { scrolled = true; schedule(); }, { passive: true });

  function renderStats() {
    const s = state.stats, c = state.clientStats;
    if (!s || !c) return;
    const text = `bus ${s.bus.decoded} msgs, lost ${s.bus.lost}, restarts ${s.bus.restarts} · pages ${s.clients.connected}` +
      ` · this page: coalesced ${c.coalesced}, events dropped ${c.events_dropped}`;
    const el = document.getElementById('server-stats');
    if (el.textContent !== text) el.textContent = text;
  }

  // ---------------------------------------------------------------- session views
  function toggle(name) {
    if (panels.has(name)) close(name);
    else open(name);
  }

  function open(name) {
    if (panels.has(name)) return;
    state.watch.add(name);
    const node = document.getElementById('panel-template').content.firstElementChild.cloneNode(true);
    node.dataset.session = name;
    node.querySelector('.name').textContent = name;
    node.querySelector('.close').addEventListener('click', () => close(name));
    document.getElementById('panels').appendChild(node);
    const p = {
      name, node, modelDrawn: false, lastSummary: -1, lastEventSeq: 0, lastTrailSeq: -1,
      dial: node.querySelector('canvas.dial'), figure: node.querySelector('canvas.figure'),
      dropout: node.querySelector('canvas.dropout'), ledger: node.querySelector('.ledger'), eventsEl: node.querySelector('.events'),
      status: node.querySelector('.status'), readout: node.querySelector('.readout'),
      dropoutCaption: node.querySelector('.dropout-caption'), trail: node.querySelector('canvas.trail'),
      visible: true, ledgerAt: 0, dial: node.querySelector('canvas.dial'), dialBackground: null,
    };
    p.ledgerCells = LEDGER_ROWS.map(([label]) => {
      const tr = p.ledger.insertRow();
      tr.insertCell().textContent = label;
      return tr.insertCell();
    });
    p.trajectory = new Chart(node.querySelector('canvas.trajectory'), {
      type: 'scatter',
      // The model's layer only; the live trajectory is drawn over it on its own canvas, every frame,
      // through this chart's scales (fixed, so the two layers agree).
      data: { datasets: [
        { label: 'mean manifold', data: [], showLine: true, borderColor: '#b0b7c3', pointRadius: 0, borderWidth: 1.5 },
        { label: 'key-frames', data: [], pointRadius: 4, pointBackgroundColor: '#c77c00', borderColor: '#c77c00' },
      ] },
      options: {
        animation: false, responsive: false, events: [], parsing: false, normalized: true,
        plugins: { legend: { display: false }, tooltip: { enabled: false } },
        scales: { x: { min: -2, max: 2, ticks: { maxTicksLimit: 5, font: { size: 9 } } },
                  y: { min: -2, max: 2, ticks: { maxTicksLimit: 5, font: { size: 9 } } } },
      },
    });
    p.deviation = new Chart(node.querySelector('canvas.deviation'), {
      type: 'bar',
      data: { labels: [], datasets: [] },
      options: {
        animation: false, responsive: false, events: [],
        plugins: { legend: { display: true, labels: { boxWidth: 8, font: { size: 9 } } }, tooltip: { enabled: false } },
        scales: { x: { ticks: { font: { size: 8 }, autoSkip: false, minRotation: 60, maxRotation: 60 } },
                  y: { beginAtZero: true, ticks: { font: { size: 9 }, maxTicksLimit: 5 } } },
      },
    });
    panels.set(name, p);
    visibility.observe(node);
    sendWatch();
    rowsDirty = true;
    dirtyPanels.add(name);
    schedule();
  }

  function close(name) {
    const p = panels.get(name);
    if (!p) return;
    p.trajectory.destroy();
    p.deviation.destroy();
    visibility.unobserve(p.node);
    p.node.remove();
    panels.delete(name);
    state.watch.delete(name);
    sendWatch();
    rowsDirty = true;
    schedule();
  }

  function drawModel(p) {
    const m = state.model;
    if (!m || !m.loaded) return;
    const manifold = m.manifold.map((c) => ({ x: c[0], y: c[1] }));
    if (manifold.length) manifold.push(manifold[0]);
    p.trajectory.data.datasets[0].data = manifold;
    p.trajectory.data.datasets[1].data = m.keyframes.map((k) => ({ x: k.coords[0], y: k.coords[1] }));
    const range = (values) => {
      const lo = Math.min(...values), hi = Math.max(...values), pad = 0.35 * (hi - lo || 1);
      return [lo - pad, hi + pad];
    };
    const [x0, x1] = range(m.manifold.map((c) => c[0])), [y0, y1] = range(m.manifold.map((c) => c[1]));
    Object.assign(p.trajectory.options.scales.x, { min: x0, max: x1 });
    Object.assign(p.trajectory.options.scales.y, { min: y0, max: y1 });
    p.trajectory.update('none');
    p.modelDrawn = true;
  }

  /** Draws a panel; false when part of it (a deviation chart) waits for the next frame. */
  function renderPanel(p) {
    if (!p.visible) return true;  // drawn when it comes into view
    const d = state.details.get(p.name);
    const row = state.rows.get(p.name);
    if (!p.modelDrawn) drawModel(p);
    let done = true;
    const status = row ? row.status : d ? d.status : 'no-phase';
    setText(p.status, status, 'badge status st-' + status);
    if (state.modelMismatch) setText(p.readout, state.modelMismatch, 'readout hot');
    if (d) {
      const readout = d.phase === undefined ? `frame ${d.frame} · no phase yet`
        : `phase ${d.phase.toFixed(3)} · stride ${d.stride} · ${d.cadence.toFixed(1)} steps/min · conf ${d.confidence.toFixed(2)}`;
      if (!state.modelMismatch) setText(p.readout, readout);
      drawDial(p, d);
      drawFigure(p, d);
      drawDropout(p, d);
      drawLedger(p, d);
      done = drawDeviation(p);
    }
    drawTrail(p);
    drawEvents(p);
    return done;
  }

  // The dial's fixed part (ring, key-frame ticks and labels), drawn once per model.
  function dialBackground(w, h) {
    const c = document.createElement('canvas');
    c.width = w;
    c.height = h;
    const g = c.getContext('2d');
    const cx = w / 2, cy = h / 2, r = Math.min(w, h) / 2 - 16;
    g.lineWidth = 8;
    g.strokeStyle = '#e4e7ec';
    g.beginPath();
    g.arc(cx, cy, r, 0, 2 * Math.PI);
    g.stroke();
    g.font = '10px system-ui';
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    const m = state.model;
    if (m && m.loaded) {
      for (const k of m.keyframes) {
        const a = dialAngle(k.phase);
        g.strokeStyle = '#c77c00';
        g.lineWidth = 2;
        g.beginPath();
        g.moveTo(cx + (r - 7) * Math.cos(a), cy + (r - 7) * Math.sin(a));
        g.lineTo(cx + (r + 7) * Math.cos(a), cy + (r + 7) * Math.sin(a));
        g.stroke();
        g.fillStyle = '#c77c00';
        g.fillText('K' + k.index, cx + (r + 12) * Math.cos(a), cy + (r + 12) * Math.sin(a));
      }
    }
    return c;
  }

  const dialAngle = (phase) => phase * 2 * Math.PI - Math.PI / 2;  // 0 (right foot strike) at the top, clockwise

  function drawDial(p, d) {
    const g = p.dial.getContext('2d');
    const w = p.dial.width, h = p.dial.height, cx = w / 2, cy = h / 2, r = Math.min(w, h) / 2 - 16;
    if (!p.dialBackground || p.dialModel !== state.model) {
      p.dialBackground = dialBackground(w, h);
      p.dialModel = state.model;
    }
    g.clearRect(0, 0, w, h);
    g.drawImage(p.dialBackground, 0, 0);
    const angle = dialAngle;
    g.lineWidth = 8;
    if (d.phase !== undefined) {
      g.strokeStyle = status2colour(d.status);
      g.beginPath();
      g.arc(cx, cy, r, -Math.PI / 2, angle(d.phase));
      g.stroke();
    }
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    // Events of the last two seconds, where the phase was when they arrived.
    const events = state.events.get(p.name) || [];
    const now = Date.now();
    for (const e of events) {
      if (e.phase_seen === null || now - e.seen_ms > 2000) continue;
      const a = angle(e.phase_seen);
      g.globalAlpha = 1 - (now - e.seen_ms) / 2000;
      g.fillStyle = e.type === 'stride' ? '#1f8a4c' : e.type === 'tracking' ? '#c62828'
        : e.type === 'foot' ? (e.kind === 'strike' ? '#ef6c00' : '#8d6e63') : '#2962ff';
      g.beginPath();
      g.arc(cx + (r - 16) * Math.cos(a), cy + (r - 16) * Math.sin(a), 4, 0, 2 * Math.PI);
      g.fill();
      g.globalAlpha = 1;
    }
    if (d.phase !== undefined) {
      const a = angle(d.phase);
      g.strokeStyle = '#1d232b';
      g.lineWidth = 2;
      g.beginPath();
      g.moveTo(cx, cy);
      g.lineTo(cx + (r - 4) * Math.cos(a), cy + (r - 4) * Math.sin(a));
      g.stroke();
      g.fillStyle = '#1d232b';
      g.font = '600 16px system-ui';
      g.fillText((100 * d.phase).toFixed(0) + ' %', cx, cy + 22);
      g.font = '10px system-ui';
      g.fillText('stride ' + d.stride, cx, cy - 22);
    }
  }

  function status2colour(s) {
    return s === 'locked' ? '#1f8a4c' : s === 'lost' ? '#c62828' : '#c77c00';
  }

  function drawFigure(p, d) {
    const g = p.figure.getContext('2d');
    const w = p.figure.width, h = p.figure.height;
    g.clearRect(0, 0, w, h);
    const f = d.figure;
    if (!f) {
      g.fillStyle = '#6b7480';
      g.fillText('no body model for these labels', w / 2, h / 2);
      return;
    }
    // Pelvis at 45 % height; 1 m = 0.42 h.
    const s = 0.42 * h, ox = w / 2, oy = h * 0.45;
    const X = (q) => ox + q[0] * s, Y = (q) => oy - q[1] * s;
    g.lineWidth = 2;
    g.strokeStyle = '#1d232b';
    for (const [a, b] of state.body.bones) {
      const A = f.joints[a], B = f.joints[b];
      if (!A || !B) continue;
      g.beginPath();
      g.moveTo(X(A), Y(A));
      g.lineTo(X(B), Y(B));
      g.stroke();
    }
    g.fillStyle = '#2962ff';
    const missing = new Set(f.missing);
    f.markers.forEach((q, k) => {
      if (!q || missing.has(k)) return;
      g.fillRect(X(q) - 1.5, Y(q) - 1.5, 3, 3);
    });
    g.strokeStyle = '#c62828';
    g.lineWidth = 1.5;
    for (const k of f.missing) {
      const q = f.markers[k];
      if (!q) continue;
      g.beginPath();
      g.moveTo(X(q) - 3, Y(q) - 3); g.lineTo(X(q) + 3, Y(q) + 3);
      g.moveTo(X(q) + 3, Y(q) - 3); g.lineTo(X(q) - 3, Y(q) + 3);
      g.stroke();
    }
  }

  function drawDropout(p, d) {
    const key = d.dropout.join(',') + d.dropout_window_s;
    if (key === p.dropoutKey) return;
    p.dropoutKey = key;
    const g = p.dropout.getContext('2d');
    const w = p.dropout.width, h = p.dropout.height;
    g.clearRect(0, 0, w, h);
    const n = d.dropout.length;
    if (!n) return;
    const bw = w / n;
    let worst = [];
    d.dropout.forEach((x, k) => {
      g.fillStyle = '#eef0f3';
      g.fillRect(k * bw, 0, Math.max(1, bw - 1), h);
      g.fillStyle = x > 0.5 ? '#c62828' : x > 0 ? '#c77c00' : '#1f8a4c';
      const bh = x > 0 ? Math.max(2, x * h) : 2;
      g.fillRect(k * bw, h - bh, Math.max(1, bw - 1), bh);
      if (x > 0) worst.push([x, (state.labels.get(p.name) || [])[k] || `marker ${k}`]);
    });
    worst.sort((a, b) => b[0] - a[0]);
    const text = `marker dropout over the last ${d.dropout_window_s} s (${n} markers` +
      (worst.length ? `; worst: ${worst.slice(0, 4).map(([x, l]) => `${l} ${(100 * x).toFixed(0)} %`).join(', ')})` : '; none missing)');
    setText(p.dropoutCaption, text);
  }

  function drawLedger(p, d) {
    const l = d.ledger_us;
    const now = performance.now();
    if (!l || now - p.ledgerAt < 250) return;  // numbers a person can read: four times a second
    p.ledgerAt = now;
    let total = 0;
    LEDGER_ROWS.forEach(([, key], i) => {
      let ms;
      if (key === 'paint') ms = state.lastPaintLag;
      else if (key === 'total') ms = total;
      else ms = l[key] === null || l[key] === undefined ? undefined : l[key] / 1000;
      if (ms !== undefined && key !== 'total') total += ms;
      setText(p.ledgerCells[i], ms === undefined ? '–' : ms.toFixed(2));
    });
  }

  function drawDeviation(p) {
    const summaries = (state.events.get(p.name) || []).filter((e) => e.type === 'summary');
    if (!summaries.length) return true;
    const last = summaries[summaries.length - 1].seq;
    if (last === p.lastSummary) return true;
    if (deviationBudget <= 0) return false;
    --deviationBudget;
    p.lastSummary = last;
    const shown = summaries.slice(-3);
    const limbs = state.model && state.model.loaded ? state.model.limbs : Object.keys(shown[0].limbs_deg);
    const colours = ['#c5cae9', '#7986cb', '#283593'];
    p.deviation.data.labels = limbs.map((l) => l.replace('left_', 'L ').replace('right_', 'R '));
    p.deviation.data.datasets = shown.map((s, i) => ({
      label: 'stride ' + s.stride, data: limbs.map((l) => s.limbs_deg[l] || 0),
      backgroundColor: colours[i + 3 - shown.length],
    }));
    p.deviation.update('none');
    return true;
  }

  function drawTrail(p) {
    const t = state.trails.get(p.name);
    if (!t || !t.points.length) return;
    const lastSeq = t.points[t.points.length - 1][0];
    if (lastSeq === p.lastTrailSeq && p.lastTrailGen === t.gen) return;
    p.lastTrailSeq = lastSeq;
    p.lastTrailGen = t.gen;
    const pts = t.points.slice(-TRAIL_SHOWN);
    const sx = p.trajectory.scales.x, sy = p.trajectory.scales.y;
    const g = p.trail.getContext('2d');
    g.clearRect(0, 0, p.trail.width, p.trail.height);
    g.save();
    g.beginPath();
    g.rect(sx.left, sy.top, sx.right - sx.left, sy.bottom - sy.top);
    g.clip();
    g.strokeStyle = '#2962ff';
    g.lineWidth = 1.5;
    g.beginPath();
    pts.forEach((q, i) => {
      const x = sx.getPixelForValue(q[2]), y = sy.getPixelForValue(q[3]);
      if (i === 0) g.moveTo(x, y);
      else g.lineTo(x, y);
    });
    g.stroke();
    const now = pts[pts.length - 1];
    g.fillStyle = '#c62828';
    g.beginPath();
    g.arc(sx.getPixelForValue(now[2]), sy.getPixelForValue(now[3]), 4.5, 0, 2 * Math.PI);
    g.fill();
    g.restore();
  }

  function drawEvents(p) {
    const list = state.events.get(p.name) || [];
    const newest = list.length ? list[list.length - 1].seq : 0;
    if (newest === p.lastEventSeq) return;
    p.lastEventSeq = newest;
    const items = p.eventsEl;
    const shownSeq = items.lastElementChild ? Number(items.lastElementChild.dataset.seq) : 0;
    if (list.length && list[0].seq > shownSeq) items.textContent = '';  // a new server: start again
    for (const e of list.slice(-EVENTS_SHOWN)) {
      if (e.seq <= shownSeq && items.childElementCount) continue;
      const li = document.createElement('li');
      li.className = 'ev-' + e.type;
      li.dataset.seq = e.seq;
      li.dataset.type = e.type;
      if (e.keyframe !== undefined) li.dataset.keyframe = e.keyframe;
      if (e.stride !== undefined) li.dataset.stride = e.stride;
      let text = `t=${e.time_s.toFixed(3)} s  `;
      if (e.type === 'keyframe') text += `key-frame K${e.keyframe}`;
      else if (e.type === 'stride') text += `stride ${e.stride} completed, ${e.duration_s.toFixed(3)} s, ${e.cadence.toFixed(1)} steps/min`;
      else if (e.type === 'tracking') text += `tracking ${e.from} → ${e.to} (${e.reason})`;
      else if (e.type === 'summary') text += `stride ${e.stride} deviation summary`;
      else if (e.type === 'foot') text += `${e.foot} foot ${e.kind === 'off' ? 'off' : 'strike'}` + (Math.abs(e.foot_time_s - e.time_s) > 5e-4 ? ` (happened at ${e.foot_time_s.toFixed(3)} s)` : '');
      else text += e.type;
      li.textContent = text;
      items.appendChild(li);
    }
    while (items.childElementCount > EVENTS_SHOWN) items.firstElementChild.remove();
  }

  // ---------------------------------------------------------------- measurements (used by the tests)
  // Frames per second over `ms`, counted by a requestAnimationFrame loop of its own.
  function measureFps(ms) {
    return new Promise((resolve) => {
      const times = [];
      const start = performance.now();
      function tick(t) {
        times.push(t);
        if (t - start < ms) requestAnimationFrame(tick);
        else {
          const gaps = times.slice(1).map((x, i) => x - times[i]).sort((a, b) => a - b);
          resolve({ fps: (times.length - 1) / ((times[times.length - 1] - times[0]) / 1000),
                    p95_frame_ms: gaps[Math.floor(gaps.length * 0.95)] || 0, frames: times.length });
        }
      }
      requestAnimationFrame(tick);
    });
  }

  // Scrolls the overview one step per frame for `ms` and counts the frames.
  function scrollTest(ms, step = 37) {
    const probe = measureFps(ms);
    const start = performance.now();
    let dir = 1;
    function tick(t) {
      const max = tableBody.scrollHeight - tableBody.clientHeight;
      if (tableBody.scrollTop + step * dir > max || tableBody.scrollTop + step * dir < 0) dir = -dir;
      tableBody.scrollTop += step * dir;
      if (t - start < ms) requestAnimationFrame(tick);
    }
    requestAnimationFrame(tick);
    return probe;
  }

  window.addEventListener('error', (e) => perf.pageErrors.push(String(e.message)));

  // ---------------------------------------------------------------- start
  document.getElementById('filter').addEventListener('input', (e) => {
    state.filter = e.target.value.trim().toLowerCase();
    orderDirty = true;
    schedule();
  });
  document.getElementById('problems-only').addEventListener('change', (e) => {
    state.problemsOnly = e.target.checked;
    orderDirty = true;
    schedule();
  });
  buildHead();
  Chart.defaults.animation = false;
  try {
    for (const name of JSON.parse(localStorage.getItem('aspace.watch') || '[]')) open(name);
  } catch (_) { /* nothing stored */ }
  setInterval(() => { for (const name of panels.keys()) dirtyPanels.add(name); schedule(); }, 250);  // fade old event marks
  connect();

  window.aspaceMonitor = { state, perf, panels, open, close, measureFps, scrollTest };
})();
