#!/usr/bin/env python3
"""Emits scenarios/robots/iiwa_barrett.urdf (the iiwa-Barrett robot of the
second scenario; its numbers and their sources: docs/robot.md, "The
iiwa-Barrett robot"), so that the three fingers are identical and every
inertial is its collision primitive's.

    python3 tools/gen_iiwa_barrett_urdf.py

Then re-run `cargo xtask grasp --scenario scenarios/iiwa_barrett_bottle.toml
--design scenarios/grasps/iiwa_barrett_bottle.toml` and `palpate check
scenarios/iiwa_barrett_bottle.toml`.
"""
import math
import os
PI = math.pi
out = []
def w(s): out.append(s)
def f(x): return ("%.9f" % x).rstrip('0').rstrip('.') if abs(x) > 1e-12 else "0"
def e(x): return "%.4e" % x

def box_inertia(m, sx, sy, sz):
    return (m*(sy*sy+sz*sz)/12, m*(sx*sx+sz*sz)/12, m*(sx*sx+sy*sy)/12)
def cyl_inertia_z(m, r, h):
    a = m*(3*r*r+h*h)/12
    return (a, a, m*r*r/2)
def cyl_inertia_x(m, r, h):
    a = m*(3*r*r+h*h)/12
    return (m*r*r/2, a, a)

def link(name, mass=None, com=(0,0,0), inertia=None, collisions=(), comment=None):
    if comment: w("  <!-- %s -->" % comment)
    w('  <link name="%s">' % name)
    if mass is not None:
        w('    <inertial>')
        w('      <origin xyz="%s %s %s" rpy="0 0 0"/>' % tuple(f(c) for c in com))
        w('      <mass value="%s"/>' % f(mass))
        ix, iy, iz = inertia
        w('      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>' % (e(ix), e(iy), e(iz)))
        w('    </inertial>')
    for (xyz, rpy, geom) in collisions:
        w('    <collision>')
        w('      <origin xyz="%s %s %s" rpy="%s %s %s"/>' % tuple(f(c) for c in xyz + rpy))
        w('      <geometry>%s</geometry>' % geom)
        w('    </collision>')
    w('  </link>')

def joint(name, kind, parent, child, xyz, rpy=(0,0,0), axis=None, lim=None, comment=None):
    if comment: w("  <!-- %s -->" % comment)
    w('  <joint name="%s" type="%s">' % (name, kind))
    w('    <parent link="%s"/>' % parent)
    w('    <child link="%s"/>' % child)
    w('    <origin xyz="%s %s %s" rpy="%s %s %s"/>' % tuple(f(c) for c in tuple(xyz) + tuple(rpy)))
    if axis is not None:
        w('    <axis xyz="%s %s %s"/>' % tuple(f(c) for c in axis))
    if lim is not None:
        lo, hi, eff, vel = lim
        w('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>' % (f(lo), f(hi), f(eff), f(vel)))
    w('  </joint>')

def cyl(r, h): return '<cylinder radius="%s" length="%s"/>' % (f(r), f(h))
def bx(a, b, c): return '<box size="%s %s %s"/>' % (f(a), f(b), f(c))
def sph(r): return '<sphere radius="%s"/>' % f(r)

d = math.radians
# Pedestal height (m).
PED = 0.6
w('<?xml version="1.0"?>')
w('<!-- A KUKA LBR iiwa 7 R800-like 7-DoF arm on a fixed pedestal with a Barrett BH8-282-like three-fingered hand, for palpate.')
w('     Arm: KUKA\'s published iiwa 7 R800 data (joint-axis offsets 0.34 / 0.40 / 0.40 / 0.126 m, limits +-170/120/170/120/170/120/175 deg,')
w('     torques 176/176/110/110/110/40/40 Nm, speeds 98/98/100/130/140/180/180 deg/s, ~22 kg). Hand: Barrett\'s published BH8 kinematics')
w('     (knuckles 50 mm from the palm centre, proximal link 70 mm, distal ~58 mm, flexion 0-140 deg, distal 0-48 deg), its spread fixed at 60 deg:')
w('     the three fingers 120 deg apart, each closing towards the palm axis.')
w('     Layout, the choices made here and the sources: docs/robot.md, "The iiwa-Barrett robot". World = base_link (z up, x forward towards the table).')
w('     Collision geometry is primitives only; every moving link has an inertial (of its collision primitive, uniform density). -->')
w('<robot name="iiwa_barrett">')

# Pedestal (fixed): 0.4 x 0.4 x 0.75 m box on the floor.
link("base_link", 60.0, (0,0,PED/2), box_inertia(60.0, 0.4, 0.4, PED),
     [((0,0,PED/2),(0,0,0), bx(0.4,0.4,PED))],
     comment="Pedestal: 0.4 x 0.4 m, %s m high, standing on the floor (z = 0)." % f(PED))
joint("iiwa_mount_joint", "fixed", "base_link", "iiwa_link_0", (0,0,PED))
link("iiwa_link_0", 4.0, (0,0,0.075), cyl_inertia_z(4.0, 0.08, 0.15),
     [((0,0,0.075),(0,0,0), cyl(0.08, 0.15))],
     comment="The arm's base (fixed to the pedestal top): joint 1's axis is vertical, joint 2's 0.34 m above the mounting flange.")
# (joint name, origin z in parent, axis, limit deg, effort, vel deg/s, link: mass, radius, length)
arm = [
    (0.15, (0,0,1), 170, 176, 98, 4.0, 0.065, 0.19),
    (0.19, (0,1,0), 120, 176, 98, 4.0, 0.065, 0.21),
    (0.21, (0,0,1), 170, 110, 100, 3.0, 0.06, 0.19),
    (0.19, (0,-1,0), 120, 110, 130, 2.7, 0.06, 0.21),
    (0.21, (0,0,1), 170, 110, 140, 1.7, 0.055, 0.19),
    (0.19, (0,1,0), 120, 40, 180, 1.8, 0.05, 0.081),
    (0.081, (0,0,1), 175, 40, 180, 0.3, 0.04, 0.045),
]
for i, (z, axis, lim, eff, vel, m, r, h) in enumerate(arm, start=1):
    joint("iiwa_joint_%d" % i, "revolute", "iiwa_link_%d" % (i-1), "iiwa_link_%d" % i, (0,0,z),
          axis=axis, lim=(-d(lim), d(lim), eff, d(vel)))
    link("iiwa_link_%d" % i, m, (0,0,h/2), cyl_inertia_z(m, r, h), [((0,0,h/2),(0,0,0), cyl(r, h))])

# Hand: palm surface 0.08 m beyond the flange, palm normal along the flange axis.
joint("palm_joint", "fixed", "iiwa_link_7", "palm", (0,0,0.125),
      comment="The hand on the flange: the palm normal is the flange axis (the Barrett hand approaches along the wrist axis).")
link("palm", 0.8, (0,0,-0.04), cyl_inertia_z(0.8, 0.05, 0.08), [((0,0,-0.04),(0,0,0), cyl(0.05, 0.08))],
     comment="Palm frame: origin at the centre of the inner palm surface, x from the thumb towards the two fingers, z = palm normal (out of the palm).")
K = 0.05
fingers = [
    ("thumb", (-K, 0.0), PI, "thumb (Barrett's F3, fixed opposite the other two): proximal and distal flexion."),
    ("finger_1", (K*math.cos(PI/3), K*math.sin(PI/3)), PI/3, "finger 1 (Barrett's F1, spread fixed at 60 deg: the three fingers 120 deg apart, each closing towards the palm axis)."),
    ("finger_2", (K*math.cos(PI/3), -K*math.sin(PI/3)), -PI/3, "finger 2 (Barrett's F2, spread fixed at 60 deg)."),
]
for name, (x, y), yaw, comment in fingers:
    joint("%s_joint_1" % name, "revolute", "palm", "%s_link_1" % name, (x, y, 0.012), (0,0,yaw),
          axis=(0,-1,0), lim=(0.0, d(140), 2.0, 2.4), comment=comment)
    m1, m2 = 0.08, 0.05
    link("%s_link_1" % name, m1, (0.035,0,0), box_inertia(m1, 0.062, 0.024, 0.02),
         [((0.035,0,0),(0,0,0), bx(0.062, 0.024, 0.02))])
    joint("%s_joint_2" % name, "revolute", "%s_link_1" % name, "%s_link_2" % name, (0.07,0,0),
          axis=(0,-1,0), lim=(0.0, d(48), 0.9, 2.4))
    link("%s_link_2" % name, m2, (0.026,0,0), cyl_inertia_x(m2, 0.011, 0.044),
         [((0.026,0,0),(0,PI/2,0), cyl(0.011, 0.044)), ((0.048,0,0),(0,0,0), sph(0.011))])
    joint("%s_tip_joint" % name, "fixed", "%s_link_2" % name, "%s_tip" % name, (0.045,0,0.011))
    link("%s_tip" % name, comment="%s fingertip frame: on the pad, +z = outward pad normal." % name)
w('</robot>')
open(os.environ.get("OUT", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios", "robots", "iiwa_barrett.urdf")), "w").write("\n".join(out) + "\n")
