// The protocol of docs/mr_protocol.md as far as this client needs it: topic names, the messages a
// view subscribes to, and the decoder of the binary cloud chunks. No three.js, no DOM: Node's test
// runner loads this file as it is (test/protocol.test.mjs).

export const PROTOCOL_VERSION = 1;

/** A site or robot name must be one topic level: no '/', '+', '#', whitespace; 1..64 characters. */
export function isTopicLevel(name) {
  return typeof name === 'string' && name.length > 0 && name.length <= 64 && !/[/+#\s]/.test(name);
}

/** Every topic of one studio root, hs/v1/<site>/<robot>/... */
export function topicsFor(site, robot) {
  if (!isTopicLevel(site)) throw new Error(`site '${site}' is not a single topic level`);
  if (!isTopicLevel(robot)) throw new Error(`robot '${robot}' is not a single topic level`);
  const root = `hs/v${PROTOCOL_VERSION}/${site}/${robot}`;
  const leaf = (name) => `${root}/${name}`;
  return {
    root,
    status: leaf('status'),
    description: leaf('description'),
    anchor: leaf('anchor'),
    params: leaf('params'),
    state: leaf('state'),
    overlay: leaf('overlay'),
    cloud: leaf('cloud'),
  };
}

export const VIEWS = ['operator', 'participant'];

/**
 * The subscriptions of a view: [topic filter, QoS]. A participant reads what the ACL lets it read
 * (overlay, anchor, status, description); the operator view everything the studio streams. (A
 * studio of another protocol version publishes under hs/vN/, which the ACL does not let a client
 * subscribe to with a wildcard: the status line says when nothing arrives.)
 */
export function subscriptionsFor(view, topics) {
  const common = [[topics.status, 1], [topics.description, 1], [topics.anchor, 1], [topics.overlay, 0]];
  if (view === 'participant') return common;
  if (view === 'operator') {
    return [...common, [topics.params, 1], [topics.state, 0], [topics.cloud, 0]];
  }
  throw new Error(`view '${view}' is not one of ${VIEWS.join(', ')}`);
}

/** A JSON message: the object, or an Error saying what is wrong (never throws). */
export function parseMessage(bytes) {
  let text;
  try {
    text = new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch {
    return new Error('not UTF-8');
  }
  let msg;
  try {
    msg = JSON.parse(text);
  } catch (e) {
    return new Error(`not JSON (${e.message})`);
  }
  if (msg === null || typeof msg !== 'object' || Array.isArray(msg)) return new Error('not a JSON object');
  return msg;
}

/** null when the message speaks this client's version, else a warning. */
export function versionProblem(msg) {
  if (msg.v === PROTOCOL_VERSION) return null;
  return `protocol version ${JSON.stringify(msg.v)} (this client speaks ${PROTOCOL_VERSION})`;
}

export const CLOUD_MAGIC = 'HSC1';
export const CLOUD_FIXED_HEADER = 57;  // bytes before the frame name

/**
 * One chunk of the binary cloud (docs/mr_protocol.md, `cloud`): little-endian header, then
 * n x 3 x int16 steps of `scale` around `origin`. Returns {seq, index, count, total, n, t, wall,
 * scale, origin, frame, positions (Float32Array of 3n)}; throws an Error naming the first field that
 * does not agree with the chunk's size.
 */
export function decodeCloudChunk(bytes) {
  if (!(bytes instanceof Uint8Array)) throw new Error('expected bytes');
  const size = bytes.byteLength;
  if (size < CLOUD_FIXED_HEADER) throw new Error(`shorter than its header (${size} bytes)`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, size);
  const magic = String.fromCharCode(bytes[0], bytes[1], bytes[2], bytes[3]);
  if (magic !== CLOUD_MAGIC) throw new Error(`bad magic '${magic}'`);
  const version = bytes[4];
  if (version !== PROTOCOL_VERSION) throw new Error(`cloud version ${version} (this client reads ${PROTOCOL_VERSION})`);
  const header = view.getUint16(6, true);
  const nameLength = bytes[56];
  if (header !== CLOUD_FIXED_HEADER + nameLength || header > size) {
    throw new Error(`header length ${header} does not match the frame name (${nameLength} bytes)`);
  }
  const seq = view.getUint32(8, true);
  const index = view.getUint16(12, true);
  const count = view.getUint16(14, true);
  const total = view.getUint32(16, true);
  const n = view.getUint16(20, true);
  if (count === 0 || index >= count) throw new Error(`chunk ${index} of ${count}`);
  if (n > total) throw new Error(`${n} points in the chunk but ${total} in the cloud`);
  if (size !== header + 6 * n) throw new Error(`size ${size} does not match ${n} points`);
  const t = view.getFloat64(24, true);
  const wall = view.getFloat64(32, true);
  const scale = view.getFloat32(40, true);
  const origin = [view.getFloat32(44, true), view.getFloat32(48, true), view.getFloat32(52, true)];
  if (!(scale > 0) || !Number.isFinite(scale) || !origin.every(Number.isFinite)) throw new Error('bad scale or origin');
  const frame = new TextDecoder().decode(bytes.subarray(CLOUD_FIXED_HEADER, header));
  const positions = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) {
    for (let k = 0; k < 3; ++k) {
      positions[3 * i + k] = origin[k] + scale * view.getInt16(header + 6 * i + 2 * k, true);
    }
  }
  return { seq, index, count, total, n, t, wall, scale, origin, frame, positions };
}

/** true when cloud `seq` is newer than `current` (u32 sequence numbers, wrapping). */
export function isNewerSeq(seq, current) {
  if (current === null || current === undefined) return true;
  const ahead = (seq - current) >>> 0;
  return ahead !== 0 && ahead < 0x80000000;
}
