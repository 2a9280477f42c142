#!/usr/bin/env python3
"""Generate trotlab's robot models: models/{hyq,hyqreal}.urdf and .yaml.

Every number comes from the project's robot reference (published robot data, not
part of this repository) and appears exactly once, in the ROBOTS table below; models/README.md says which row each one comes
from and which choices were made. Run from anywhere:

    python3 models/gen_urdf.py            # (re)writes the four files, prints nothing
    python3 models/gen_urdf.py --report   # also prints the mass table and heights

    python3 models/gen_urdf.py --test-robots DIR   # the test robots, into DIR

Standard library only, deterministic output. The script asserts the frame and
sign conventions, the inertia triangle inequalities, the total masses, that the
nominal pose lies inside the joint limits and that its forward kinematics gives
the standing height stated in the robot reference.

Frames (RobCoGen convention, see README): trunk x forward, y left, z up. Every
moving link's z axis is its joint axis and its x axis points along the limb
(straight down at q = 0). HAA turns about -x_trunk on left legs and +x_trunk on
right legs; HFE and KFE turn about +y_trunk.
"""

import math
import os
import sys

LEGS = ("lf", "rf", "lh", "rh")
LEFT = {"lf": +1, "rf": -1, "lh": +1, "rh": -1}   # +1 left, -1 right
FRONT = {"lf": +1, "rf": +1, "lh": -1, "rh": -1}  # +1 front, -1 hind ("rf" in the robot reference)


def deg(d):
    return math.radians(d)


# ----------------------------------------------------------------------------
# Robot data (the robot reference). Inertia tuples are (ixx, iyy, izz, ixy, ixz, iyz) about
# the link CoM in the link frame; elements the reference does not list are 0.
# Functions of (left, front) give the per-leg sign factors.
# ----------------------------------------------------------------------------
ROBOTS = {
    "hyq": {
        "trunk": {"mass": 58.96, "com": (0.01, 0.0, 0.00358),
                  "inertia": (1.5725937, 8.5015928, 9.1954911, 0.028375, -0.203139, -0.004462)},
        "total_mass": 84.756,            # reference: 84.76 (model without sensors)
        "haa_xy": (0.3735, 0.207),       # HAA at (+-x, +-y, 0)
        "hfe_offset_left": (0.0, 0.0, -0.08),  # HAA->HFE in trunk frame at q = 0, left leg
        "upper_len": 0.35,
        "lower_len": 0.341,
        "foot_radius": 0.02175,
        "hip": lambda l, f: (2.93, (0.04263, 0.0, 0.16931 * l * f),   # s = +1 LF/RH, -1 RF/LH
                             (0.05071, 0.05486, 0.00571, 0.0, 0.0, 0.0)),
        "upperleg": lambda l, f: (2.638, (0.15074, -0.02625 * f, 0.0),
                                  (0.00368, 0.02719, 0.02811, -0.00302 * f, 0.0, 0.0)),
        "lowerleg": lambda l, f: (0.881, (0.1254, 0.0, 0.0),
                                  (0.00047, 0.01256, 0.01233, 0.0, 0.0, 0.0)),
        "limits_deg": lambda f: ((-70.0, 25.0), (-50.0, 70.0), (-140.0, -20.0)) if f > 0
                      else ((-70.0, 25.0), (-70.0, 50.0), (20.0, 140.0)),
        "effort": (150.0, 150.0, 150.0),  # placeholder value of the source model files
        "velocity": 12.0,
        "nominal": lambda f: (-0.2, 0.75, -1.5) if f > 0 else (-0.2, -0.75, 1.5),
        "knees_backward": lambda f: f > 0,  # front knees backward, hind knees forward
        "height": 0.60,
    },
    "hyqreal": {
        # Simulation-model trunk (59 kg); its mass is raised below so that the
        # robot weighs 130 kg (thesis), inertia scaled by the same ratio.
        "trunk": {"mass": 59.0, "com": (-0.015, -0.00186, -0.03465),
                  "inertia": (1.498728, 9.492381, 9.012359, -0.007369, -0.189135, 0.0)},
        "total_mass": 130.0,
        "haa_xy": (0.4435, 0.139),
        "hfe_offset_left": (0.0, 0.117, 0.0),  # 0.117 sideways outward
        "upper_len": 0.36,
        "lower_len": 0.38,
        "foot_radius": 0.032,
        # Left-leg values as given; right legs are the mirror image about the
        # trunk x-z plane, which in the (mirrored) hip/thigh frames flips z.
        "hip": lambda l, f: (4.973, (-0.010, -0.0106, 0.0036 * l),
                             (0.011231, 0.015768, 0.016863, 0.0, 0.0, 0.0)),
        "upperleg": lambda l, f: (5.878, (0.108, -0.0115, -0.0021 * l),
                                  (0.016432, 0.075737, 0.079267, 0.0, 0.0, 0.0)),
        "lowerleg": lambda l, f: (1.292, (0.149, -0.0038, -0.0006),   # as given, all legs
                                  (0.001088, 0.029215, 0.029772, 0.0, 0.0, 0.0)),
        "limits_deg": lambda f: ((-42.0, 23.0), (15.0, 125.0), (-158.7, -38.4)),
        "effort": (173.0, 208.0, 249.0),
        "velocity": 12.0,
        "nominal": lambda f: (0.0, 0.9, -1.8),
        "knees_backward": lambda f: True,
        "height": 0.50,
    },
}

HEIGHT_TOL = 0.03   # [m] FK height vs the robot reference
ROT_TOL = 1e-12

# ----------------------------------------------------------------------------
# Small linear algebra (3x3 lists)
# ----------------------------------------------------------------------------


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return tuple(sum(a[i][k] * v[k] for k in range(3)) for i in range(3))


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def frame(x_axis, z_axis):
    """Rotation whose columns are x, y = z cross x, z (all in the parent frame)."""
    y_axis = cross(z_axis, x_axis)
    return [[x_axis[i], y_axis[i], z_axis[i]] for i in range(3)]


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]


def rot_from_rpy(roll, pitch, yaw):
    """URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return matmul(rot_z(yaw), matmul(rot_y(pitch), rot_x(roll)))


def rpy_from_rot(r):
    cp = math.hypot(r[0][0], r[1][0])
    pitch = math.atan2(-r[2][0] + 0.0, cp)
    if cp > 1e-9:
        roll = math.atan2(r[2][1] + 0.0, r[2][2] + 0.0)
        yaw = math.atan2(r[1][0] + 0.0, r[0][0] + 0.0)
    else:  # pitch = +-90 deg: only roll -+ yaw is defined; take yaw = 0
        yaw = 0.0
        sign = 1.0 if r[2][0] < 0 else -1.0
        roll = math.atan2(sign * r[0][1] + 0.0, r[1][1] + 0.0)
    return roll, pitch, yaw


def close(a, b, tol):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


def rot_close(a, b, tol=ROT_TOL):
    return all(abs(a[i][j] - b[i][j]) <= tol for i in range(3) for j in range(3))


def inertia_matrix(i):
    ixx, iyy, izz, ixy, ixz, iyz = i
    return [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]


def sym_eigenvalues(a):
    """Eigenvalues of a symmetric 3x3 matrix (closed form), ascending."""
    p1 = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2
    if p1 == 0.0:
        return sorted(a[i][i] for i in range(3))
    q = (a[0][0] + a[1][1] + a[2][2]) / 3.0
    p = math.sqrt(((a[0][0] - q) ** 2 + (a[1][1] - q) ** 2 + (a[2][2] - q) ** 2 + 2 * p1) / 6.0)
    b = [[(a[i][j] - (q if i == j else 0.0)) / p for j in range(3)] for i in range(3)]
    det_b = (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
             - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
             + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]))
    phi = math.acos(max(-1.0, min(1.0, det_b / 2.0))) / 3.0
    e1 = q + 2 * p * math.cos(phi)
    e3 = q + 2 * p * math.cos(phi + 2 * math.pi / 3)
    return sorted((e1, 3 * q - e1 - e3, e3))


def check_inertia(i, what):
    e = sym_eigenvalues(inertia_matrix(i))
    assert e[0] > 0.0, f"{what}: inertia not positive definite {e}"
    assert e[0] + e[1] >= e[2] * (1 - 1e-12), f"{what}: triangle inequality violated {e}"


# ----------------------------------------------------------------------------
# Model construction
# ----------------------------------------------------------------------------
DOWN = (0.0, 0.0, -1.0)


def leg_frames(leg):
    """Orientations (in the trunk frame, q = 0) of the hip and upper/lower leg frames."""
    left = LEFT[leg]
    hip = frame(DOWN, (-1.0 * left, 0.0, 0.0))   # z_hip = -x (left) / +x (right)
    upper = frame(DOWN, (0.0, 1.0, 0.0))          # z = +y_trunk
    return hip, upper


def build(name):
    """Return the model as plain data: trunk inertial, joints and links per leg."""
    rb = ROBOTS[name]
    legs_mass = 0.0
    legs = {}
    for leg in LEGS:
        l, f = LEFT[leg], FRONT[leg]
        r_hip, r_upper = leg_frames(leg)
        haa_pos = (rb["haa_xy"][0] * f, rb["haa_xy"][1] * l, 0.0)
        off = rb["hfe_offset_left"]
        hfe_off_trunk = (off[0], off[1] * l, off[2])          # mirror y for right legs
        hfe_off_hip = matvec(transpose(r_hip), hfe_off_trunk)
        r_hip_upper = matmul(transpose(r_hip), r_upper)
        identity = rot_z(0.0)
        limits = [(deg(lo), deg(hi)) for lo, hi in rb["limits_deg"](f)]
        joints = [  # (joint, type, parent, child, xyz, R, limit index)
            ("haa", "revolute", "trunk", "hip", haa_pos, r_hip, 0),
            ("hfe", "revolute", "hip", "upperleg", hfe_off_hip, r_hip_upper, 1),
            ("kfe", "revolute", "upperleg", "lowerleg", (rb["upper_len"], 0.0, 0.0), identity, 2),
            ("foot", "fixed", "lowerleg", "foot", (rb["lower_len"], 0.0, 0.0), identity, None),
        ]
        links = {}
        for part in ("hip", "upperleg", "lowerleg"):
            mass, com, inertia = rb[part](l, f)
            check_inertia(inertia, f"{name} {leg}_{part}")
            links[part] = (mass, com, inertia)
            legs_mass += mass
        legs[leg] = {"joints": joints, "links": links, "limits": limits,
                     "nominal": rb["nominal"](f)}

    trunk = dict(rb["trunk"])
    if name == "hyqreal":  # trunk carries power units + battery: total = 130 kg
        new_mass = round(rb["total_mass"] - legs_mass, 9)
        ratio = new_mass / trunk["mass"]
        trunk["inertia"] = tuple(round(v * ratio, 9) for v in trunk["inertia"])
        trunk["mass"] = new_mass
    check_inertia(trunk["inertia"], f"{name} trunk")
    total = trunk["mass"] + legs_mass
    assert abs(total - rb["total_mass"]) < 1e-9, f"{name}: total mass {total}"
    return {"name": name, "trunk": trunk, "legs": legs, "legs_mass": legs_mass,
            "total": total, "data": rb}


def fk(leg_model, q):
    """Poses (R, p) in the trunk frame of each joint's child link, for angles q."""
    rot, pos = rot_z(0.0), (0.0, 0.0, 0.0)
    poses = {}
    for joint, jtype, _parent, child, xyz, r, idx in leg_model["joints"]:
        pos = add(pos, matvec(rot, xyz))
        rot = matmul(rot, r)
        if jtype == "revolute":
            rot = matmul(rot, rot_z(q[idx]))
        poses[child] = (rot, pos)
    return poses


def verify(model):
    rb = model["data"]
    name = model["name"]
    heights = {}
    for leg, lm in model["legs"].items():
        l = LEFT[leg]
        # rpy round trip of every joint rotation
        for joint, _t, _p, _c, _xyz, r, _i in lm["joints"]:
            assert rot_close(rot_from_rpy(*rpy_from_rot(r)), r), f"{name} {leg} {joint}: rpy"
        # frame conventions at q = 0: x along the limb, z = joint axis with the reference's signs
        poses = fk(lm, (0.0, 0.0, 0.0))
        expected_axis = {"hip": (-1.0 * l, 0.0, 0.0), "upperleg": (0.0, 1.0, 0.0),
                         "lowerleg": (0.0, 1.0, 0.0)}
        for child, axis in expected_axis.items():
            rot = poses[child][0]
            assert close([rot[i][2] for i in range(3)], axis, 1e-12), f"{name} {leg} {child} axis"
            assert close([rot[i][0] for i in range(3)], DOWN, 1e-12), f"{name} {leg} {child} x"
        off = rb["hfe_offset_left"]
        foot0 = add(lm["joints"][0][4], (off[0], off[1] * l,
                                         off[2] - rb["upper_len"] - rb["lower_len"]))
        assert close(poses["foot"][1], foot0, 1e-12), f"{name} {leg}: straight-leg FK"
        # nominal pose inside the limits
        for qi, (lo, hi) in zip(lm["nominal"], lm["limits"]):
            assert lo <= qi <= hi, f"{name} {leg}: nominal {qi} outside [{lo}, {hi}]"
        # nominal pose: height above flat ground and knee direction
        poses = fk(lm, lm["nominal"])
        hfe, knee, foot = poses["upperleg"][1], poses["lowerleg"][1], poses["foot"][1]
        heights[leg] = rb["foot_radius"] - foot[2]   # ground is one radius below the centre
        backward = knee[0] < 0.5 * (hfe[0] + foot[0])
        assert backward == rb["knees_backward"](FRONT[leg]), f"{name} {leg}: knee direction"
    h = heights["lf"]
    assert all(abs(v - h) < 1e-12 for v in heights.values()), f"{name}: uneven stance {heights}"
    assert abs(h - rb["height"]) <= HEIGHT_TOL, f"{name}: nominal height {h}"
    check_mirror_symmetry(model)
    return h


def check_mirror_symmetry(model):
    """Left/right legs must be mirror images about the trunk x-z plane (CoM, inertia)."""
    mirror = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]
    skip = {("hyqreal", "lowerleg")}  # shank CoM z = -0.0006 taken as given for all legs
    for left_leg, right_leg in (("lf", "rf"), ("lh", "rh")):
        pl = fk(model["legs"][left_leg], (0.0, 0.0, 0.0))
        pr = fk(model["legs"][right_leg], (0.0, 0.0, 0.0))
        for part in ("hip", "upperleg", "lowerleg"):
            if (model["name"], part) in skip:
                continue
            _m, com_l, in_l = model["legs"][left_leg]["links"][part]
            _m, com_r, in_r = model["legs"][right_leg]["links"][part]
            c_l = matvec(mirror, add(pl[part][1], matvec(pl[part][0], com_l)))
            c_r = add(pr[part][1], matvec(pr[part][0], com_r))
            assert close(c_l, c_r, 1e-12), f"{model['name']} {part}: CoM not mirrored"
            ml = matmul(mirror, pl[part][0])
            i_l = matmul(ml, matmul(inertia_matrix(in_l), transpose(ml)))
            i_r = matmul(pr[part][0], matmul(inertia_matrix(in_r), transpose(pr[part][0])))
            assert rot_close(i_l, i_r), f"{model['name']} {part}: inertia not mirrored"


# ----------------------------------------------------------------------------
# Output
# ----------------------------------------------------------------------------


def num(x):
    x = float(x) + 0.0   # no "-0.0"
    return "0" if x == 0.0 else repr(x)


def vec(v):
    return " ".join(num(x) for x in v)


def inertial_xml(mass, com, inertia, ind):
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    return [
        f"{ind}<inertial>",
        f'{ind}  <origin xyz="{vec(com)}" rpy="0 0 0"/>',
        f'{ind}  <mass value="{num(mass)}"/>',
        f'{ind}  <inertia ixx="{num(ixx)}" ixy="{num(ixy)}" ixz="{num(ixz)}" '
        f'iyy="{num(iyy)}" iyz="{num(iyz)}" izz="{num(izz)}"/>',
        f"{ind}</inertial>",
    ]


def urdf_text(model):
    rb, trunk = model["data"], model["trunk"]
    out = [
        '<?xml version="1.0"?>',
        "<!-- Generated by models/gen_urdf.py from the robot reference; do not edit by hand.",
        "     Regenerate with: python3 models/gen_urdf.py (sources and choices: models/README.md).",
        "     Frames: trunk x forward, y left, z up; each moving link z = joint axis,",
        "     x along the limb (down at q = 0). Masses kg, lengths m, angles rad. -->",
        f'<robot name="{model["name"]}">',
        '  <link name="trunk">',
        *inertial_xml(trunk["mass"], trunk["com"], trunk["inertia"], "    "),
        "  </link>",
    ]
    for leg in LEGS:
        lm = model["legs"][leg]
        out.append(f"  <!-- {leg.upper()} leg -->")
        for joint, jtype, parent, child, xyz, r, idx in lm["joints"]:
            pname = parent if parent == "trunk" else f"{leg}_{parent}"
            out += [
                f'  <joint name="{leg}_{joint}_joint" type="{jtype}">',
                f'    <parent link="{pname}"/>',
                f'    <child link="{leg}_{child}"/>',
                f'    <origin xyz="{vec(xyz)}" rpy="{vec(rpy_from_rot(r))}"/>',
            ]
            if jtype == "revolute":
                lo, hi = lm["limits"][idx]
                out += [
                    '    <axis xyz="0 0 1"/>',
                    f'    <limit lower="{num(lo)}" upper="{num(hi)}" '
                    f'effort="{num(rb["effort"][idx])}" velocity="{num(rb["velocity"])}"/>',
                ]
            out.append("  </joint>")
            out.append(f'  <link name="{leg}_{child}">')
            if child == "foot":  # no inertial: the lower-leg mass includes the foot
                out += [
                    "    <collision>",
                    '      <origin xyz="0 0 0" rpy="0 0 0"/>',
                    f'      <geometry><sphere radius="{num(rb["foot_radius"])}"/></geometry>',
                    "    </collision>",
                ]
            else:
                out += inertial_xml(*lm["links"][child], "    ")
            out.append("  </link>")
    out.append("</robot>")
    return "\n".join(out) + "\n"


def yaml_text(model):
    out = [
        f'# Nominal standing pose of {model["name"]} (source: the robot reference, "default pose").',
        "nominal_joint_angles:   # [rad] HAA, HFE, KFE per leg",
    ]
    for leg in LEGS:
        q = ", ".join(repr(float(v)) for v in model["legs"][leg]["nominal"])
        out.append(f"  {leg.upper()}: [{q}]")
    return "\n".join(out) + "\n"


def write(path, text):
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(text)


def report(model, height):
    t = model["trunk"]["mass"]
    per_leg = model["legs_mass"] / 4
    print(f'{model["name"]}: trunk {t:.3f} kg, per leg {per_leg:.3f} kg, legs {model["legs_mass"]:.3f} kg, '
          f'total {model["total"]:.3f} kg, legs/total {model["legs_mass"] / model["total"]:.3f}; '
          f"nominal trunk height {height:.4f} m (reference {model['data']['height']:.2f})")


# ----------------------------------------------------------------------------
# Test robots: three made-up quadrupeds written the way URDFs are published in the common
# model collections (ROS / vendor style: joint frames parallel to the trunk, axes along x and
# y, link CoMs below the joints), each with the quirks the loader must accept. Not robots of
# the robot reference; their numbers are chosen here, physically consistent (box and rod
# inertias), at 12, 30 and 50 kg.
# ----------------------------------------------------------------------------

PLACEHOLDER = (1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6)  # the usual KDL / sensor placeholder


def box_inertia(m, a, b, c):
    """(ixx, iyy, izz, 0, 0, 0) of a solid box a x b x c (x, y, z extents) [kg m^2]."""
    return (m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0,
            0.0, 0.0, 0.0)


def rod_inertia(m, length, radius):
    """A solid cylinder along z."""
    ixx = m * (3.0 * radius * radius + length * length) / 12.0
    return (ixx, ixx, 0.5 * m * radius * radius, 0.0, 0.0, 0.0)


TEST_ROBOTS = {
    # Unitree style: FL_hip_joint / FL_thigh_joint / FL_calf_joint, all knees backward (the
    # hind legs bend the other way from HyQ's), a dummy root link with a placeholder inertia
    # on a fixed joint, feet as separate FL_foot links with the sphere, a box on the calf,
    # transmission and gazebo tags.
    "quad12": {
        "names": {"legs": ("FL", "FR", "RL", "RR"), "joints": ("hip_joint", "thigh_joint", "calf_joint"),
                  "links": ("hip", "thigh", "calf")},
        "dummy_root": True, "trunk_link": "trunk",
        "trunk": (5.0, (0.0, 0.0, 0.0), (0.30, 0.16, 0.10)),
        "hip_xy": (0.19, 0.05), "thigh_y": 0.08, "upper": 0.20, "lower": 0.20,
        "link_mass": (0.6, 0.9, 0.2), "foot": ("separate", 0.02, 0.05),
        "limits": ((-0.80, 0.80), (-1.05, 4.19), (-2.70, -0.92)),
        "kfe_axis": (0.0, 1.0, 0.0), "effort": (30.0, 30.0, 30.0), "velocity": 20.0,
        "extra": "ros",
    },
    # Feet as mesh collisions only (no sphere); the sidecar names the foot links and radius.
    "quad30": {
        "names": {"legs": ("LF", "RF", "LH", "RH"), "joints": ("HAA", "HFE", "KFE"),
                  "links": ("HIP", "THIGH", "SHANK")},
        "dummy_root": False, "trunk_link": "base",
        "trunk": (18.0, (0.0, 0.0, 0.0), (0.60, 0.26, 0.16)),
        "hip_xy": (0.30, 0.10), "thigh_y": 0.09, "upper": 0.28, "lower": 0.30,
        "link_mass": (1.0, 1.4, 0.6), "foot": ("mesh", 0.03, 0.0),
        # front knees backward, hind knees forward (KFE ranges of opposite sign)
        "limits_front": ((-0.7, 0.5), (-1.5, 1.5), (-2.6, -0.3)),
        "limits_hind": ((-0.7, 0.5), (-1.5, 1.5), (0.3, 2.6)),
        "kfe_axis": (0.0, 1.0, 0.0), "effort": (80.0, 80.0, 80.0), "velocity": 15.0,
        "sidecar": "foot_link_suffix: _FOOT\nfoot_radius: 0.03\n",
    },
    # A sensor link and a camera link with placeholder inertias on the trunk, knee axes along
    # -y (the other sign convention), feet as spheres on the lower legs.
    "quad50": {
        "names": {"legs": ("FL", "FR", "HL", "HR"), "joints": ("HAA", "HFE", "KFE"),
                  "links": ("hip", "upper_leg", "lower_leg")},
        "dummy_root": False, "trunk_link": "body",
        "trunk": (34.0, (0.0, 0.0, 0.0), (0.70, 0.30, 0.18)),
        "hip_xy": (0.35, 0.12), "thigh_y": 0.10, "upper": 0.32, "lower": 0.33,
        "link_mass": (1.5, 1.8, 0.7), "foot": ("sphere", 0.025, 0.0),
        "limits": ((-0.7, 0.7), (-1.2, 2.5), (0.6, 2.6)),
        "kfe_axis": (0.0, -1.0, 0.0), "effort": (120.0, 120.0, 120.0), "velocity": 12.0,
        "sensors": ("imu_link", "camera_link"),
    },
}


def collision_xml(geometry, z=0.0):
    """A collision element at (0, 0, z) of the link frame."""
    return ["    <collision>", f'      <origin xyz="0 0 {num(z)}" rpy="0 0 0"/>',
            f"      <geometry>{geometry}</geometry>", "    </collision>"]


def test_robot_urdf(name, rb):
    legs, jn, ln = rb["names"]["legs"], rb["names"]["joints"], rb["names"]["links"]
    trunk = rb["trunk_link"]
    m_t, com_t, dims = rb["trunk"]
    out = ['<?xml version="1.0"?>',
           "<!-- A test robot generated by models/gen_urdf.py --test-robots (made-up numbers). -->",
           f'<robot name="{name}">']

    def link(lname, mass, com, inertia, extra=()):
        out.append(f'  <link name="{lname}">')
        if mass is not None:
            out.extend(inertial_xml(mass, com, inertia, "    "))
        out.extend(extra)
        out.append("  </link>")

    def joint(jname, jtype, parent, child, xyz, axis=None, limit=None):
        out.append(f'  <joint name="{jname}" type="{jtype}">')
        out.append(f'    <origin xyz="{vec(xyz)}" rpy="0 0 0"/>')
        out.append(f'    <parent link="{parent}"/>')
        out.append(f'    <child link="{child}"/>')
        if axis:
            out.append(f'    <axis xyz="{vec(axis)}"/>')
        if limit:
            lo, hi, effort = limit
            out.append(f'    <limit lower="{num(lo)}" upper="{num(hi)}" effort="{num(effort)}" '
                       f'velocity="{num(rb["velocity"])}"/>')
        out.append("  </joint>")

    if rb["dummy_root"]:
        link("base", 1e-6, (0, 0, 0), PLACEHOLDER)
        joint("floating_base", "fixed", "base", trunk, (0, 0, 0))
    link(trunk, m_t, com_t, box_inertia(m_t, *dims), collision_xml(f'<box size="{vec(dims)}"/>'))
    for sensor in rb.get("sensors", ()):
        link(sensor, 1e-6, (0, 0, 0), PLACEHOLDER)
        joint(f"{sensor}_joint", "fixed", trunk, sensor, (0.25, 0.0, 0.05))
    m_hip, m_up, m_low = rb["link_mass"]
    kind, radius, m_foot = rb["foot"]
    for leg in legs:
        front = leg in ("FL", "FR", "LF", "RF")
        left = leg in ("FL", "RL", "LF", "LH", "HL")
        fx, fy = (1 if front else -1), (1 if left else -1)
        limits = rb.get("limits") or (rb["limits_front"] if front else rb["limits_hind"])
        hip, up, low = (f"{leg}_{n}" for n in ln)
        j_haa, j_hfe, j_kfe = (f"{leg}_{n}" for n in jn)
        joint(j_haa, "revolute", trunk, hip, (fx * rb["hip_xy"][0], fy * rb["hip_xy"][1], 0.0),
              (1, 0, 0), (*limits[0], rb["effort"][0]))
        link(hip, m_hip, (0.0, fy * 0.5 * rb["thigh_y"], 0.0), box_inertia(m_hip, 0.08, 0.08, 0.08))
        joint(j_hfe, "revolute", hip, up, (0.0, fy * rb["thigh_y"], 0.0), (0, 1, 0),
              (*limits[1], rb["effort"][1]))
        link(up, m_up, (0.0, 0.0, -0.5 * rb["upper"]), rod_inertia(m_up, rb["upper"], 0.025))
        joint(j_kfe, "revolute", up, low, (0.0, 0.0, -rb["upper"]), rb["kfe_axis"],
              (*limits[2], rb["effort"][2]))
        extra = []
        sphere = f'<sphere radius="{num(radius)}"/>'
        if kind == "sphere":
            extra = collision_xml(sphere, -rb["lower"])
        elif kind == "separate":  # a box along the calf, the foot sphere on its own link
            extra = collision_xml(f'<box size="0.016 0.016 {num(rb["lower"])}"/>', -0.5 * rb["lower"])
        link(low, m_low, (0.0, 0.0, -0.5 * rb["lower"]), rod_inertia(m_low, rb["lower"], 0.015), extra)
        if kind == "separate":
            joint(f"{leg}_foot_fixed", "fixed", low, f"{leg}_foot", (0.0, 0.0, -rb["lower"]))
            link(f"{leg}_foot", m_foot, (0, 0, 0), box_inertia(m_foot, 0.04, 0.04, 0.04),
                 collision_xml(sphere))
        elif kind == "mesh":
            joint(f"{leg}_SHANK_TO_FOOT", "fixed", low, f"{leg}_FOOT", (0.0, 0.0, -rb["lower"]))
            link(f"{leg}_FOOT", None, None, None,
                 collision_xml(f'<mesh filename="package://{name}/meshes/foot.dae"/>'))
        if rb.get("extra") == "ros":
            for j in (j_haa, j_hfe, j_kfe):
                out += [f'  <transmission name="{j}_tran">',
                        "    <type>transmission_interface/SimpleTransmission</type>",
                        f'    <joint name="{j}"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>',
                        f'    <actuator name="{j}_motor"><mechanicalReduction>1</mechanicalReduction></actuator>',
                        "  </transmission>"]
            out += [f'  <gazebo reference="{leg}_foot"><mu1>0.6</mu1><mu2>0.6</mu2></gazebo>']
    out.append("</robot>")
    return "\n".join(out) + "\n"


def write_test_robots(folder):
    os.makedirs(folder, exist_ok=True)
    for name, rb in TEST_ROBOTS.items():
        write(os.path.join(folder, f"{name}.urdf"), test_robot_urdf(name, rb))
        if "sidecar" in rb:
            write(os.path.join(folder, f"{name}.yaml"), rb["sidecar"])


def main():
    if "--test-robots" in sys.argv[1:]:
        i = sys.argv.index("--test-robots")
        if i + 1 >= len(sys.argv):
            sys.exit("gen_urdf.py: --test-robots needs a folder")
        write_test_robots(sys.argv[i + 1])
        return
    here = os.path.dirname(os.path.abspath(__file__))
    for name in ROBOTS:
        model = build(name)
        height = verify(model)
        write(os.path.join(here, f"{name}.urdf"), urdf_text(model))
        write(os.path.join(here, f"{name}.yaml"), yaml_text(model))
        if "--report" in sys.argv[1:]:
            report(model, height)


if __name__ == "__main__":
    main()
