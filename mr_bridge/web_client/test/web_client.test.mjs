// The web client end to end (tests/CMakeLists.txt: hs_web_client_test): the repository's Mosquitto
// template on free loopback ports (MQTT + WebSockets, its ACL, fresh passwords), `handover-studio
// serve` streaming the simulator and serving the page, and headless Chromium (Debian's, through
// playwright-core) opening the page it prints — once as the operator, once as a participant.
// Each view must receive its scene and draw it: a screenshot that is not blank, with robot pixels
// (operator: the same frame rendered with the robot hidden differs) and marker pixels.
//
// Environment (ctest sets it): HS_EXE, HS_SOURCE_DIR, HS_OUT_DIR (screenshots), HS_MOSQUITTO,
// HS_CHROMIUM (default /usr/bin/chromium); HS_DOCS_IMAGE=path also writes the operator screenshot
// there (docs/images/web_client.png). Without HS_EXE the test is skipped (`npm test` elsewhere).
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { contentOf, decodePng, differingPixels } from './png.mjs';

const env = process.env;
const enabled = Boolean(env.HS_EXE);
const source = env.HS_SOURCE_DIR ?? fileURLToPath(new URL('../../../', import.meta.url));
const out = env.HS_OUT_DIR ?? os.tmpdir();
const chromiumPath = env.HS_CHROMIUM ?? '/usr/bin/chromium';
const started = Date.now();
const BUDGET_MS = 55000;  // the whole file; ctest's TIMEOUT is a little above
const BACKGROUND = [0x1d, 0x21, 0x26];  // client.js: the clear colour
const VIEWPORT = { width: 960, height: 600 };

function log(text) {
  console.log(`[${((Date.now() - started) / 1000).toFixed(1)} s] ${text}`);
}
function left(ms) {
  return Math.max(1000, Math.min(ms, BUDGET_MS - (Date.now() - started)));
}

// whatever happens, nothing outlives the test
const children = [];
const watchdog = setTimeout(() => {
  console.error(`web client test: over ${BUDGET_MS / 1000} s, giving up`);
  for (const c of children) c.kill('SIGKILL');
  process.exit(1);
}, BUDGET_MS + 3000);
watchdog.unref();

function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

function accepts(port) {
  return new Promise((resolve) => {
    const sock = net.connect(port, '127.0.0.1');
    sock.once('connect', () => { sock.destroy(); resolve(true); });
    sock.once('error', () => resolve(false));
  });
}

async function waitFor(what, done, ms) {
  const until = Date.now() + left(ms);
  while (Date.now() < until) {
    if (await done()) return;
    await new Promise((r) => setTimeout(r, 50));
  }
  throw new Error(`timed out waiting for ${what}`);
}

function run(file, args, options = {}) {
  const child = spawn(file, args, { stdio: ['ignore', 'pipe', 'pipe'], ...options });
  children.push(child);
  child.output = '';
  child.exited = null;
  child.stdout.on('data', (d) => { child.output += d; });
  child.stderr.on('data', (d) => { child.output += d; });
  child.on('exit', (code, signal) => { child.exited = { code, signal }; });
  return child;
}

async function stop(child, ms = 8000) {
  if (!child || child.exited) return;
  child.kill('SIGTERM');
  const until = Date.now() + ms;
  while (!child.exited && Date.now() < until) await new Promise((r) => setTimeout(r, 25));
  if (!child.exited) child.kill('SIGKILL');
}

const ctx = {};

before(async () => {
  if (!enabled) return;
  ctx.dir = fs.mkdtempSync(path.join(os.tmpdir(), 'hs_web_client_'));
  const made = spawnSync(path.join(source, 'config/mqtt/make_passwords.sh'), [ctx.dir], { encoding: 'utf8' });
  assert.equal(made.status, 0, `make_passwords.sh: ${made.stderr}`);
  const password = (user) => fs.readFileSync(path.join(ctx.dir, `${user}.pass`), 'utf8').trim();
  ctx.password = password;

  // the broker: the repository's template (filled by run_broker.sh), MQTT and WebSockets on free
  // loopback ports
  ctx.mqttPort = await freePort();
  ctx.wsPort = await freePort();
  const conf = spawnSync(path.join(source, 'config/mqtt/run_broker.sh'),
    ['--config-only', '--mqtt-port', String(ctx.mqttPort), '--ws-port', String(ctx.wsPort), '--dir', ctx.dir],
    { encoding: 'utf8' });
  assert.equal(conf.status, 0, `run_broker.sh --config-only: ${conf.stderr}`);
  ctx.broker = run(env.HS_MOSQUITTO ?? '/usr/sbin/mosquitto', ['-c', path.join(ctx.dir, 'mosquitto.conf')]);
  await waitFor('mosquitto', async () => {
    if (ctx.broker.exited) throw new Error(`mosquitto exited: ${ctx.broker.output}`);
    return (await accepts(ctx.mqttPort)) && (await accepts(ctx.wsPort));
  }, 10000);
  log(`mosquitto on MQTT ${ctx.mqttPort}, WebSockets ${ctx.wsPort}`);

  // the studio: the simulator streamed, the page served; it prints the address to open
  ctx.httpPort = await freePort();
  ctx.serve = run(env.HS_EXE, ['serve', '--mqtt', `mqtt://127.0.0.1:${ctx.mqttPort}`, '--site', 'lab',
    '--robot-id', 'floka', '--http-port', String(ctx.httpPort), '--duration', '50'],
  { cwd: source, env: { ...env, HS_MQTT_PASSWORD: password('studio') } });
  await waitFor('serve to print the client address', () => {
    if (ctx.serve.exited) throw new Error(`serve exited: ${ctx.serve.output}`);
    return /open (http:\/\/\S+\/client\/\S*)/.test(ctx.serve.output);
  }, 20000);
  ctx.printed = new URL(ctx.serve.output.match(/open (http:\/\/\S+\/client\/\S*)/)[1]);
  log(`serve prints ${ctx.printed.href}`);

  if (!fs.existsSync(path.join(source, 'mr_bridge/web_client/node_modules/playwright-core'))) {
    throw new Error('mr_bridge/web_client/node_modules is missing: run scripts/setup.sh (npm ci there)');
  }
  const { chromium } = await import('playwright-core');
  ctx.profile = fs.mkdtempSync(path.join(os.tmpdir(), 'hs_web_client_profile_'));
  ctx.browser = await chromium.launchPersistentContext(ctx.profile, {
    executablePath: chromiumPath,
    headless: true,
    viewport: VIEWPORT,
    // WebGL 2 on SwiftShader without a GPU (BUILD_NOTES)
    args: ['--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--ignore-gpu-blocklist',
      // no reaching out: the machine's network is closed and Chromium would retry at every start
      '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run',
      '--disable-quic'],
    timeout: left(15000),
  });
  log('chromium up');
});

after(async () => {
  if (!enabled) return;
  await ctx.browser?.close().catch(() => {});
  await stop(ctx.serve);
  await stop(ctx.broker);
  for (const d of [ctx.dir, ctx.profile]) if (d) fs.rmSync(d, { recursive: true, force: true });
  clearTimeout(watchdog);
});

/** The printed address with the test broker's WebSocket port, a user and a view. */
function clientUrl(view, user) {
  const u = new URL(ctx.printed.href);
  assert.equal(u.pathname, '/client/');
  assert.equal(u.searchParams.get('site'), 'lab');
  assert.equal(u.searchParams.get('robot'), 'floka');
  assert.match(u.searchParams.get('broker') ?? '', /^ws:\/\//);
  u.searchParams.set('broker', `ws://127.0.0.1:${ctx.wsPort}`);
  u.searchParams.set('view', view);
  u.searchParams.set('user', user);
  u.searchParams.set('pass', ctx.password(user));
  return u.href;
}

async function openPage(url) {
  const page = await ctx.browser.newPage();
  page.problems = [];
  page.on('pageerror', (e) => page.problems.push(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') page.problems.push(`console: ${m.text()}`); });
  page.on('requestfailed', (r) => page.problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  await page.goto(url, { timeout: left(10000) });
  return page;
}

const clientState = (page) => page.evaluate(() => window.hsClientState ?? null);

/** Waits until `condition(state)` holds in the page; fails with the page's state and problems. */
async function waitForClient(page, what, condition, ms) {
  try {
    await page.waitForFunction(condition, null, { timeout: left(ms), polling: 100 });
  } catch {
    const s = await clientState(page).catch(() => null);
    assert.fail(`${what}: not within ${ms / 1000} s\nstate: ${JSON.stringify(s)}\n${page.problems.join('\n')}`);
  }
}

async function nextFrames(page, n = 3) {
  const f = (await clientState(page)).frames;
  await page.waitForFunction((target) => window.hsClientState.frames >= target, f + n, { timeout: left(5000) });
}

/**
 * The frozen scene: a screenshot as a person sees it (saved as `name`.png), then the canvas alone
 * (status line hidden, it ticks) drawn as it is and with `layer` hidden.
 */
async function withAndWithout(page, layer, name) {
  await page.evaluate(() => window.hsClient.freeze(true));
  await nextFrames(page);
  const shown = await page.screenshot({ path: path.join(out, `${name}.png`) });
  await page.evaluate(() => { document.getElementById('overlay').style.visibility = 'hidden'; });
  await nextFrames(page);
  const canvasOnly = await page.screenshot();
  await page.evaluate((l) => window.hsClient.setVisible(l, false), layer);
  await nextFrames(page);
  const hidden = await page.screenshot({ path: path.join(out, `${name}_without_${layer}.png`) });
  await page.evaluate((l) => {
    window.hsClient.setVisible(l, true);
    window.hsClient.freeze(false);
    document.getElementById('overlay').style.visibility = '';
  }, layer);
  return { shown, image: decodePng(canvasOnly), without: decodePng(hidden) };
}

test('operator view: the robot posed by the joint state, markers and the cloud', { skip: !enabled }, async () => {
  const page = await openPage(clientUrl('operator', 'operator'));
  await waitForClient(page, 'the robot built and 10 joint states drawn', () => {
    const s = window.hsClientState;
    return s.ready && s.robotLoaded && s.meshes.expected > 0 && s.meshes.loaded === s.meshes.expected &&
      s.jointStates >= 10;
  }, 25000);
  await waitForClient(page, 'a cloud', () => window.hsClientState.cloud.points > 0, 10000);
  const s = await clientState(page);
  log(`operator: ${s.jointStates} states drawn, ${s.meshes.loaded} meshes, ${s.cloud.points} cloud points, ` +
    `phase ${s.phase}, ${s.frames} frames, latency ${s.latencyMs?.toFixed(0)} ms`);
  assert.equal(s.connected, true);
  assert.equal(s.meshes.failed, 0);
  assert.equal(s.anchored, false);  // serve publishes an unset anchor: the robot frame
  assert.equal(s.studio, 'online');
  assert.deepEqual(s.errors, []);
  assert.ok(s.messages.description >= 1 && s.messages.status >= 1 && s.messages.anchor >= 1, JSON.stringify(s.messages));
  assert.ok(s.messages.cloud >= 1 && s.messages.params >= 1, JSON.stringify(s.messages));
  const status = await page.textContent('#status');
  assert.match(status, /connected as operator · operator · hs\/v1\/lab\/floka/);
  assert.match(status, /last message \d+\.\d s ago/);

  const shot = await withAndWithout(page, 'robot', 'web_client_operator');
  const content = contentOf(shot.image, BACKGROUND);
  const robotPixels = differingPixels(shot.image, shot.without);
  log(`operator: ${(100 * content.fraction).toFixed(1)} % drawn, ${content.colours} colours, ${robotPixels} robot pixels`);
  assert.ok(content.fraction > 0.05 && content.colours > 100, `blank: ${JSON.stringify(content)}`);
  assert.ok(robotPixels > 0.02 * VIEWPORT.width * VIEWPORT.height, `only ${robotPixels} robot pixels`);
  const markerShot = await withAndWithout(page, 'markers', 'web_client_operator_markers');
  const markerPixels = differingPixels(markerShot.image, markerShot.without);
  log(`operator: ${markerPixels} marker pixels`);
  assert.ok(markerPixels > 50, `only ${markerPixels} marker pixels`);
  if (env.HS_DOCS_IMAGE) fs.writeFileSync(env.HS_DOCS_IMAGE, shot.shown);
  assert.deepEqual(page.problems, []);
  await page.close();
});

test('participant view: the overlay only, as the ACL allows', { skip: !enabled }, async () => {
  const page = await openPage(clientUrl('participant', 'participant'));
  await waitForClient(page, '5 overlays drawn', () => {
    const s = window.hsClientState;
    return s.ready && s.messages.overlay >= 5;
  }, 15000);
  // the OTP (where the robot offers or takes the object) comes within the scenario's first seconds
  await waitForClient(page, 'the OTP', () => window.hsClientState.otpVisible, 20000);
  const s = await clientState(page);
  log(`participant: ${s.messages.overlay} overlays, phase ${s.phase}, cue '${s.cue}'`);
  assert.equal(s.messages.state, 0);
  assert.equal(s.messages.cloud, 0);
  assert.equal(s.messages.params, 0);
  assert.ok(s.messages.description >= 1 && s.messages.status >= 1 && s.messages.anchor >= 1, JSON.stringify(s.messages));
  assert.deepEqual(s.errors, []);
  assert.match(await page.textContent('#status'), /connected as participant · participant/);
  const shot = await withAndWithout(page, 'markers', 'web_client_participant');
  const content = contentOf(shot.image, BACKGROUND);
  const markerPixels = differingPixels(shot.image, shot.without);
  log(`participant: ${(100 * content.fraction).toFixed(1)} % drawn, ${markerPixels} overlay pixels`);
  assert.ok(content.fraction > 0.01, `blank: ${JSON.stringify(content)}`);
  assert.ok(markerPixels > 50, `only ${markerPixels} overlay pixels`);
  const robotShot = await withAndWithout(page, 'robot', 'web_client_participant_robot');
  assert.equal(differingPixels(robotShot.image, robotShot.without), 0, 'a participant sees no robot model');
  assert.deepEqual(page.problems, []);
  await page.close();
});
