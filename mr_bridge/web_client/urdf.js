// A URDF as a three.js object tree: one Group per link, a fixed Group per joint origin and a moving
// Group per joint (rotation about the axis, or translation along it), visuals as meshes (STL through
// the loader the caller gives) or as primitives (box, cylinder, sphere). Mimic joints follow their
// leader. Frames are the URDF's own (z up); the caller places the root.
import * as THREE from 'three';

function numbers(text, count, fallback) {
  if (text === null || text === undefined || text.trim() === '') return fallback.slice();
  const v = text.trim().split(/\s+/).map(Number);
  if (v.length !== count || !v.every(Number.isFinite)) throw new Error(`expected ${count} numbers, got '${text}'`);
  return v;
}

function directChild(el, tag) {
  for (const c of el.children) if (c.tagName === tag) return c;
  return null;
}

function directChildren(el, tag) {
  return [...el.children].filter((c) => c.tagName === tag);
}

/** URDF origin (xyz, rpy about fixed axes: R = Rz(yaw) Ry(pitch) Rx(roll)) onto an Object3D. */
function applyOrigin(object, originEl) {
  const xyz = numbers(originEl?.getAttribute('xyz'), 3, [0, 0, 0]);
  const rpy = numbers(originEl?.getAttribute('rpy'), 3, [0, 0, 0]);
  object.position.set(xyz[0], xyz[1], xyz[2]);
  object.quaternion.setFromEuler(new THREE.Euler(rpy[0], rpy[1], rpy[2], 'ZYX'));
}

function colourOf(materialEl, named) {
  if (!materialEl) return null;
  const colour = directChild(materialEl, 'color');
  if (colour) return numbers(colour.getAttribute('rgba'), 4, [0.7, 0.7, 0.7, 1]);
  return named.get(materialEl.getAttribute('name')) ?? null;
}

/** The URDF's structure: {name, links: [{name, visuals}], joints: [...], root}. Throws on bad XML. */
export function parseUrdf(text) {
  const doc = new DOMParser().parseFromString(text, 'application/xml');
  const robot = doc.documentElement;
  if (!robot || robot.tagName !== 'robot' || doc.getElementsByTagName('parsererror').length) {
    throw new Error('not a URDF (no <robot> element)');
  }
  const named = new Map();
  for (const m of directChildren(robot, 'material')) {
    const c = directChild(m, 'color');
    if (c) named.set(m.getAttribute('name'), numbers(c.getAttribute('rgba'), 4, [0.7, 0.7, 0.7, 1]));
  }
  const links = directChildren(robot, 'link').map((l) => ({
    name: l.getAttribute('name'),
    visuals: directChildren(l, 'visual').map((v) => {
      const g = directChild(v, 'geometry');
      const shape = g ? [...g.children][0] : null;
      const geometry = { type: shape ? shape.tagName : 'none' };
      if (geometry.type === 'mesh') {
        geometry.filename = shape.getAttribute('filename');
        geometry.scale = numbers(shape.getAttribute('scale'), 3, [1, 1, 1]);
      } else if (geometry.type === 'box') {
        geometry.size = numbers(shape.getAttribute('size'), 3, [0.1, 0.1, 0.1]);
      } else if (geometry.type === 'cylinder') {
        geometry.radius = Number(shape.getAttribute('radius'));
        geometry.length = Number(shape.getAttribute('length'));
      } else if (geometry.type === 'sphere') {
        geometry.radius = Number(shape.getAttribute('radius'));
      }
      return { origin: directChild(v, 'origin'), geometry, rgba: colourOf(directChild(v, 'material'), named) };
    }),
  }));
  const joints = directChildren(robot, 'joint').map((j) => {
    const mimic = directChild(j, 'mimic');
    const axis = numbers(directChild(j, 'axis')?.getAttribute('xyz'), 3, [1, 0, 0]);
    return {
      name: j.getAttribute('name'),
      type: j.getAttribute('type'),
      parent: directChild(j, 'parent')?.getAttribute('link'),
      child: directChild(j, 'child')?.getAttribute('link'),
      origin: directChild(j, 'origin'),
      axis: new THREE.Vector3(...axis).normalize(),
      mimic: mimic
        ? {
            joint: mimic.getAttribute('joint'),
            multiplier: Number(mimic.getAttribute('multiplier') ?? 1),
            offset: Number(mimic.getAttribute('offset') ?? 0),
          }
        : null,
    };
  });
  const children = new Set(joints.map((j) => j.child));
  const roots = links.filter((l) => !children.has(l.name));
  if (roots.length !== 1) throw new Error(`expected one root link, found ${roots.length}`);
  return { name: robot.getAttribute('name'), links, joints, root: roots[0].name };
}

/**
 * Builds the object tree. `loadMesh(filename)` returns a Promise of a BufferGeometry (or rejects);
 * `materialFor(rgba)` a material. Returns {object, links (name -> Group), setJoint(name, value),
 * meshes: Promise of {loaded, failed, errors}, meshCount}.
 */
export function buildRobot(model, loadMesh, materialFor) {
  const links = new Map();
  for (const l of model.links) {
    const g = new THREE.Group();
    g.name = `link:${l.name}`;
    links.set(l.name, g);
  }
  const moving = new Map();  // joint name -> {joint, group}
  for (const j of model.joints) {
    const parent = links.get(j.parent), child = links.get(j.child);
    if (!parent || !child) throw new Error(`joint ${j.name}: unknown link`);
    const origin = new THREE.Group();
    origin.name = `joint:${j.name}`;
    applyOrigin(origin, j.origin);
    const motion = new THREE.Group();
    origin.add(motion);
    motion.add(child);
    parent.add(origin);
    moving.set(j.name, { joint: j, group: motion });
  }
  const pending = [];
  let meshCount = 0;
  for (const l of model.links) {
    for (const v of l.visuals) {
      const holder = new THREE.Group();
      applyOrigin(holder, v.origin);
      links.get(l.name).add(holder);
      const material = materialFor(v.rgba ?? [0.7, 0.7, 0.7, 1]);
      const g = v.geometry;
      if (g.type === 'mesh') {
        ++meshCount;
        holder.scale.set(g.scale[0], g.scale[1], g.scale[2]);
        pending.push(loadMesh(g.filename).then((geometry) => {
          const mesh = new THREE.Mesh(geometry, material);
          mesh.name = `mesh:${g.filename}`;
          holder.add(mesh);
        }));
      } else if (g.type === 'box') {
        holder.add(new THREE.Mesh(new THREE.BoxGeometry(g.size[0], g.size[1], g.size[2]), material));
      } else if (g.type === 'cylinder') {
        const c = new THREE.Mesh(new THREE.CylinderGeometry(g.radius, g.radius, g.length, 24), material);
        c.rotation.x = Math.PI / 2;  // three.js cylinders run along y, URDF ones along z
        holder.add(c);
      } else if (g.type === 'sphere') {
        holder.add(new THREE.Mesh(new THREE.SphereGeometry(g.radius, 20, 14), material));
      }
    }
  }
  const values = new Map();
  const apply = (entry, value) => {
    const { joint, group } = entry;
    if (joint.type === 'revolute' || joint.type === 'continuous') {
      group.quaternion.setFromAxisAngle(joint.axis, value);
    } else if (joint.type === 'prismatic') {
      group.position.copy(joint.axis).multiplyScalar(value);
    }
  };
  const followers = new Map();  // leader -> mimic joints
  for (const { joint } of moving.values()) {
    if (!joint.mimic) continue;
    if (!followers.has(joint.mimic.joint)) followers.set(joint.mimic.joint, []);
    followers.get(joint.mimic.joint).push(moving.get(joint.name));
  }
  function setJoint(name, value) {
    const entry = moving.get(name);
    if (!entry || !Number.isFinite(value)) return false;
    values.set(name, value);
    apply(entry, value);
    for (const f of followers.get(name) ?? []) apply(f, f.joint.mimic.multiplier * value + f.joint.mimic.offset);
    return true;
  }
  const meshes = Promise.allSettled(pending).then((results) => ({
    loaded: results.filter((r) => r.status === 'fulfilled').length,
    failed: results.filter((r) => r.status === 'rejected').length,
    errors: results.filter((r) => r.status === 'rejected').map((r) => String(r.reason?.message ?? r.reason)),
  }));
  return { object: links.get(model.root), links, setJoint, values, meshes, meshCount };
}
