// Monitor benchmarks against the real chain on loopback (capture -> online -> monitor), printing
// one JSON line per figure. Run through bench/monitor/run.sh (it installs puppeteer-core):
//
//   cpu [SESSIONS=200] [CLIENTS=5] [SECONDS=20]
//       CPU of `aspace monitor` (serving CLIENTS event-stream readers, each watching 4 sessions
//       besides the overview) against `aspace listen --json > /dev/null` on the same two publishers,
//       measured side by side over the same seconds (utime + stime from /proc).
//   page [SESSIONS=20] [SECONDS=10]
//       headless Chromium with one session view open per session: lag from the server's send
//       (server_ms, wall clock) to the paint callback (Date.now()), p50/p99, beside a plain
//       event-stream reader's in the same run; frames per second, beside the same page with no
//       session view open in the same run.
//   scale [SESSIONS=500] [SECONDS=10]
//       headless Chromium, overview only: row updates per second of every session (min, p5,
//       median) and frames per second while scrolling the overview.
'use strict';
const fs = require('node:fs');
const http = require('node:http');
const os = require('node:os');
const path = require('node:path');
const P = require('../../tests/browser/pipeline.cjs');

const [mode = 'cpu', ...rest] = process.argv.slice(2);
const num = (i, d) => (rest[i] !== undefined ? Number(rest[i]) : d);
const work = process.env.ASPACE_BENCH_WORK || path.join(os.tmpdir(), 'aspace-bench-monitor');
const walks = ['02_01.amc', '02_02.amc'].map((f) => path.join(P.data, 'amc/cmu', f));

function cpuTicks(pid) {
  const fields = fs.readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
  return Number(fields[11]) + Number(fields[12]);  // utime + stime, clock ticks (100 per second here)
}

function loadAverage() { return os.loadavg().map((x) => x.toFixed(2)); }

async function chain(sessions) {
  fs.mkdirSync(work, { recursive: true });
  const model = await P.model(work);
  const cap = await P.freePortPair();
  let onl = await P.freePortPair();
  while (Math.abs(onl - cap) < 2) onl = await P.freePortPair();
  const files = [], names = [];
  for (let k = 0; k < sessions; ++k) {
    files.push(walks[k % 2]);
    names.push('--session', 's' + String(k).padStart(3, '0'));
  }
  const capture = P.aspace('capture', ['capture', ...files, ...names, '--publish', String(cap), '--loop', '--quiet']);
  const online = P.aspace('online', ['online', '--model', model, '--frames', String(cap), '--publish', String(onl), '--quiet']);
  await P.sleep(1000);
  const { child: monitor, url } = await P.startMonitor(['--from', String(onl), '--from', String(cap), '--model', model, '--quiet',
                                                       '--http', '127.0.0.1:0', '--max-clients', '32']);
  return { model, cap, onl, capture, online, monitor, url, names: names.filter((n, i) => i % 2 === 1) };
}

/** An event-stream reader (what a page does, minus the drawing), watching `watch` sessions. */
function sseReader(url, watch) {
  const reader = { updates: 0, bytes: 0, lags: [] };
  const req = http.get(new URL('events', url), (res) => {
    let buffer = '';
    res.setEncoding('utf8');
    res.on('data', (chunk) => {
      buffer += chunk;
      reader.bytes += chunk.length;
      let at;
      while ((at = buffer.indexOf('\n\n')) >= 0) {
        const message = buffer.slice(0, at);
        buffer = buffer.slice(at + 2);
        const data = message.split('\n').filter((l) => l.startsWith('data: ')).map((l) => l.slice(6)).join('\n');
        if (!data) continue;
        const m = JSON.parse(data);
        if (message.includes('event: hello')) {
          const body = JSON.stringify({ client: m.client, sessions: watch });
          const post = http.request(new URL('api/watch', url), { method: 'POST', headers: { 'Content-Type': 'application/json' } });
          post.on('error', () => {});
          post.end(body);
        } else {
          ++reader.updates;
          reader.lags.push(Date.now() - m.server_ms);
        }
      }
    });
  });
  req.on('error', () => {});
  reader.close = () => req.destroy();
  return reader;
}

function percentile(values, q) {
  const v = [...values].sort((a, b) => a - b);
  return v.length ? v[Math.min(v.length - 1, Math.floor(q * v.length))] : null;
}

async function cpu() {
  const sessions = num(0, 200), clients = num(1, 5), seconds = num(2, 20);
  const c = await chain(sessions);
  const readers = [];
  for (let k = 0; k < clients; ++k) readers.push(sseReader(c.url, c.names.slice(4 * k, 4 * k + 4)));
  // The baseline: the same two publishers printed as JSON lines to /dev/null.
  const devnull = fs.openSync('/dev/null', 'w');
  const { spawn } = require('node:child_process');
  const listens = [c.onl, c.cap].map((port) => spawn(P.binary, ['listen', String(port), '--json'], { stdio: ['ignore', devnull, 'ignore'] }));
  await P.sleep(5000);  // warm-up: every session known, snapshots done
  const pids = { monitor: c.monitor.pid, capture: c.capture.pid, online: c.online.pid };
  const start = Object.fromEntries(Object.entries(pids).map(([k, pid]) => [k, cpuTicks(pid)]));
  const listenStart = listens.map((l) => cpuTicks(l.pid));
  const t0 = Date.now();
  const u0 = readers.map((r) => r.updates);
  await P.sleep(seconds * 1000);
  const wall = (Date.now() - t0) / 1000;
  const used = Object.fromEntries(Object.entries(pids).map(([k, pid]) => [k, (cpuTicks(pid) - start[k]) / 100 / wall]));
  const listen = listens.reduce((sum, l, i) => sum + (cpuTicks(l.pid) - listenStart[i]), 0) / 100 / wall;
  const stats = JSON.parse(await (await fetch(new URL('api/stats', c.url))).text());
  const result = {
    bench: 'monitor-cpu', sessions, clients, seconds: wall,
    monitor_core_fraction: +used.monitor.toFixed(4), listen_json_core_fraction: +listen.toFixed(4),
    ratio_monitor_to_listen: +(used.monitor / listen).toFixed(3),
    capture_core_fraction: +used.capture.toFixed(4), online_core_fraction: +used.online.toFixed(4),
    updates_per_client_per_s: readers.map((r, i) => +((r.updates - u0[i]) / wall).toFixed(1)),
    client_lag_p99_ms: percentile(readers.flatMap((r) => r.lags), 0.99),
    bus_lost: stats.bus.lost, coalesced: stats.clients.coalesced, tick_hold_us: stats.tick_hold_us,
    load_average: loadAverage(),
  };
  console.log(JSON.stringify(result));
  readers.forEach((r) => r.close());
  listens.forEach((l) => l.kill('SIGTERM'));
  await P.stopAll();
}

async function page() {
  const sessions = num(0, 20), seconds = num(1, 10);
  const c = await chain(sessions);
  const browser = await P.browser();
  const tab = await browser.newPage();
  await tab.goto(c.url);
  await P.waitFor('every session', () => tab.evaluate((n) => window.aspaceMonitor.state.rows.size >= n, sessions), 20000);
  await P.sleep(2000);
  // Baseline in the same run: the same page and traffic with no session view open.
  const fpsOverview = await tab.evaluate((ms) => window.aspaceMonitor.measureFps(ms), seconds * 500);
  await tab.evaluate((names) => names.forEach((n) => window.aspaceMonitor.open(n)), c.names);
  await P.waitFor('every view in sight drawn', () => tab.evaluate(() => {
    const m = window.aspaceMonitor;
    return [...m.panels.values()].filter((p) => p.visible).every((p) => m.state.details.has(p.name));
  }), 20000);
  await P.sleep(2000);
  // A plain event-stream reader in this process, watching the same sessions: the lag without drawing.
  const reader = sseReader(c.url, c.names);
  await P.sleep(1000);
  reader.lags.length = 0;
  await tab.evaluate(() => { const p = window.aspaceMonitor.perf; p.lags.length = 0; p.t0 = { o: p.overviewMs, p: p.panelsMs, j: p.parseMs, b: p.bytes, d: p.panelDraws }; });
  const fps = await tab.evaluate((ms) => window.aspaceMonitor.measureFps(ms), seconds * 1000);
  const perf = await tab.evaluate(() => {
    const p = window.aspaceMonitor.perf;
    return { lags: p.lags, coalesced: window.aspaceMonitor.state.clientStats.coalesced, overview: p.overviewMs - p.t0.o,
             panels: p.panelsMs - p.t0.p, parse: p.parseMs - p.t0.j, bytes: p.bytes - p.t0.b, draws: p.panelDraws - p.t0.d,
             visible: [...window.aspaceMonitor.panels.values()].filter((x) => x.visible).length };
  });
  reader.close();
  const lag = (v) => ({ n: v.length, p50: percentile(v, 0.5), p99: percentile(v, 0.99), max: percentile(v, 1) });
  console.log(JSON.stringify({
    bench: 'monitor-page', sessions, panels: sessions, panels_in_view: perf.visible, seconds,
    lag_send_to_paint_ms: lag(perf.lags), lag_send_to_reader_ms: lag(reader.lags),
    draws_per_s_per_view_in_sight: +(perf.draws / seconds / Math.max(1, perf.visible)).toFixed(1),
    fps: +fps.fps.toFixed(1), p95_frame_ms: +fps.p95_frame_ms.toFixed(1), fps_overview_only: +fpsOverview.fps.toFixed(1),
    ratio_fps_to_overview_only: +(fps.fps / fpsOverview.fps).toFixed(3),
    main_thread_ms_per_s: { overview: +(perf.overview / seconds).toFixed(1), panels: +(perf.panels / seconds).toFixed(1), parse: +(perf.parse / seconds).toFixed(1) },
    stream_kB_per_s: +(perf.bytes / 1024 / seconds).toFixed(1), coalesced: perf.coalesced, load_average: loadAverage(),
  }));
  if (process.env.ASPACE_SCREENSHOTS) await tab.screenshot({ path: path.join(process.env.ASPACE_SCREENSHOTS, 'monitor-20-panels.png'), fullPage: false });
  await browser.close();
  await P.stopAll();
}

async function scale() {
  const sessions = num(0, 500), seconds = num(1, 10);
  const c = await chain(sessions);
  const browser = await P.browser();
  const tab = await browser.newPage();
  await tab.goto(c.url);
  await P.waitFor('every session', () => tab.evaluate((n) => window.aspaceMonitor.state.rows.size >= n, sessions), 30000);
  await P.sleep(2000);
  const before = await tab.evaluate(() => Object.fromEntries(window.aspaceMonitor.perf.rowUpdates));
  const t0 = Date.now();
  const fps = await tab.evaluate((ms) => window.aspaceMonitor.scrollTest(ms), seconds * 1000);
  const wall = (Date.now() - t0) / 1000;
  const after = await tab.evaluate(() => Object.fromEntries(window.aspaceMonitor.perf.rowUpdates));
  const rates = Object.keys(after).map((k) => (after[k] - (before[k] || 0)) / wall).sort((a, b) => a - b);
  const stats = JSON.parse(await (await fetch(new URL('api/stats', c.url))).text());
  console.log(JSON.stringify({
    bench: 'monitor-scale', sessions, seconds: wall, sessions_seen: rates.length,
    row_updates_hz: { min: +rates[0].toFixed(2), p5: +percentile(rates, 0.05).toFixed(2), median: +percentile(rates, 0.5).toFixed(2) },
    scroll_fps: +fps.fps.toFixed(1), scroll_p95_frame_ms: +fps.p95_frame_ms.toFixed(1),
    bus_lost: stats.bus.lost, coalesced: stats.clients.coalesced, load_average: loadAverage(),
  }));
  if (process.env.ASPACE_SCREENSHOTS) await tab.screenshot({ path: path.join(process.env.ASPACE_SCREENSHOTS, 'monitor-500.png') });
  await browser.close();
  await P.stopAll();
}

({ cpu, page, scale })[mode]().catch(async (e) => {
  console.error(e.stack || String(e));
  await P.stopAll();
  process.exit(1);
});
