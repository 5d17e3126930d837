// Helpers shared by the browser test and the monitor benchmark: the real aspace processes on
// loopback (capture -> online -> monitor), free ports, and Debian's headless Chromium through
// puppeteer-core. Everything is on 127.0.0.1; every process is stopped by the caller's cleanup.
'use strict';
const { spawn } = require('node:child_process');
const fs = require('node:fs');
const net = require('node:net');
const os = require('node:os');
const path = require('node:path');

const puppeteer = require(path.join(process.env.ASPACE_NODE_MODULES, 'puppeteer-core'));

const binary = process.env.ASPACE_BINARY;
const data = process.env.ASPACE_DATA_DIR;

/** A TCP port p on 127.0.0.1 with p and p + 1 free just now (publish + state endpoint). */
async function freePortPair() {
  const probe = (port) => new Promise((resolve) => {
    const s = net.createServer();
    s.once('error', () => resolve(null));
    s.listen(port, '127.0.0.1', () => { const p = s.address().port; s.close(() => resolve(p)); });
  });
  for (let i = 0; i < 50; ++i) {
    const p = await probe(0);
    if (p && p < 65535 && (await probe(p + 1))) return p;
  }
  throw new Error('no free pair of loopback ports');
}

const children = new Set();

/** Starts `aspace ARGS...`; its stdout/stderr are kept (and echoed to ours when ASPACE_VERBOSE). */
function aspace(name, args) {
  const child = spawn(binary, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  child.label = name;
  child.out = '';
  child.err = '';
  child.stdout.on('data', (d) => { child.out += d; if (process.env.ASPACE_VERBOSE) process.stderr.write(`[${name}] ${d}`); });
  child.stderr.on('data', (d) => { child.err += d; if (process.env.ASPACE_VERBOSE) process.stderr.write(`[${name}] ${d}`); });
  child.exited = new Promise((resolve) => child.on('exit', (code, signal) => { children.delete(child); resolve(code ?? -1); }));
  children.add(child);
  return child;
}

async function stop(child, signal = 'SIGTERM') {
  if (!children.has(child)) return child.exited;
  child.kill(signal);
  const timer = setTimeout(() => child.kill('SIGKILL'), 5000);
  const code = await child.exited;
  clearTimeout(timer);
  return code;
}

async function stopAll() {
  await Promise.all([...children].map((c) => stop(c)));
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function waitFor(what, condition, timeoutMs) {
  const end = Date.now() + timeoutMs;
  let last;
  while (Date.now() < end) {
    last = await condition();
    if (last) return last;
    await sleep(50);
  }
  throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
}

/** Starts the monitor and resolves with its URL (the line it prints). */
async function startMonitor(args) {
  const child = aspace('monitor', ['monitor', ...args]);
  const url = await waitFor('the monitor URL', () => {
    const m = child.out.match(/monitor: (http:\/\/\S+)/);
    if (!m && child.exitCode !== null) throw new Error(`monitor exited: ${child.err}`);
    return m && m[1];
  }, 10000);
  return { child, url };
}

/** The model used by the tests: trained once by the real `aspace train` on CMU subject 07. */
async function model(dir) {
  const file = path.join(dir, 'cmu07.aspace');
  if (fs.existsSync(file)) return file;
  const walks = fs.readdirSync(path.join(data, 'amc/cmu')).filter((f) => /^07_\d+\.amc$/.test(f)).sort()
    .map((f) => path.join(data, 'amc/cmu', f));
  const train = aspace('train', ['train', ...walks, '--out', file + '.tmp']);
  const code = await train.exited;
  if (code !== 0) throw new Error(`aspace train failed: ${train.err}`);
  fs.renameSync(file + '.tmp', file);
  return file;
}

/** Debian's Chromium, headless, with a fresh profile and nothing that reaches the network. */
async function browser() {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'aspace-chromium-'));
  const [width, height] = (process.env.ASPACE_VIEWPORT || '1400x1000').split('x').map(Number);
  const b = await puppeteer.launch({
    executablePath: process.env.ASPACE_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', `--user-data-dir=${profile}`, `--window-size=${width},${height}`],
    defaultViewport: { width, height },
  });
  b.on('disconnected', () => {
    // Chromium may still be writing its profile as it exits: retry, and never fail the run on it.
    try { fs.rmSync(profile, { recursive: true, force: true, maxRetries: 5, retryDelay: 200 }); } catch (_) { /* left in /tmp */ }
  });
  return b;
}

/** Collects the page's console errors and uncaught exceptions. */
function watchConsole(page) {
  const log = [];
  page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warn') log.push({ type: m.type(), text: m.text(), at: Date.now(), url: m.location().url || '' }); });
  page.on('pageerror', (e) => log.push({ type: 'pageerror', text: String(e), at: Date.now() }));
  return log;
}

module.exports = { aspace, stop, stopAll, sleep, waitFor, startMonitor, model, browser, watchConsole, freePortPair, data, binary };
