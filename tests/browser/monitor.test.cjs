// The live monitor page in headless Chromium against the real chain on loopback: `aspace capture`
// (CMU 02_01 and 02_02, a walker not in the model) -> `aspace online` -> `aspace monitor`. Checks:
// the page lists the sessions; the phase advances; events appear in order (key-frames in order
// between stride completions); a capture restart and a monitor restart are survived (the page
// reconnects by itself and shows live data again); no script errors, and no console errors but the
// refused connections while the monitor is down. Screenshots go to docs/ when ASPACE_SCREENSHOTS is
// set to a folder. Usage: node monitor.test.cjs WORK_DIR (run by tests/browser/run.sh).
'use strict';
const assert = require('node:assert/strict');
const path = require('node:path');
const fs = require('node:fs');
const P = require('./pipeline.cjs');

const work = process.argv[2];
const shots = process.env.ASPACE_SCREENSHOTS;
const walk = (n) => path.join(P.data, 'amc/cmu', n);
const t0 = Date.now();
const step = (what) => console.log(`[${((Date.now() - t0) / 1000).toFixed(1)} s] ${what}`);

async function main() {
  fs.mkdirSync(work, { recursive: true });
  const model = await P.model(work);
  step('model ready');
  const cap = await P.freePortPair();
  let onl = await P.freePortPair();
  while (Math.abs(onl - cap) < 2) onl = await P.freePortPair();
  const captureArgs = ['capture', walk('02_01.amc'), walk('02_02.amc'), '--publish', String(cap), '--loop', '--quiet'];
  let capture = P.aspace('capture', captureArgs);
  const online = P.aspace('online', ['online', '--model', model, '--frames', String(cap), '--publish', String(onl), '--quiet']);
  const monitorArgs = ['--from', String(onl), '--from', String(cap), '--model', model, '--quiet'];
  let { child: monitor, url } = await P.startMonitor([...monitorArgs, '--http', '127.0.0.1:0']);
  const httpPort = new URL(url).port;
  step(`monitor on ${url}`);

  const browser = await P.browser();
  const page = await browser.newPage();
  const log = P.watchConsole(page);
  step('browser started');
  await page.goto(url);
  step('page loaded');
  const rows = () => page.evaluate(() => Object.fromEntries([...window.aspaceMonitor.state.rows].map(([k, v]) => [k, v])));

  // 1. The sessions are listed, with phase from the online stage.
  await P.waitFor('both sessions with a phase', async () => {
    const r = await rows();
    return r['02_01'] && r['02_02'] && r['02_01'].phase !== null && r['02_02'].phase !== null;
  }, 15000);
  const listed = await page.$$eval('#table-rows .row', (els) => els.filter((e) => e.style.display !== 'none').map((e) => e.dataset.session));
  assert.deepEqual(listed.sort(), ['02_01', '02_02']);
  step('sessions listed');

  // 2. Open both session views (clicking the rows) and watch the phase advance.
  for (const name of ['02_01', '02_02']) await page.click(`#table-rows .row[data-session="${name}"]`);
  await P.waitFor('the session views', () => page.evaluate(() => window.aspaceMonitor.panels.size === 2 &&
    window.aspaceMonitor.state.details.has('02_01')), 5000);
  const phases = [];
  for (let k = 0; k < 12; ++k) {
    phases.push(await page.evaluate(() => window.aspaceMonitor.state.details.get('02_01').phase));
    await P.sleep(100);
  }
  // Unwrapped progress over 1.1 s of walking (about one stride a second): well over a tenth of a cycle.
  let progress = 0;
  for (let k = 1; k < phases.length; ++k) progress += ((phases[k] - phases[k - 1]) % 1 + 1.5) % 1 - 0.5;
  assert.ok(progress > 0.3, `phase advanced by ${progress.toFixed(3)} cycles in 1.1 s: ${phases}`);
  step(`phase advances (${progress.toFixed(2)} cycles in 1.1 s)`);

  // 3. Events appear in order: ascending arrival numbers, key-frames in cyclic order between strides.
  await P.waitFor('ten events in the session view', () =>
    page.$$eval('.panel[data-session="02_01"] .events li', (els) => els.length >= 10), 15000);
  const checkEvents = async () => {
    const events = await page.evaluate(() => window.aspaceMonitor.state.events.get('02_01').map((e) => ({ seq: e.seq, type: e.type, keyframe: e.keyframe })));
    for (let k = 1; k < events.length; ++k) assert.ok(events[k].seq > events[k - 1].seq, 'events out of order');
    const kfs = events.filter((e) => e.type === 'keyframe' || e.type === 'tracking');
    const count = (await page.evaluate(() => window.aspaceMonitor.state.model.keyframes.length));
    let inOrder = 0;
    for (let k = 1; k < kfs.length; ++k) {
      if (kfs[k].type !== 'keyframe' || kfs[k - 1].type !== 'keyframe') continue;
      assert.equal(kfs[k].keyframe, (kfs[k - 1].keyframe + 1) % count, `key-frame K${kfs[k].keyframe} after K${kfs[k - 1].keyframe}`);
      ++inOrder;
    }
    assert.ok(inOrder >= 3, `only ${inOrder} consecutive key-frame pairs`);
    const dom = await page.$$eval('.panel[data-session="02_01"] .events li', (els) => els.map((e) => Number(e.dataset.seq)));
    for (let k = 1; k < dom.length; ++k) assert.ok(dom[k] > dom[k - 1], 'events shown out of order');
    return events.length;
  };
  step(`events in order (${await checkEvents()} checked)`);
  // Foot events (wire 1.1) reach the page: strikes and offs of both feet, and the list names them.
  await P.waitFor('strikes and foot offs of both feet in the session view', async () => {
    const kinds = await page.evaluate(() => (window.aspaceMonitor.state.events.get('02_01') || [])
      .filter((e) => e.type === 'foot').map((e) => `${e.foot} foot ${e.kind}`));
    const shown = await page.$$eval('.panel[data-session="02_01"] .events li[data-type="foot"]',
      (els) => els.filter((e) => /(right|left) foot (strike|off)/.test(e.textContent)).length);
    return shown > 0 && ['right foot strike', 'left foot strike', 'right foot off', 'left foot off'].every((k) => kinds.includes(k));
  }, 15000);
  step('foot strikes and offs of both feet shown');

  if (shots) await page.screenshot({ path: path.join(shots, 'monitor.png'), fullPage: true });

  // 4. The capture restarts: the page shows the sessions again with a new generation and live phase.
  const before = await rows();
  await P.stop(capture);
  await P.waitFor('the sessions to go silent', async () => (await rows())['02_01'].status === 'silent', 8000);
  capture = P.aspace('capture', captureArgs);
  await P.waitFor('the restarted capture on the page', async () => {
    const r = (await rows())['02_01'];
    return r && r.gen > before['02_01'].gen && r.status !== 'silent' && r.phase !== null && r.frames > 10;
  }, 15000);
  step('capture restart survived');

  // 5. The monitor restarts on the same port: the page reconnects by itself, keeps its session views.
  const hellos = await page.evaluate(() => window.aspaceMonitor.perf.hellos);
  const downAt = Date.now();
  await P.stop(monitor);
  await P.waitFor('the page to notice', () => page.evaluate(() => document.getElementById('connection').dataset.state === 'reconnecting'), 5000);
  ({ child: monitor } = await P.startMonitor([...monitorArgs, '--http', `127.0.0.1:${httpPort}`]));
  const upAt = Date.now();
  await P.waitFor('the page to reconnect', () => page.evaluate((h) => window.aspaceMonitor.perf.hellos > h &&
    document.getElementById('connection').dataset.state === 'live', hellos), 10000);
  const seqBefore = await page.evaluate(() => window.aspaceMonitor.state.lastEventSeq.get('02_01') || 0);
  await P.waitFor('live rows and new events after the monitor restart', () => page.evaluate((s) => {
    const m = window.aspaceMonitor;
    const r = m.state.rows.get('02_01');
    const events = m.state.events.get('02_01') || [];
    // Enough key-frames for the order check: foot strikes and offs (wire 1.1) share the event list.
    const keyframes = events.filter((e) => e.type === 'keyframe').length;
    return r && r.phase !== null && m.panels.size === 2 && events.length >= 10 && keyframes >= 6 &&
      events[events.length - 1].seq !== s;
  }, seqBefore), 15000);
  step(`monitor restart survived (down ${((upAt - downAt) / 1000).toFixed(1)} s)`);
  await checkEvents();
  if (shots) await page.screenshot({ path: path.join(shots, 'monitor-restarted.png'), fullPage: true });

  // 6. No script errors; console errors only for the refused connections while the monitor was down.
  const perf = await page.evaluate(() => window.aspaceMonitor.perf);
  assert.deepEqual(perf.pageErrors, []);
  const unexpected = log.filter((e) => !(e.type === 'error' && /ERR_CONNECTION_REFUSED|ERR_EMPTY_RESPONSE|ERR_INCOMPLETE_CHUNKED_ENCODING/.test(e.text) &&
    e.at >= downAt - 1000 && e.at <= upAt + 3000));
  assert.deepEqual(unexpected, [], 'console errors: ' + JSON.stringify(unexpected));
  step(`no console errors (${log.length} refused connections while the monitor was down)`);

  await browser.close();
  assert.equal(await P.stop(monitor), 0);
  assert.equal(await P.stop(capture), 0);
  assert.equal(await P.stop(online), 0);
  console.log('monitor browser test: passed');
}

main().catch(async (e) => {
  console.error(e.stack || String(e));
  await P.stopAll();
  process.exit(1);
});
