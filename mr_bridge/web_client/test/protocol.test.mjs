// The client's side of docs/mr_protocol.md without a browser: topic names, what each view
// subscribes to, and the cloud chunk decoder on chunks laid out by hand after the protocol's table.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import {
  decodeCloudChunk, isNewerSeq, isTopicLevel, parseMessage, subscriptionsFor, topicsFor, versionProblem,
} from '../protocol.js';

/** A chunk as the table in docs/mr_protocol.md lays it out. */
function chunk({ seq = 7, index = 0, count = 1, total, points, scale = 0.001, origin = [1, -2, 0.5], frame = 'world' }) {
  const name = new TextEncoder().encode(frame);
  const header = 57 + name.length;
  const bytes = new Uint8Array(header + 6 * points.length);
  const v = new DataView(bytes.buffer);
  bytes.set([0x48, 0x53, 0x43, 0x31], 0);  // H S C 1
  bytes[4] = 1;
  bytes[5] = 0;
  v.setUint16(6, header, true);
  v.setUint32(8, seq, true);
  v.setUint16(12, index, true);
  v.setUint16(14, count, true);
  v.setUint32(16, total ?? points.length, true);
  v.setUint16(20, points.length, true);
  v.setFloat64(24, 12.5, true);
  v.setFloat64(32, 1766041735.25, true);
  v.setFloat32(40, scale, true);
  origin.forEach((o, k) => v.setFloat32(44 + 4 * k, o, true));
  bytes[56] = name.length;
  bytes.set(name, 57);
  points.forEach((p, i) => p.forEach((q, k) => v.setInt16(header + 6 * i + 2 * k, q, true)));
  return bytes;
}

test('topics are one root per site and robot, and levels are checked', () => {
  const t = topicsFor('lab', 'floka');
  assert.equal(t.root, 'hs/v1/lab/floka');
  assert.equal(t.state, 'hs/v1/lab/floka/state');
  assert.equal(t.cloud, 'hs/v1/lab/floka/cloud');
  for (const bad of ['', 'a/b', 'a+', '#', 'a b', 'x'.repeat(65)]) {
    assert.equal(isTopicLevel(bad), false, bad);
    assert.throws(() => topicsFor(bad, 'floka'));
  }
});

test('a participant subscribes to what its ACL lets it read, the operator to everything streamed', () => {
  const t = topicsFor('lab', 'floka');
  const participant = subscriptionsFor('participant', t).map(([topic]) => topic.split('/').pop()).sort();
  assert.deepEqual(participant, ['anchor', 'description', 'overlay', 'status']);
  const operator = subscriptionsFor('operator', t).map(([topic]) => topic.split('/').pop()).sort();
  assert.deepEqual(operator, ['anchor', 'cloud', 'description', 'overlay', 'params', 'state', 'status']);
  assert.throws(() => subscriptionsFor('spectator', t));
});

test('cloud chunks decode to origin + scale * steps', () => {
  const c = decodeCloudChunk(chunk({ seq: 9, index: 1, count: 3, total: 5, points: [[0, 0, 0], [1000, -500, 32767]] }));
  assert.equal(c.seq, 9);
  assert.equal(c.index, 1);
  assert.equal(c.count, 3);
  assert.equal(c.total, 5);
  assert.equal(c.n, 2);
  assert.equal(c.frame, 'world');
  assert.equal(c.t, 12.5);
  assert.equal(c.wall, 1766041735.25);
  const expected = [1, -2, 0.5, 2, -2.5, 0.5 + 32.767];
  expected.forEach((x, i) => assert.ok(Math.abs(c.positions[i] - x) < 1e-4, `${i}: ${c.positions[i]} vs ${x}`));
});

test('corrupt chunks are refused with a reason', () => {
  const good = chunk({ points: [[1, 2, 3]] });
  assert.doesNotThrow(() => decodeCloudChunk(good));
  const broken = (edit) => {
    const b = good.slice();
    edit(b, new DataView(b.buffer));
    return b;
  };
  assert.throws(() => decodeCloudChunk(good.subarray(0, 40)), /shorter/);
  assert.throws(() => decodeCloudChunk(broken((b) => { b[0] = 0x58; })), /magic/);
  assert.throws(() => decodeCloudChunk(broken((b) => { b[4] = 2; })), /version/);
  assert.throws(() => decodeCloudChunk(broken((b, v) => v.setUint16(6, 60, true))), /header length/);
  assert.throws(() => decodeCloudChunk(broken((b, v) => v.setUint16(20, 2, true))), /points/);
  assert.throws(() => decodeCloudChunk(broken((b, v) => v.setUint16(12, 1, true))), /chunk 1 of 1/);
  assert.throws(() => decodeCloudChunk(good.subarray(0, good.length - 1)), /size/);
  assert.throws(() => decodeCloudChunk(broken((b, v) => v.setFloat32(40, 0, true))), /scale/);
});

test('newer cloud sequence numbers wrap around', () => {
  assert.equal(isNewerSeq(5, null), true);
  assert.equal(isNewerSeq(6, 5), true);
  assert.equal(isNewerSeq(5, 6), false);
  assert.equal(isNewerSeq(5, 5), false);
  assert.equal(isNewerSeq(1, 0xffffffff), true);
});

test('messages of another protocol version are told apart', () => {
  const enc = (s) => new TextEncoder().encode(s);
  assert.equal(versionProblem(parseMessage(enc('{"v":1,"t":0}'))), null);
  assert.match(versionProblem(parseMessage(enc('{"v":2,"t":0}'))), /protocol version 2/);
  assert.match(versionProblem(parseMessage(enc('{"t":0}'))), /protocol version undefined/);
  assert.ok(parseMessage(enc('[1]')) instanceof Error);
  assert.ok(parseMessage(enc('{')) instanceof Error);
  assert.ok(parseMessage(new Uint8Array([0xff, 0xfe])) instanceof Error);
});
