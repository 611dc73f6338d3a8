#!/usr/bin/env python3
"""Generates the Floka robot description: assets/robots/floka/floka.urdf and its meshes.

Floka is a Meka M1 mobile manipulator with the Floka head. The kinematic figures (joint origins,
axes, limits, speeds, efforts) are the ones of ../shared/spec/HANDOVER.md section 4; the meshes are
simple shapes of our own, built here from a few primitives (prisms, tapered capsules, ellipsoids) and
written as binary STL. The left arm and hand are the right ones mirrored in the robot's x-z plane:
origins get y -> -y, joint axes a -> -M a (so that equal joint values give mirrored poses and the
limits stay the same), fixed rotations R -> M R M.

Run from anywhere; it rewrites the files in place and is deterministic. Pure Python, no packages.
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "assets", "robots", "floka")
MESH_DIR = os.path.join(OUT, "meshes")
DEG = math.pi / 180.0

# ----------------------------------------------------------------------------------------------
# small linear algebra on tuples


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def scale(a, s):
    return tuple(x * s for x in a)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    n = norm(a)
    return scale(a, 1.0 / n)


def matmul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def rpy_to_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = ((1, 0, 0), (0, cr, -sr), (0, sr, cr))
    ry = ((cp, 0, sp), (0, 1, 0), (-sp, 0, cp))
    rz = ((cy, -sy, 0), (sy, cy, 0), (0, 0, 1))
    return matmul(rz, matmul(ry, rx))


def matrix_to_rpy(m):
    # URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)
    pitch = math.asin(max(-1.0, min(1.0, -m[2][0])))
    if abs(math.cos(pitch)) > 1e-9:
        roll = math.atan2(m[2][1], m[2][2])
        yaw = math.atan2(m[1][0], m[0][0])
    else:  # gimbal lock: put everything into roll
        roll = math.atan2(-m[1][2], m[1][1])
        yaw = 0.0
    return (roll, pitch, yaw)


MIRROR = ((1, 0, 0), (0, -1, 0), (0, 0, 1))


def mirror_point(p):
    return (p[0], -p[1], p[2])


def mirror_axis(a):
    return tuple(-x for x in mirror_point(a))


def mirror_rpy(rpy):
    m = matmul(MIRROR, matmul(rpy_to_matrix(*rpy), MIRROR))
    return tuple(0.0 if abs(v) < 1e-12 else v for v in matrix_to_rpy(m))


# ----------------------------------------------------------------------------------------------
# meshes: lists of triangles (each three points), written as binary STL


class Mesh:
    def __init__(self):
        self.tris = []

    def tri(self, a, b, c):
        self.tris.append((a, b, c))

    def quad(self, a, b, c, d):
        self.tri(a, b, c)
        self.tri(a, c, d)

    def extend(self, other):
        self.tris.extend(other.tris)
        return self

    def transformed(self, rot=None, offset=(0, 0, 0)):
        out = Mesh()
        for t in self.tris:
            pts = []
            for p in t:
                if rot is not None:
                    p = tuple(dot(rot[i], p) for i in range(3))
                pts.append(add(p, offset))
            out.tris.append(tuple(pts))
        return out

    def mirrored_y(self):
        out = Mesh()
        for a, b, c in self.tris:  # reflection flips the winding
            out.tris.append((mirror_point(a), mirror_point(c), mirror_point(b)))
        return out

    def write_stl(self, path):
        with open(path, "wb") as f:
            header = b"handover-studio Floka mesh (scripts/gen_floka.py)"
            f.write(header.ljust(80, b" "))
            f.write(struct.pack("<I", len(self.tris)))
            for a, b, c in self.tris:
                n = cross(sub(b, a), sub(c, a))
                ln = norm(n)
                n = scale(n, 1.0 / ln) if ln > 0 else (0.0, 0.0, 0.0)
                f.write(struct.pack("<12fH", *n, *a, *b, *c, 0))


def box(size, center=(0, 0, 0)):
    hx, hy, hz = (s / 2 for s in size)
    cx, cy, cz = center
    v = [(cx + sx * hx, cy + sy * hy, cz + sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    # index = 4*ix + 2*iy + iz
    m = Mesh()
    m.quad(v[0], v[1], v[3], v[2])  # -x
    m.quad(v[4], v[6], v[7], v[5])  # +x
    m.quad(v[0], v[4], v[5], v[1])  # -y
    m.quad(v[2], v[3], v[7], v[6])  # +y
    m.quad(v[0], v[2], v[6], v[4])  # -z
    m.quad(v[1], v[5], v[7], v[3])  # +z
    return m


def rounded_box(size, radius, center=(0, 0, 0), segments=4):
    """A box whose vertical edges are rounded (a rounded-rectangle prism along z)."""
    hx, hy, hz = (s / 2 for s in size)
    r = min(radius, hx, hy)
    outline = []
    corners = [(hx - r, hy - r, 0), (-hx + r, hy - r, 90), (-hx + r, -hy + r, 180), (hx - r, -hy + r, 270)]
    for cx, cy, start in corners:
        for i in range(segments + 1):
            a = (start + 90.0 * i / segments) * DEG
            outline.append((cx + r * math.cos(a), cy + r * math.sin(a)))
    return prism(outline, -hz, hz).transformed(offset=center)


def prism(outline, z0, z1):
    """A closed prism over a convex counter-clockwise outline in the x-y plane."""
    m = Mesh()
    n = len(outline)
    cb, ct = (0, 0, z0), (0, 0, z1)
    for i in range(n):
        x0, y0 = outline[i]
        x1, y1 = outline[(i + 1) % n]
        a, b = (x0, y0, z0), (x1, y1, z0)
        c, d = (x1, y1, z1), (x0, y0, z1)
        m.quad(a, b, c, d)
        m.tri(cb, b, a)
        m.tri(ct, d, c)
    return m


def frustum_between(p0, p1, r0, r1, segments=16, caps=True):
    """A tapered cylinder from p0 (radius r0) to p1 (radius r1)."""
    axis = unit(sub(p1, p0))
    helper = (1, 0, 0) if abs(axis[0]) < 0.9 else (0, 1, 0)
    u = unit(cross(axis, helper))
    w = cross(axis, u)
    ring = [(math.cos(2 * math.pi * i / segments), math.sin(2 * math.pi * i / segments)) for i in range(segments)]
    m = Mesh()
    for i in range(segments):
        c0, s0 = ring[i]
        c1, s1 = ring[(i + 1) % segments]
        a = add(p0, add(scale(u, r0 * c0), scale(w, r0 * s0)))
        b = add(p0, add(scale(u, r0 * c1), scale(w, r0 * s1)))
        c = add(p1, add(scale(u, r1 * c1), scale(w, r1 * s1)))
        d = add(p1, add(scale(u, r1 * c0), scale(w, r1 * s0)))
        m.quad(a, b, c, d)
        if caps:
            m.tri(p0, b, a)
            m.tri(p1, d, c)
    return m


def ellipsoid(radii, center=(0, 0, 0), rings=10, segments=16, z_min=-1.0, z_max=1.0):
    """An ellipsoid (optionally cut to z in [z_min, z_max] of the unit sphere, closed by flat caps)."""
    rx, ry, rz = radii
    lat0, lat1 = math.asin(z_min), math.asin(z_max)

    def point(lat, lon):
        return add(center, (rx * math.cos(lat) * math.cos(lon), ry * math.cos(lat) * math.sin(lon), rz * math.sin(lat)))

    m = Mesh()
    for i in range(rings):
        la, lb = lat0 + (lat1 - lat0) * i / rings, lat0 + (lat1 - lat0) * (i + 1) / rings
        for j in range(segments):
            oa, ob = 2 * math.pi * j / segments, 2 * math.pi * (j + 1) / segments
            a, b, c, d = point(la, oa), point(la, ob), point(lb, ob), point(lb, oa)
            if i == 0 and z_min <= -1.0:
                m.tri(a, c, d)
            elif i == rings - 1 and z_max >= 1.0:
                m.tri(a, b, c)
            else:
                m.quad(a, b, c, d)
    for lat, sign in ((lat0, -1), (lat1, 1)):
        if abs(math.sin(lat)) < 1.0:
            cc = add(center, (0, 0, rz * math.sin(lat)))
            for j in range(segments):
                a = point(lat, 2 * math.pi * j / segments)
                b = point(lat, 2 * math.pi * (j + 1) / segments)
                m.tri(cc, b, a) if sign < 0 else m.tri(cc, a, b)
    return m


def capsule_between(p0, p1, r0, r1, segments=16):
    m = frustum_between(p0, p1, r0, r1, segments, caps=False)
    m.extend(ellipsoid((r0, r0, r0), p0, rings=6, segments=segments))
    m.extend(ellipsoid((r1, r1, r1), p1, rings=6, segments=segments))
    return m


def octagon(radius):
    return [(radius * math.cos((22.5 + 45 * i) * DEG), radius * math.sin((22.5 + 45 * i) * DEG)) for i in range(8)]


# ----------------------------------------------------------------------------------------------
# the robot

SHOULDER = (0.0, -0.18465, 0.2337)
ELBOW_FROM_J1 = (0.0, -0.03175, -0.27857)
J3_FROM_J2 = (0.00502, 0.0, 0.0)
WRIST_FROM_J3 = (0.0, 0.0, -0.27747)
FT_FROM_HANDMOUNT = (0.0, 0.0, -0.055)
HANDOVER_FROM_HANDMOUNT = (-0.04, 0.02, -0.13)
HANDOVER_RPY = (-math.pi / 2, math.pi / 2, 0.0)

# right arm: name suffix, axis, origin from the previous joint, lower/upper [deg], speed [deg/s], effort
ARM_JOINTS = [
    ("j0", (0, -1, 0), SHOULDER, -80.0, 200.0, 30.0, 40.0),
    ("j1", (-1, 0, 0), (0, 0, 0), -24.0, 150.0, 30.0, 40.0),
    ("j2", (0, 0, -1), ELBOW_FROM_J1, -85.0, 85.0, 50.0, 20.0),
    ("j3", (0, -1, 0), J3_FROM_J2, -0.28, 132.8, 50.0, 20.0),
    ("j4", (0, 0, -1), WRIST_FROM_J3, -19.7, 190.7, 150.0, 4.0),
    ("j5", (0, -1, 0), (0, 0, 0), -58.83, 58.83, 40.0, 8.0),
    ("j6", (-1, 0, 0), (0, 0, 0), -60.0, 60.0, 40.0, 8.0),
]
ARM_LINKS = ["shoulder", "upper_arm", "elbow", "forearm", "wrist_roll", "wrist_pitch"]

# fingers of the right hand in the handmount frame: name, base point, lateral position
FINGERS = [("index", 0.045), ("middle", 0.020), ("ring", -0.005)]
FINGER_BASE = (0.002, 0.0, -0.150)
PROXIMAL, DISTAL, FINGER_R = 0.045, 0.035, 0.009
FINGER_COLLISION_R = 0.0065
THUMB_BASE = (-0.015, -0.032, -0.085)
HAND_CLOSE_MAX = 1.30  # rad of proximal flexion when fully closed

COLORS = {
    "base_grey": (0.30, 0.31, 0.34, 1.0),
    "metal": (0.62, 0.64, 0.68, 1.0),
    "shell_white": (0.90, 0.90, 0.88, 1.0),
    "joint_dark": (0.18, 0.19, 0.21, 1.0),
    "hand_grey": (0.45, 0.46, 0.50, 1.0),
    "ft_blue": (0.20, 0.40, 0.75, 1.0),
    "head_white": (0.95, 0.95, 0.93, 1.0),
    "eye_white": (0.98, 0.98, 0.98, 1.0),
    "iris_black": (0.05, 0.05, 0.07, 1.0),
    "lid_skin": (0.86, 0.72, 0.60, 1.0),
    "brow_dark": (0.15, 0.12, 0.10, 1.0),
    "camera_black": (0.08, 0.08, 0.09, 1.0),
}


def fmt(v):
    return " ".join("%.12g" % (0.0 if abs(x) < 1e-12 else x) for x in v)


class Urdf:
    def __init__(self, name):
        self.name = name
        self.parts = []
        self.meshes = {}

    def mesh(self, name, mesh):
        self.meshes[name] = mesh
        return "meshes/%s.stl" % name

    def link(self, name, visuals=(), collisions=(), mass=None, comment=None):
        s = []
        if comment:
            s.append("  <!-- %s -->" % comment)
        s.append('  <link name="%s">' % name)
        for geom, color, xyz, rpy in visuals:
            s.append("    <visual>")
            s.append('      <origin xyz="%s" rpy="%s"/>' % (fmt(xyz), fmt(rpy)))
            s.append("      <geometry>%s</geometry>" % geom)
            s.append('      <material name="%s"/>' % color)
            s.append("    </visual>")
        for geom, xyz, rpy in collisions:
            s.append("    <collision>")
            s.append('      <origin xyz="%s" rpy="%s"/>' % (fmt(xyz), fmt(rpy)))
            s.append("      <geometry>%s</geometry>" % geom)
            s.append("    </collision>")
        if mass:
            m, com = mass
            s.append("    <inertial>")
            s.append('      <origin xyz="%s" rpy="0 0 0"/>' % fmt(com))
            s.append('      <mass value="%.4g"/>' % m)
            i = 0.4 * m * 0.05 ** 2 + 1e-5
            s.append('      <inertia ixx="%.3g" ixy="0" ixz="0" iyy="%.3g" iyz="0" izz="%.3g"/>' % (i, i, i))
            s.append("    </inertial>")
        s.append("  </link>")
        self.parts.append("\n".join(s))

    def joint(self, name, jtype, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None, limits=None,
              mimic=None):
        s = ['  <joint name="%s" type="%s">' % (name, jtype)]
        s.append('    <parent link="%s"/>' % parent)
        s.append('    <child link="%s"/>' % child)
        s.append('    <origin xyz="%s" rpy="%s"/>' % (fmt(xyz), fmt(rpy)))
        if axis is not None:
            s.append('    <axis xyz="%s"/>' % fmt(axis))
        if limits is not None:
            lo, hi, vel, eff = limits
            s.append('    <limit lower="%.12g" upper="%.12g" velocity="%.12g" effort="%.6g"/>' % (lo, hi, vel, eff))
        if mimic is not None:
            s.append('    <mimic joint="%s" multiplier="%.6g" offset="0"/>' % mimic)
        s.append("  </joint>")
        self.parts.append("\n".join(s))

    def text(self):
        out = ['<?xml version="1.0"?>',
               "<!-- Floka: Meka M1 mobile manipulator with the Floka head. Generated by",
               "     scripts/gen_floka.py from the kinematic facts of HANDOVER.md section 4; do not edit",
               "     by hand, change the generator and run it again. Units SI, frames REP-103. -->",
               '<robot name="%s">' % self.name]
        for cname, rgba in COLORS.items():
            out.append('  <material name="%s"><color rgba="%s"/></material>' % (cname, fmt(rgba)))
        out.extend(self.parts)
        out.append("</robot>")
        return "\n".join(out) + "\n"


def mesh_geom(path):
    return '<mesh filename="%s"/>' % path


def box_geom(size):
    return '<box size="%s"/>' % fmt(size)


def cyl_geom(r, length):
    return '<cylinder radius="%.6g" length="%.6g"/>' % (r, length)


def sphere_geom(r):
    return '<sphere radius="%.6g"/>' % r


def segment_rpy(d):
    """rpy that turns a cylinder's z axis along direction d."""
    d = unit(d)
    pitch = math.atan2(math.hypot(d[0], d[1]), d[2])
    yaw = math.atan2(d[1], d[0])
    return (0.0, pitch, yaw)


def cylinder_along(p0, p1, r):
    """collision cylinder (geometry, origin, rpy) spanning p0..p1."""
    d = sub(p1, p0)
    return (cyl_geom(r, norm(d)), scale(add(p0, p1), 0.5), segment_rpy(d))


def build():
    u = Urdf("floka")

    # --- omni base on the floor, z-lift, torso -------------------------------------------------
    base = prism(octagon(0.33), 0.03, 0.40).extend(prism(octagon(0.30), 0.40, 0.43))
    for k in range(4):  # four omni wheels
        a = (45 + 90 * k) * DEG
        c = (0.24 * math.cos(a), 0.24 * math.sin(a), 0.06)
        tangent = (-math.sin(a), math.cos(a), 0)
        base.extend(frustum_between(add(c, scale(tangent, -0.025)), add(c, scale(tangent, 0.025)), 0.06, 0.06, 20))
    u.link("base_link", [(mesh_geom(u.mesh("base", base)), "base_grey", (0, 0, 0), (0, 0, 0))],
           [(cyl_geom(0.33, 0.40), (0, 0, 0.20), (0, 0, 0))],
           comment="omni base, centre on the floor")

    column = box((0.16, 0.20, 0.52), (0, 0, -0.24)).extend(box((0.30, 0.14, 0.05), (0.13, 0, -0.01)))
    u.joint("zlift_joint", "prismatic", "base_link", "zlift_link", (0.17513, 0, 0.43), axis=(0, 0, 1),
            limits=(0.0, 0.45, 0.05, 500.0))
    u.link("zlift_link", [(mesh_geom(u.mesh("zlift", column)), "metal", (0, 0, 0), (0, 0, 0))],
           [(box_geom((0.16, 0.20, 0.52)), (0, 0, -0.24), (0, 0, 0)),
            (box_geom((0.30, 0.14, 0.05)), (0.13, 0, -0.01), (0, 0, 0))], mass=(10.0, (0, 0, -0.2)),
           comment="prismatic z-lift column (default 0.3 m)")

    u.joint("torso_mount", "fixed", "zlift_link", "torso_base", (0.263, 0, 0.006))
    pelvis = frustum_between((0, 0, 0.0), (0, 0, 0.16), 0.11, 0.10, 24)
    u.link("torso_base", [(mesh_geom(u.mesh("torso_base", pelvis)), "joint_dark", (0, 0, 0), (0, 0, 0))],
           [(cyl_geom(0.11, 0.16), (0, 0, 0.08), (0, 0, 0))], mass=(8.0, (0, 0, 0.08)))

    u.joint("torso_j0", "revolute", "torso_base", "torso_yaw_link", (0, 0, 0.1658), axis=(0, 0, 1),
            limits=(-120 * DEG, 120 * DEG, 25 * DEG, 100.0))
    u.link("torso_yaw_link", mass=(1.0, (0, 0, 0)))
    u.joint("torso_j1", "revolute", "torso_yaw_link", "torso_pitch_link", (0, 0, 0), axis=(0, 1, 0),
            limits=(-11.79 * DEG, 53.29 * DEG, 10 * DEG, 150.0))
    waist = frustum_between((0, 0, -0.01), (0, 0, 0.14), 0.10, 0.11, 24)
    u.link("torso_pitch_link", [(mesh_geom(u.mesh("waist", waist)), "metal", (0, 0, 0), (0, 0, 0))],
           [(cyl_geom(0.10, 0.12), (0, 0, 0.07), (0, 0, 0))], mass=(6.0, (0, 0, 0.07)))
    u.joint("torso_j2", "revolute", "torso_pitch_link", "torso_upper", (0, 0, 0.1397), axis=(0, 1, 0),
            limits=(-11.79 * DEG, 53.29 * DEG, 10 * DEG, 150.0), mimic=("torso_j1", 1.0))

    chest = rounded_box((0.22, 0.25, 0.24), 0.05, (0.0, 0, 0.13))
    chest.extend(frustum_between((0, 0, 0.005), (0, 0, 0.02), 0.10, 0.11, 24))
    chest.extend(box((0.05, 0.10, 0.03), (0.125, 0, 0.2785)))  # hand camera housing
    chest.extend(box((0.04, 0.08, 0.025), (0.125, 0, 0.240)))  # face camera housing
    chest.extend(box((0.06, 0.05, 0.05), (0.0, 0, 0.27)))  # neck base
    u.link("torso_upper", [(mesh_geom(u.mesh("chest", chest)), "shell_white", (0, 0, 0), (0, 0, 0))],
           [(box_geom((0.22, 0.25, 0.24)), (0.0, 0, 0.13), (0, 0, 0)),
            (box_geom((0.06, 0.12, 0.06)), (0.125, 0, 0.26), (0, 0, 0))], mass=(12.0, (0, 0, 0.13)),
           comment="top of the torso: carries arms, head and the chest cameras (the reach-map frame)")

    # --- chest depth cameras -------------------------------------------------------------------
    optical = (-math.pi / 2, 0, -math.pi / 2)
    for cam, xyz, pitch in (("camera_hands", (0.15, 0, 0.2785), 18 * DEG),
                            ("camera_faces", (0.145, 0, 0.240), -10 * DEG)):
        u.joint(cam + "_joint", "fixed", "torso_upper", cam + "_link", xyz, (0, pitch, 0))
        u.link(cam + "_link", [(box_geom((0.02, 0.09, 0.02)), "camera_black", (0, 0, 0), (0, 0, 0))],
               comment="depth camera (x forward); hands: 1.32 m at 0.3 m lift, 18 deg down")
        u.joint(cam + "_optical_joint", "fixed", cam + "_link", cam + "_optical_frame", (0, 0, 0), optical)
        u.link(cam + "_optical_frame")

    # --- arms ----------------------------------------------------------------------------------
    for side in ("right", "left"):
        build_arm(u, side)

    # --- Floka head ----------------------------------------------------------------------------
    build_head(u)
    return u


def side_xyz(side, p):
    return p if side == "right" else mirror_point(p)


def side_axis(side, a):
    return a if side == "right" else mirror_axis(a)


def side_rpy(side, rpy):
    return rpy if side == "right" else mirror_rpy(rpy)


def side_mesh(u, side, name, mesh):
    """Right-side meshes are stored once per side (the left ones mirrored)."""
    m = mesh if side == "right" else mesh.mirrored_y()
    return u.mesh("%s_%s" % (side, name), m)


def build_arm(u, side):
    parent = "torso_upper"
    # link geometry of the right arm, in each link's own frame
    geom = {
        "shoulder": (ellipsoid((0.062, 0.062, 0.062), (0, -0.01, 0), 8, 18),
                     [(sphere_geom(0.062), (0, -0.01, 0), (0, 0, 0))], "joint_dark"),
        "upper_arm": (capsule_between((0, -0.01, -0.04), (0, -0.03175, -0.27857), 0.052, 0.046).extend(
                          ellipsoid((0.05, 0.05, 0.05), ELBOW_FROM_J1, 6, 16)),
                      [cylinder_along((0, -0.012, -0.06), (0, -0.03175, -0.27857), 0.05),
                       (sphere_geom(0.05), ELBOW_FROM_J1, (0, 0, 0))], "shell_white"),
        "forearm": (capsule_between((0, 0, -0.02), (0, 0, -0.25), 0.045, 0.036).extend(
                        frustum_between((0, 0, -0.25), (0, 0, -0.277), 0.034, 0.032, 16)),
                    [cylinder_along((0, 0, -0.06), (0, 0, -0.26), 0.043)], "shell_white"),
    }
    prev_xyz_parent = parent
    for idx, (jn, axis, origin, lo, hi, vel, eff) in enumerate(ARM_JOINTS):
        jname = "%s_arm_%s" % (side, jn)
        child = "%s_%s" % (side, ARM_LINKS[idx]) if idx < 6 else "handmount_%s" % side
        u.joint(jname, "revolute", prev_xyz_parent, child, side_xyz(side, origin), axis=side_axis(side, axis),
                limits=(lo * DEG, hi * DEG, vel * DEG, eff))
        if idx < 6:
            key = ARM_LINKS[idx]
            if key in geom:
                mesh, cols, color = geom[key]
                cols = [(g, side_xyz(side, o), side_rpy(side, r)) for g, o, r in cols]
                u.link(child, [(mesh_geom(side_mesh(u, side, key, mesh)), color, (0, 0, 0), (0, 0, 0))], cols,
                       mass=(2.0, (0, 0, -0.1)))
            else:  # zero-length links between coincident joints: no geometry of their own
                u.link(child, mass=(0.3, (0, 0, 0)))
        prev_xyz_parent = child
    build_hand(u, side)


def build_hand(u, side):
    hm = "handmount_%s" % side
    ft = ellipsoid((0.04, 0.04, 0.012), (0, 0, -0.055), 4, 20)
    ft.extend(frustum_between((0, 0, -0.01), (0, 0, -0.045), 0.032, 0.038, 20))
    palm = rounded_box((0.035, 0.09, 0.09), 0.012, (0.002, 0.020, -0.108))
    visuals = [(mesh_geom(side_mesh(u, side, "ft_sensor", ft)), "ft_blue", (0, 0, 0), (0, 0, 0)),
               (mesh_geom(side_mesh(u, side, "palm", palm)), "hand_grey", (0, 0, 0), (0, 0, 0))]
    cols = [(cyl_geom(0.04, 0.05), (0, 0, -0.04), (0, 0, 0)),
            (box_geom((0.035, 0.09, 0.09)), side_xyz(side, (0.002, 0.020, -0.108)), (0, 0, 0))]
    u.link(hm, visuals, cols, mass=(1.2, (0, 0, -0.09)),
           comment="%s hand: F/T sensor, palm and four underactuated fingers" % side)

    u.joint("ft_sensor_%s_joint" % side, "fixed", hm, "ft_sensor_%s" % side, side_xyz(side, FT_FROM_HANDMOUNT),
            side_rpy(side, (0, math.pi, 0)))
    u.link("ft_sensor_%s" % side, comment="6-axis force/torque sensor frame")
    u.joint("handover_frame_%s_joint" % side, "fixed", hm, "handover_frame_%s" % side,
            side_xyz(side, HANDOVER_FROM_HANDMOUNT), side_rpy(side, HANDOVER_RPY))
    u.link("handover_frame_%s" % side, comment="where a grasped object sits")

    master = "%s_hand_close" % side
    prox_mesh = capsule_between((0, 0, 0), (0, 0, -PROXIMAL), FINGER_R, FINGER_R * 0.95, 10)
    dist_mesh = capsule_between((0, 0, 0), (0, 0, -DISTAL), FINGER_R * 0.95, FINGER_R * 0.8, 10)
    # collision cylinders a little thinner than the fingers, so neighbours never touch when padded
    prox_col = cylinder_along((0, 0, -0.006), (0, 0, -PROXIMAL + 0.004), FINGER_COLLISION_R)
    dist_col = cylinder_along((0, 0, -0.006), (0, 0, -DISTAL), FINGER_COLLISION_R)
    prox_geom = mesh_geom(side_mesh(u, side, "phalanx_proximal", prox_mesh))
    dist_geom = mesh_geom(side_mesh(u, side, "phalanx_distal", dist_mesh))
    for fname, lateral in FINGERS + [("thumb", None)]:
        if fname == "thumb":
            base, rpy, axis, mult = THUMB_BASE, (0, 80 * DEG, 0), (0, -1, 0), 0.8
        else:
            base, rpy, axis, mult = (FINGER_BASE[0], lateral, FINGER_BASE[2]), (0, 0, 0), (0, 1, 0), 1.0
        prox, dist = "%s_%s_proximal" % (side, fname), "%s_%s_distal" % (side, fname)
        pj = master if fname == "index" else "%s_%s_j1" % (side, fname)
        lim = (0.0, HAND_CLOSE_MAX * mult, 0.55 * mult, 2.0)
        u.joint(pj, "revolute", hm, prox, side_xyz(side, base), side_rpy(side, rpy), side_axis(side, axis),
                (0.0, HAND_CLOSE_MAX, 0.55, 2.0) if fname == "index" else lim,
                None if fname == "index" else (master, mult))
        u.link(prox, [(prox_geom, "hand_grey", (0, 0, 0), (0, 0, 0))],
               [(prox_col[0], prox_col[1], prox_col[2])], mass=(0.03, (0, 0, -0.02)))
        u.joint("%s_%s_j2" % (side, fname), "revolute", prox, dist, (0, 0, -PROXIMAL), axis=side_axis(side, axis),
                limits=(0.0, HAND_CLOSE_MAX * mult * 0.9, 0.55, 2.0), mimic=(master, 0.9 * mult))
        u.link(dist, [(dist_geom, "hand_grey", (0, 0, 0), (0, 0, 0))],
               [(dist_col[0], dist_col[1], dist_col[2])], mass=(0.02, (0, 0, -0.015)))


def build_head(u):
    u.joint("neck_pan", "revolute", "torso_upper", "neck_link", (0, 0, 0.2757), axis=(0, 0, 1),
            limits=(-70 * DEG, 70 * DEG, 2.5, 5.0))
    neck = frustum_between((0, 0, 0), (0, 0, 0.07), 0.035, 0.03, 16)
    u.link("neck_link", [(mesh_geom(u.mesh("neck", neck)), "joint_dark", (0, 0, 0), (0, 0, 0))],
           mass=(0.5, (0, 0, 0.04)), comment="Floka head: neck pan, neck tilt, eyes, lids and brows")
    u.joint("neck_tilt", "revolute", "neck_link", "head_link", (0, 0, 0.075), axis=(0, 1, 0),
            limits=(-30 * DEG, 35 * DEG, 2.0, 5.0))
    skull = ellipsoid((0.105, 0.095, 0.115), (0.02, 0, 0.11), 12, 24)
    face = ellipsoid((0.03, 0.075, 0.06), (0.105, 0, 0.085), 6, 18)  # muzzle under the eyes
    mouth = box((0.01, 0.05, 0.008), (0.133, 0, 0.06))
    u.link("head_link", [(mesh_geom(u.mesh("head", skull.extend(face))), "head_white", (0, 0, 0), (0, 0, 0)),
                         (mesh_geom(u.mesh("mouth", mouth)), "iris_black", (0, 0, 0), (0, 0, 0))],
           [(sphere_geom(0.115), (0.02, 0, 0.11), (0, 0, 0))], mass=(1.5, (0.02, 0, 0.11)))
    eye_center_x, eye_z, eye_y = 0.095, 0.13, 0.038
    u.joint("eyes_tilt", "revolute", "head_link", "eyes_tilt_link", (eye_center_x, 0, eye_z), axis=(0, 1, 0),
            limits=(-40 * DEG, 40 * DEG, 8.0, 1.0))
    u.link("eyes_tilt_link")
    ball = ellipsoid((0.024, 0.024, 0.024), (0, 0, 0), 8, 16)
    iris = ellipsoid((0.006, 0.011, 0.011), (0.021, 0, 0), 4, 12)
    for side, sign in (("left", 1), ("right", -1)):
        u.joint("%s_eye_pan" % side, "revolute", "eyes_tilt_link", "%s_eye" % side, (0, sign * eye_y, 0),
                axis=(0, 0, 1), limits=(-45 * DEG, 45 * DEG, 8.0, 1.0))
        u.link("%s_eye" % side, [(mesh_geom(u.mesh("eyeball", ball)), "eye_white", (0, 0, 0), (0, 0, 0)),
                                  (mesh_geom(u.mesh("iris", iris)), "iris_black", (0, 0, 0), (0, 0, 0))])
        u.joint("%s_eye_camera_joint" % side, "fixed", "%s_eye" % side, "%s_eye_camera" % side, (0.024, 0, 0))
        u.link("%s_eye_camera" % side, comment="eye camera (x along the line of sight)")
    lid = ellipsoid((0.027, 0.027, 0.027), (0, 0, 0), 4, 16, z_min=0.25, z_max=1.0)
    u.joint("lids", "revolute", "head_link", "left_lid", (eye_center_x, eye_y, eye_z), axis=(0, 1, 0),
            limits=(-50 * DEG, 60 * DEG, 8.0, 1.0))
    u.link("left_lid", [(mesh_geom(u.mesh("lid", lid)), "lid_skin", (0, 0, 0), (0, 0, 0))])
    u.joint("right_lid_joint", "revolute", "head_link", "right_lid", (eye_center_x, -eye_y, eye_z), axis=(0, 1, 0),
            limits=(-50 * DEG, 60 * DEG, 8.0, 1.0), mimic=("lids", 1.0))
    u.link("right_lid", [(mesh_geom(u.mesh("lid", lid)), "lid_skin", (0, 0, 0), (0, 0, 0))])
    brow = box((0.008, 0.04, 0.008), (0, 0, 0))
    for side, sign in (("left", 1), ("right", -1)):
        u.joint("%s_brow" % side, "revolute", "head_link", "%s_brow_link" % side,
                (eye_center_x + 0.012, sign * eye_y, eye_z + 0.042), axis=(sign, 0, 0),
                limits=(-30 * DEG, 30 * DEG, 4.0, 1.0))
        u.link("%s_brow_link" % side, [(mesh_geom(u.mesh("brow", brow)), "brow_dark", (0, 0, 0), (0, 0, 0))])


def main():
    u = build()
    os.makedirs(MESH_DIR, exist_ok=True)
    for f in os.listdir(MESH_DIR):
        if f.endswith(".stl"):
            os.remove(os.path.join(MESH_DIR, f))
    for name, mesh in sorted(u.meshes.items()):
        mesh.write_stl(os.path.join(MESH_DIR, name + ".stl"))
    with open(os.path.join(OUT, "floka.urdf"), "w") as f:
        f.write(u.text())
    print("wrote %s with %d meshes" % (os.path.join(OUT, "floka.urdf"), len(u.meshes)))


if __name__ == "__main__":
    main()
