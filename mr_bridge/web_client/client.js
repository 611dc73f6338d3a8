// The reference headset client of handover-studio (docs/web_client.md): subscribes to one studio's
// topics over MQTT-over-WebSockets (docs/mr_protocol.md), builds the robot from the retained
// description (URDF and STL meshes over HTTP) and draws the scene with three.js — the robot posed
// by the 30 Hz state, the OTPs, the tracked hand, the wrist forces and the depth cloud (operator
// view), or the participant's overlay only — in the anchored frame when an anchor is retained, else
// in the robot's world frame. WebXR immersive-ar where the browser has it.
//
// window.hsClientState holds counters and flags for tests and for a look from the console;
// window.hsClient a few switches (freeze, layer visibility).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { STLLoader } from 'three/addons/loaders/STLLoader.js';
import mqtt from 'mqtt';

import {
  PROTOCOL_VERSION, VIEWS, decodeCloudChunk, isNewerSeq, parseMessage, subscriptionsFor, topicsFor, versionProblem,
} from './protocol.js';
import { buildRobot, parseUrdf } from './urdf.js';

// ---------------------------------------------------------------------------------------------
// options (URL query)

const query = new URLSearchParams(location.search);
const options = {
  broker: query.get('broker') || `ws://${location.hostname || '127.0.0.1'}:9001`,
  site: query.get('site') || 'lab',
  robot: query.get('robot') || 'floka',
  user: query.get('user') || '',
  pass: query.get('pass') || '',
  view: query.get('view') || 'operator',
  clientId: query.get('id') || `web-${Math.random().toString(16).slice(2, 10)}`,
};

const state = {
  protocol: PROTOCOL_VERSION,
  view: options.view,
  broker: options.broker,
  root: null,
  connected: false,
  connects: 0,
  messages: { status: 0, description: 0, anchor: 0, params: 0, state: 0, overlay: 0, cloud: 0 },
  ignored: 0,
  lastMessageAt: null,  // performance.now() [ms]
  latencyMs: null,      // now - the message's wall clock, on the last state/overlay
  studio: null,         // status.state: online | offline
  robotLoaded: false,
  meshes: { expected: 0, loaded: 0, failed: 0 },
  jointStates: 0,       // state messages applied
  seqGaps: 0,
  phase: null,
  anchored: false,
  anchorSource: null,
  cloud: { seq: null, chunks: 0, points: 0 },
  otpVisible: false,
  handVisible: false,
  cue: '',
  xr: 'checking',
  frames: 0,
  framesWithState: 0,  // frames drawn after a state (operator) or overlay (participant) was applied
  ready: false,        // the scene is in: robot built (operator), and a state or overlay drawn
  warnings: [],
  errors: [],
};
window.hsClientState = state;

function warn(text) {
  if (!state.warnings.includes(text)) {
    state.warnings.push(text);
    console.warn(`hs client: ${text}`);
  }
}
function fail(text) {
  if (!state.errors.includes(text)) {
    state.errors.push(text);
    console.error(`hs client: ${text}`);
  }
}

let topics = null;
try {
  if (!VIEWS.includes(options.view)) throw new Error(`view '${options.view}' is not one of ${VIEWS.join(', ')}`);
  topics = topicsFor(options.site, options.robot);
  state.root = topics.root;
} catch (e) {
  fail(e.message);
}

// ---------------------------------------------------------------------------------------------
// three.js scene: `world` is the robot's world frame (z up) inside three.js' y-up scene

const canvas = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, alpha: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
renderer.setSize(window.innerWidth, window.innerHeight, false);
renderer.xr.enabled = true;
const background = new THREE.Color(0x1d2126);
renderer.setClearColor(background, 1);

const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(50, window.innerWidth / window.innerHeight, 0.02, 60);
scene.add(new THREE.HemisphereLight(0xffffff, 0x404850, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.position.set(3, 6, 4);
scene.add(sun);

const world = new THREE.Group();
world.name = 'world';
scene.add(world);
const zUpToYUp = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(1, 0, 0), -Math.PI / 2);
world.quaternion.copy(zUpToYUp);

const grid = new THREE.GridHelper(6, 12, 0x5a6470, 0x363d45);
grid.rotation.x = Math.PI / 2;  // into the world's xy plane
world.add(grid);

const robotBase = new THREE.Group();  // base_link in world (state.base)
robotBase.name = 'robot';
robotBase.visible = false;
world.add(robotBase);

const markers = new THREE.Group();
markers.name = 'markers';
world.add(markers);

const controls = new OrbitControls(camera, canvas);
controls.enableDamping = false;

function placeCamera() {
  // an experimenter's view from beside the person, who stands in front of the robot (+x)
  world.updateMatrixWorld(true);
  camera.position.copy(world.localToWorld(new THREE.Vector3(2.3, -1.7, 1.75)));
  controls.target.copy(world.localToWorld(new THREE.Vector3(0.35, 0, 0.9)));
  camera.up.set(0, 1, 0);
  controls.update();
}
placeCamera();

function unlit(colour, opacity = 1) {
  return new THREE.MeshBasicMaterial({ color: colour, transparent: opacity < 1, opacity, depthWrite: opacity >= 1 });
}
function sphere(radius, colour, opacity = 1) {
  const m = new THREE.Mesh(new THREE.SphereGeometry(radius, 24, 16), unlit(colour, opacity));
  m.visible = false;
  markers.add(m);
  return m;
}
function arrow(colour) {
  const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, colour, 0.04, 0.025);
  a.visible = false;
  markers.add(a);
  return a;
}

export const COLOURS = {
  otpIntegrated: 0x22dd55, otpStatic: 0x22ccee, otpDynamic: 0xff8800, hand: 0xee33cc, handInit: 0x884477,
  object: 0xffd000, force: 0xff3030, gaze: 0xbbbbbb, face: 0xffaa88, reachGoal: 0xffffff, cloud: 0x9fb8d0,
  ready: 0x44ff88,
};
const otp = {
  integrated: sphere(0.045, COLOURS.otpIntegrated, 0.9),
  static: sphere(0.03, COLOURS.otpStatic, 0.75),
  dynamic: sphere(0.03, COLOURS.otpDynamic, 0.75),
};
const hand = sphere(0.04, COLOURS.hand, 0.9);
const handInit = sphere(0.015, COLOURS.handInit);
const handVelocity = arrow(COLOURS.hand);
const object = new THREE.Mesh(new THREE.BoxGeometry(0.07, 0.07, 0.2), new THREE.MeshLambertMaterial({ color: COLOURS.object }));
object.visible = false;
markers.add(object);
const objectPoint = sphere(0.03, COLOURS.object);  // the overlay has the centre only
const forces = { right: arrow(COLOURS.force), left: arrow(COLOURS.force) };
const face = sphere(0.05, COLOURS.face, 0.6);
const reachGoal = sphere(0.012, COLOURS.reachGoal);
const gazeLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
  new THREE.LineBasicMaterial({ color: COLOURS.gaze }));
gazeLine.visible = false;
markers.add(gazeLine);
const readyRing = new THREE.Mesh(new THREE.TorusGeometry(0.09, 0.01, 10, 40), unlit(COLOURS.ready));
readyRing.visible = false;
markers.add(readyRing);

const cloudGeometry = new THREE.BufferGeometry();
cloudGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * 4096), 3));
cloudGeometry.setDrawRange(0, 0);
const cloud = new THREE.Points(cloudGeometry, new THREE.PointsMaterial({ color: COLOURS.cloud, size: 0.014 }));
cloud.name = 'cloud';
cloud.frustumCulled = false;
world.add(cloud);

const layers = { robot: robotBase, markers, cloud, grid };
let frozen = false;
window.hsClient = {
  /** Stops (true) or resumes applying incoming messages to the scene; counters go on. */
  freeze(on) { frozen = Boolean(on); },
  /** Shows or hides a layer: robot, markers, cloud, grid. */
  setVisible(layer, on) {
    if (!layers[layer]) throw new Error(`no layer ${layer}`);
    hidden[layer] = !on;
  },
  layers: Object.keys(layers),
};
const hidden = {};

// ---------------------------------------------------------------------------------------------
// the robot from the description

const stlLoader = new STLLoader();
const geometryCache = new Map();  // asset version (or URL) -> Promise<BufferGeometry>
const materials = new Map();
let robot = null;
let robotVersion = null;
let jointIndex = [];  // [index in state.q, joint name]

function materialFor(rgba) {
  const key = rgba.join(',');
  if (!materials.has(key)) {
    const colour = new THREE.Color().setRGB(rgba[0], rgba[1], rgba[2], THREE.SRGBColorSpace);
    materials.set(key, new THREE.MeshLambertMaterial({ color: colour, transparent: rgba[3] < 1, opacity: rgba[3] }));
  }
  return materials.get(key);
}

async function fetchChecked(url, kind) {
  const r = await fetch(url, { cache: 'no-cache' });
  if (!r.ok) throw new Error(`${kind} ${url}: HTTP ${r.status}`);
  return r;
}

async function loadDescription(d) {
  const urdfUrl = d?.urdf?.url;
  if (typeof urdfUrl !== 'string' || !Array.isArray(d.joints)) throw new Error('description without urdf.url or joints');
  const version = d.urdf.version ?? urdfUrl;
  jointIndex = d.joints.map((name, i) => [i, name]);
  if (robot && version === robotVersion) return;  // the same robot: keep it
  const base = d.assets?.base ?? new URL('.', urdfUrl).href;
  let versions = new Map();
  if (d.assets?.manifest) {
    try {
      const manifest = await (await fetchChecked(d.assets.manifest, 'manifest')).json();
      versions = new Map(manifest.map((e) => [e.path, e.version]));
    } catch (e) {
      warn(`no asset manifest (${e.message}); meshes are fetched without versions`);
    }
  }
  const text = await (await fetchChecked(urdfUrl, 'URDF')).text();
  const model = parseUrdf(text);
  const loadMesh = (filename) => {
    const url = new URL(filename, base).href;
    const key = versions.get(filename) ?? url;
    if (!geometryCache.has(key)) {
      if (!/\.stl$/i.test(filename)) return Promise.reject(new Error(`${filename}: only STL meshes are read`));
      geometryCache.set(key, fetchChecked(url, 'mesh').then((r) => r.arrayBuffer()).then((b) => stlLoader.parse(b)));
    }
    return geometryCache.get(key);
  };
  const built = buildRobot(model, loadMesh, materialFor);
  state.meshes = { expected: built.meshCount, loaded: 0, failed: 0 };
  const result = await built.meshes;
  state.meshes = { expected: built.meshCount, loaded: result.loaded, failed: result.failed };
  for (const e of result.errors) warn(`mesh: ${e}`);
  if (robot) robotBase.remove(robot.object);
  robot = built;
  robotVersion = version;
  robotBase.add(robot.object);
  const missing = d.joints.filter((name) => !robot.setJoint(name, 0));
  if (missing.length) warn(`joints not in the URDF: ${missing.join(', ')}`);
  state.robotLoaded = true;
}

// ---------------------------------------------------------------------------------------------
// messages

const v3 = (a) => (Array.isArray(a) && a.length === 3 && a.every(Number.isFinite) ? a : null);

function place(mesh, p) {
  const at = v3(p);
  mesh.visible = at !== null;
  if (at) mesh.position.set(at[0], at[1], at[2]);
  return mesh.visible;
}

function pointArrow(a, from, vector, metresPer, minimum) {
  const o = v3(from), f = v3(vector);
  const length = f ? Math.hypot(f[0], f[1], f[2]) : 0;
  a.visible = Boolean(o && f && length > minimum);
  if (!a.visible) return;
  a.position.set(o[0], o[1], o[2]);
  a.setDirection(new THREE.Vector3(f[0], f[1], f[2]).divideScalar(length));
  const l = Math.min(0.6, Math.max(0.05, length * metresPer));
  a.setLength(l, Math.min(0.05, 0.3 * l), Math.min(0.03, 0.18 * l));
}

function showCue(ready, robotGives) {
  let cue = '';
  if (ready?.release === true) cue = 'Take it — the robot lets go';
  else if (ready?.grasp === true) cue = 'Give it — the robot takes it';
  state.cue = cue;
  const el = document.getElementById('cue');
  el.textContent = cue;
  el.hidden = cue === '';
  readyRing.visible = cue !== '' && otp.integrated.visible;
  if (readyRing.visible) readyRing.position.copy(otp.integrated.position);
  if (robotGives !== undefined) state.robotGives = robotGives;
}

let lastSeq = null;
function applyState(s) {
  if (!robot) return false;
  const base = s.base;
  if (base && v3(base.p) && Array.isArray(base.q) && base.q.length === 4) {
    robotBase.position.fromArray(base.p);
    robotBase.quaternion.fromArray(base.q).normalize();
  }
  if (Array.isArray(s.q)) {
    for (const [i, name] of jointIndex) if (i < s.q.length && Number.isFinite(s.q[i])) robot.setJoint(name, s.q[i]);
  }
  robotBase.visible = true;
  state.phase = s.phase ?? null;
  const o = s.otp ?? {};
  place(otp.static, o.static);
  place(otp.dynamic, o.dynamic);
  place(otp.integrated, o.integrated);
  state.otpVisible = otp.integrated.visible || otp.static.visible || otp.dynamic.visible;
  const h = s.hand ?? {};
  const tracked = h.state === 'tracking' || h.state === 'recovering';
  place(hand, tracked ? h.p : null);
  place(handInit, tracked ? h.init : null);
  pointArrow(handVelocity, tracked ? h.p : null, tracked ? h.v : null, 0.5, 0.05);
  state.handVisible = hand.visible;
  if (s.object && v3(s.object.p)) {
    object.visible = true;
    object.position.fromArray(s.object.p);
    if (Array.isArray(s.object.q) && s.object.q.length === 4) object.quaternion.fromArray(s.object.q).normalize();
  } else {
    object.visible = false;
  }
  objectPoint.visible = false;
  for (const side of ['right', 'left']) {
    const w = s.wrench?.[side];
    pointArrow(forces[side], w?.valid ? w.o : null, w?.valid ? w.f : null, 0.04, 0.2);
  }
  const g = s.gaze;
  gazeLine.visible = Boolean(g && v3(g.origin) && v3(g.target));
  if (gazeLine.visible) {
    gazeLine.geometry.setFromPoints([new THREE.Vector3(...g.origin), new THREE.Vector3(...g.target)]);
  }
  place(face, s.face);
  place(reachGoal, s.reach_goal);
  showCue(s.ready);
  return true;
}

function applyOverlay(o) {
  state.phase = o.phase ?? null;
  place(otp.integrated, o.otp);
  otp.static.visible = otp.dynamic.visible = false;
  state.otpVisible = otp.integrated.visible;
  place(hand, o.hand);
  state.handVisible = hand.visible;
  handInit.visible = handVelocity.visible = false;
  place(objectPoint, o.object);
  object.visible = false;
  showCue(o.ready, o.robot_gives);
  return true;
}

function applyAnchor(a) {
  state.anchorSource = a.source ?? null;
  const trusted = (a.source === 'manual' || a.source === 'marker') && v3(a.p) && Array.isArray(a.q) && a.q.length === 4;
  state.anchored = Boolean(trusted);
  if (trusted) {
    // q·x + p: the robot's world frame in the headset's (y-up) frame
    world.position.fromArray(a.p);
    world.quaternion.fromArray(a.q).normalize();
  } else {
    world.position.set(0, 0, 0);
    world.quaternion.copy(zUpToYUp);
  }
  placeCamera();
}

let cloudChunks = new Map();
function applyCloudChunk(c) {
  if (c.frame !== 'world') {
    warn(`cloud in frame '${c.frame}' (expected world): not drawn`);
    return;
  }
  if (c.seq !== state.cloud.seq) {
    if (state.cloud.seq !== null && !isNewerSeq(c.seq, state.cloud.seq)) return;  // a late chunk of an old cloud
    cloudChunks = new Map();
    state.cloud.seq = c.seq;
  }
  cloudChunks.set(c.index, c.positions);
  let total = 0;
  for (const p of cloudChunks.values()) total += p.length;
  let attribute = cloudGeometry.getAttribute('position');
  if (attribute.array.length < total) {
    attribute = new THREE.BufferAttribute(new Float32Array(Math.max(total, 2 * attribute.array.length)), 3);
    cloudGeometry.setAttribute('position', attribute);
  }
  let at = 0;
  for (const p of cloudChunks.values()) {
    attribute.array.set(p, at);
    at += p.length;
  }
  attribute.needsUpdate = true;
  cloudGeometry.setDrawRange(0, total / 3);
  state.cloud.points = total / 3;
}

let pending = { state: null, overlay: null, anchor: null };
let appliedSinceFrame = false;
let descriptionLoading = null;
let latestDescription = null;

function onMessage(topic, payload, retained) {
  const leaf = topic.slice(topics.root.length + 1);
  if (!(leaf in state.messages)) return;
  state.messages[leaf] += 1;
  state.lastMessageAt = performance.now();
  if (leaf === 'cloud') {
    try {
      const chunk = decodeCloudChunk(payload);
      state.cloud.chunks += 1;
      if (!frozen) applyCloudChunk(chunk);
    } catch (e) {
      state.ignored += 1;
      warn(`cloud chunk ignored: ${e.message}`);
    }
    return;
  }
  const msg = parseMessage(payload);
  if (msg instanceof Error) {
    state.ignored += 1;
    warn(`${leaf}: ${msg.message}`);
    return;
  }
  const problem = versionProblem(msg);
  if (problem) {
    state.ignored += 1;
    warn(`${leaf}: ${problem}: ignored`);
    return;
  }
  if (Number.isFinite(msg.wall) && (leaf === 'state' || leaf === 'overlay')) {
    state.latencyMs = Date.now() - 1000 * msg.wall;
  }
  switch (leaf) {
    case 'status':
      state.studio = msg.state ?? null;
      if (msg.protocol !== undefined && msg.protocol !== PROTOCOL_VERSION) {
        warn(`the studio says protocol ${msg.protocol}, this client speaks ${PROTOCOL_VERSION}`);
      }
      break;
    case 'description':
      // a participant sees the real robot (or none): only the operator view builds the model
      if (options.view !== 'operator') break;
      latestDescription = msg;
      if (!descriptionLoading) loadLatestDescription();
      break;
    case 'anchor': pending.anchor = msg; break;
    case 'state':
      if (Number.isInteger(msg.seq)) {
        if (lastSeq !== null && msg.seq > lastSeq + 1) state.seqGaps += 1;
        lastSeq = msg.seq;
      }
      pending.state = msg;
      break;
    case 'overlay':
      if (options.view === 'participant') pending.overlay = msg;
      break;
    default: break;
  }
  void retained;
}

function loadLatestDescription() {
  const d = latestDescription;
  latestDescription = null;
  descriptionLoading = loadDescription(d)
    .catch((e) => fail(`robot description: ${e.message}`))
    .finally(() => {
      descriptionLoading = null;
      if (latestDescription) loadLatestDescription();  // a newer one came while loading
    });
}

// ---------------------------------------------------------------------------------------------
// MQTT over WebSockets

let client = null;
function connect(user, pass) {
  if (!topics) return;
  if (client) client.end(true);
  const statusEl = document.getElementById('status-connection');
  statusEl.textContent = `connecting to ${options.broker}`;
  client = mqtt.connect(options.broker, {
    protocolVersion: 4,
    clean: true,
    clientId: options.clientId,
    username: user || undefined,
    password: pass || undefined,
    keepalive: 20,
    reconnectPeriod: 2000,
    connectTimeout: 10000,
  });
  client.on('connect', () => {
    state.connected = true;
    state.connects += 1;
    document.getElementById('login').hidden = true;
    const subs = subscriptionsFor(options.view, topics);
    client.subscribe(Object.fromEntries(subs.map(([t, qos]) => [t, { qos }])), (err, granted) => {
      if (err) fail(`subscribe: ${err.message}`);
      for (const g of granted ?? []) if (g.qos === 128) warn(`the broker refused ${g.topic} (ACL)`);
    });
  });
  client.on('message', (topic, payload, packet) => onMessage(topic, payload, packet.retain));
  client.on('close', () => { state.connected = false; });
  client.on('offline', () => { state.connected = false; });
  client.on('error', (e) => {
    const refused = e?.code === 4 || e?.code === 5 || /not authori[sz]ed|bad user/i.test(e?.message ?? '');
    if (refused) {
      fail(`the broker refused ${user ? `user '${user}'` : 'an anonymous client'}: ${e.message}`);
      client.end(true);
      document.getElementById('login').hidden = false;
    } else {
      warn(`mqtt: ${e.message}`);
    }
  });
}

document.getElementById('login').addEventListener('submit', (ev) => {
  ev.preventDefault();
  const form = new FormData(ev.target);
  state.errors = state.errors.filter((e) => !e.startsWith('the broker refused'));
  connect(String(form.get('user') ?? ''), String(form.get('pass') ?? ''));
});

// ---------------------------------------------------------------------------------------------
// status line

let lastCounts = { state: 0, overlay: 0, at: performance.now() };
const rates = { state: 0, overlay: 0 };
function updateStatus() {
  const now = performance.now();
  if (now - lastCounts.at >= 1000) {
    const dt = (now - lastCounts.at) / 1000;
    rates.state = (state.messages.state - lastCounts.state) / dt;
    rates.overlay = (state.messages.overlay - lastCounts.overlay) / dt;
    lastCounts = { state: state.messages.state, overlay: state.messages.overlay, at: now };
  }
  const conn = document.getElementById('status-connection');
  const offline = state.studio === 'offline';
  conn.className = state.connected && !offline ? 'ok' : 'bad';
  const who = options.user ? ` as ${options.user}` : '';
  conn.textContent = state.connected
    ? `${offline ? 'studio offline' : 'connected'}${who} · ${options.view} · ${state.root}`
    : `not connected to ${options.broker}`;
  const age = state.lastMessageAt === null ? 'no message yet' : `last message ${((now - state.lastMessageAt) / 1000).toFixed(1)} s ago`;
  const rate = options.view === 'operator' ? `state ${rates.state.toFixed(0)}/s` : `overlay ${rates.overlay.toFixed(0)}/s`;
  const latency = state.latencyMs === null ? '' : ` · latency ${state.latencyMs.toFixed(0)} ms`;
  const frame = state.anchored ? `anchored (${state.anchorSource})` : 'robot frame';
  document.getElementById('status-age').textContent = `${age} · ${rate}${latency} · ${frame}`;
  const problems = [...state.errors, ...state.warnings];
  if (state.connected && state.lastMessageAt === null && state.connects > 0) {
    problems.push(`nothing on ${state.root}/ yet (a studio of another protocol version publishes under hs/vN/)`);
  }
  document.getElementById('status-warning').textContent = problems.slice(-2).join(' · ');
}
setInterval(updateStatus, 250);

// ---------------------------------------------------------------------------------------------
// WebXR

let xrSession = null;
async function setupXr() {
  const button = document.getElementById('enter-ar');
  if (!navigator.xr) {
    state.xr = 'no WebXR (needs https or localhost)';
    return;
  }
  const supported = await navigator.xr.isSessionSupported('immersive-ar').catch(() => false);
  state.xr = supported ? 'immersive-ar' : 'no immersive-ar';
  if (!supported) return;
  button.hidden = false;
  button.addEventListener('click', async () => {
    if (xrSession) {
      await xrSession.end();
      return;
    }
    try {
      const session = await navigator.xr.requestSession('immersive-ar', {
        requiredFeatures: ['local-floor'],
        optionalFeatures: ['dom-overlay'],
        domOverlay: { root: document.getElementById('overlay') },
      });
      renderer.xr.setReferenceSpaceType('local-floor');
      await renderer.xr.setSession(session);
      xrSession = session;
      button.textContent = 'Leave AR';
      grid.visible = false;
      renderer.setClearColor(background, 0);  // the passthrough shows the room
      session.addEventListener('end', () => {
        xrSession = null;
        button.textContent = 'Enter AR';
        grid.visible = true;
        renderer.setClearColor(background, 1);
      });
    } catch (e) {
      warn(`AR: ${e.message}`);
    }
  });
}
setupXr();

// ---------------------------------------------------------------------------------------------
// frames

function onResize() {
  if (renderer.xr.isPresenting) return;
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight, false);
}
window.addEventListener('resize', onResize);

renderer.setAnimationLoop(() => {
  if (!frozen) {
    if (pending.anchor) {
      applyAnchor(pending.anchor);
      pending.anchor = null;
    }
    if (pending.state && applyState(pending.state)) {
      pending.state = null;
      state.jointStates += 1;
      appliedSinceFrame = true;
    }
    if (pending.overlay && applyOverlay(pending.overlay)) {
      pending.overlay = null;
      appliedSinceFrame = true;
    }
  }
  if (readyRing.visible && !frozen) {
    readyRing.scale.setScalar(1 + 0.15 * Math.sin(0.006 * performance.now()));
    readyRing.lookAt(camera.getWorldPosition(new THREE.Vector3()));
  }
  for (const [name, layer] of Object.entries(layers)) {
    if (hidden[name]) layer.visible = false;
    else if (name === 'robot') layer.visible = robot !== null && (options.view === 'operator' && state.jointStates > 0);
    else if (name === 'grid') layer.visible = !renderer.xr.isPresenting;
    else layer.visible = true;
  }
  if (!renderer.xr.isPresenting) controls.update();
  renderer.render(scene, camera);
  state.frames += 1;
  if (appliedSinceFrame) {
    state.framesWithState += 1;
    appliedSinceFrame = false;
  }
  state.ready = state.framesWithState > 0 && (options.view === 'participant' || state.robotLoaded);
});

if (topics) connect(options.user, options.pass);
updateStatus();
