#!/usr/bin/env python3
"""Generates the shipped worlds under worlds/ and checks their geometry numerically.

    python3 scripts/gen_worlds.py            # write worlds/, then run all checks
    python3 scripts/gen_worlds.py --no-check # write only
    python3 scripts/gen_worlds.py --check-only

Standard library only; the output is deterministic (same bytes on every run), so the committed
files in worlds/ can be regenerated and diffed.

Conventions (docs/world-format.md): Z-up, metres, radians; the URDF root link is `world`.
Furniture is built in a *cabinet frame*: x across the front (left to right seen from the
front), y into the cabinet (y = 0 is the front plane, the front faces -y), z up from the floor.

Closed containers must hide their ROIs exactly, not just from most camera positions. Doors are
therefore *inset* (front flush with the carcass, 2 mm gaps all round) with a ring of stop strips
right behind the gaps (2 mm behind the door): a straight ray would have to run along the thin
edge gap and then turn into the thin slot between door and stop, which a straight line cannot do
(a labyrinth). Drawers get the same effect from their box (the ROI lies on the box bottom, well
below the front's top edge). The sliding doors run in front of the carcass between a jamb and
top/bottom tracks; at their trailing end a cleat on the door's back closes the slot.

Checks (run by default): closed articulated parts keep >= 1.8 mm from everything else; each
object opens fully (others closed) without touching anything; doors swing outwards; blocking
pairs are listed (and the required ones exist); ROIs inside containers are hidden from every
feasible camera position while closed (and from rays through every gap), and visible once
opened; the robot's initial pose is collision free.
"""
import argparse
import math
import os
import struct
import sys
import zlib

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WORLDS = os.path.join(REPO, "worlds")

T = 0.018      # panel thickness
TB = 0.008     # back panel thickness
GAP = 0.002    # gap around doors and drawer fronts
TS = 0.018     # stop strip thickness (y)
WS = 0.02      # stop strip width at the sides and top (door overlap = WS - GAP)
WSB = 0.01     # stop strip height at the bottom (kept low: it shadows the bottom ROI)
ROI_LIFT = 0.003   # ROI quads float this far above the surface they lie on
ROI_MARGIN = 0.005  # ROI quads keep this far from walls
DENSITY = 650.0    # kg/m^3 (particle board) for static furniture

COLORS = {
    "carcass": (0.80, 0.70, 0.55, 1.0),
    "front": (0.92, 0.92, 0.88, 1.0),
    "handle": (0.25, 0.25, 0.28, 1.0),
    "appliance": (0.95, 0.95, 0.96, 1.0),
    "steel": (0.70, 0.72, 0.75, 1.0),
    "glass": (0.75, 0.85, 0.92, 1.0),
    "rack": (0.55, 0.57, 0.62, 1.0),
    "counter": (0.35, 0.33, 0.31, 1.0),
    "floor": (0.60, 0.56, 0.50, 1.0),
    "wall": (0.90, 0.90, 0.87, 1.0),
    "table": (0.55, 0.40, 0.25, 1.0),
    "chair": (0.30, 0.26, 0.22, 1.0),
    "dark": (0.15, 0.15, 0.17, 1.0),
}


# ------------------------------------------------------------------------------------------
# Small linear algebra (3-vectors as tuples, 3x3 matrices as tuples of rows)
# ------------------------------------------------------------------------------------------
def vadd(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def vsub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def vmul(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a):
    return math.sqrt(dot(a, a))


def mmul(A, B):
    return tuple(tuple(sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3))
                 for i in range(3))


def mvec(A, v):
    return tuple(A[i][0] * v[0] + A[i][1] * v[1] + A[i][2] * v[2] for i in range(3))


def mtrans(A):
    return tuple(tuple(A[j][i] for j in range(3)) for i in range(3))


I3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def rot_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), \
        math.sin(y)
    return ((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
            (-sp, cp * sr, cp * cr))


def rot_axis(axis, a):
    x, y, z = axis
    c, s, C = math.cos(a), math.sin(a), 1 - math.cos(a)
    return ((c + x * x * C, x * y * C - z * s, x * z * C + y * s),
            (y * x * C + z * s, c + y * y * C, y * z * C - x * s),
            (z * x * C - y * s, z * y * C + x * s, c + z * z * C))


class Tf:
    """Rigid transform p -> R p + t."""

    def __init__(self, R=I3, t=(0.0, 0.0, 0.0)):
        self.R, self.t = R, t

    def __mul__(self, o):
        return Tf(mmul(self.R, o.R), vadd(mvec(self.R, o.t), self.t))

    def apply(self, p):
        return vadd(mvec(self.R, p), self.t)


def fmt(v):
    s = "%.6f" % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "", "-") else s


def fv(vs):
    return " ".join(fmt(v) for v in vs)


def yf(v):
    """A YAML double: always with a decimal point, so no loader reads it as an integer."""
    s = fmt(v)
    return s if ("." in s or "e" in s) else s + ".0"


def yv(vs):
    return "[" + ", ".join(yf(v) for v in vs) + "]"


# ------------------------------------------------------------------------------------------
# Model
# ------------------------------------------------------------------------------------------
class Shape:
    def __init__(self, name, kind, center, size, material, role, rpy=(0.0, 0.0, 0.0)):
        self.name, self.kind, self.center, self.size = name, kind, center, size
        self.material, self.role, self.rpy = material, role, rpy
        # size: box (sx, sy, sz); cylinder (2r, 2r, length) along the local z axis

    def volume(self):
        if self.kind == "box":
            return self.size[0] * self.size[1] * self.size[2]
        r = self.size[0] / 2
        return math.pi * r * r * self.size[2]


class Link:
    def __init__(self, name, mass=None):
        self.name, self.mass, self.shapes, self.joint = name, mass, [], None


class Joint:
    def __init__(self, name, jtype, parent, child, xyz, rpy, axis=(1.0, 0.0, 0.0), lower=0.0,
                 upper=0.0, effort=0.0, velocity=0.0, damping=0.0, friction=0.0):
        self.name, self.type, self.parent, self.child = name, jtype, parent, child
        self.xyz, self.rpy, self.axis = xyz, rpy, axis
        self.lower, self.upper, self.effort, self.velocity = lower, upper, effort, velocity
        self.damping, self.friction = damping, friction

    def origin(self):
        return Tf(rot_rpy(*self.rpy), self.xyz)

    def motion(self, q):
        if self.type in ("revolute", "continuous"):
            return Tf(rot_axis(self.axis, q))
        if self.type == "prismatic":
            return Tf(I3, vmul(self.axis, q))
        return Tf()


class Obj:
    """An articulated object (one YAML `articulations` entry)."""

    def __init__(self, name, joint, kind, cost, handle, container, fronts, front_normal):
        self.name, self.joint, self.kind, self.cost = name, joint, kind, cost
        self.handle, self.container, self.fronts = handle, container, fronts
        self.front_normal = front_normal  # outward normal of the closed front, cabinet frame


class Roi:
    def __init__(self, name, link, center, size, reveal, where):
        self.name, self.link, self.center, self.size = name, link, center, size
        self.reveal = reveal  # objects that must open to see it ([] = plain view)
        self.where = where    # text for the README


class Model:
    def __init__(self, name):
        self.name = name
        self.links, self.by_name, self.joints = [], {}, []
        self.objects, self.rois, self.anchors = [], [], []
        self.required_blocks = []  # (object a, object b) pairs that must be able to block
        self.add_root("world")

    def add_root(self, name):
        link = Link(name)
        self.links.append(link)
        self.by_name[name] = link

    def add_link(self, name, parent, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0), jtype="fixed",
                 jname=None, mass=None, **jkw):
        assert name not in self.by_name, name
        link = Link(name, mass)
        self.links.append(link)
        self.by_name[name] = link
        j = Joint(jname or (name + "_joint"), jtype, parent, name, xyz, rpy, **jkw)
        self.joints.append(j)
        link.joint = j
        return link

    def box(self, link, name, lo, hi, material, role="obstacle"):
        size = tuple(hi[i] - lo[i] for i in range(3))
        assert min(size) > 0, (link, name, size)
        center = tuple((hi[i] + lo[i]) / 2 for i in range(3))
        names = {s.name for s in self.by_name[link].shapes}
        assert name not in names, (link, name)
        self.by_name[link].shapes.append(Shape(name, "box", center, size, material, role))

    def cyl(self, link, name, center, radius, length, material, rpy=(0.0, 0.0, 0.0)):
        self.by_name[link].shapes.append(
            Shape(name, "cylinder", center, (2 * radius, 2 * radius, length), material, "obstacle",
                  rpy))

    def joint(self, name):
        return next(j for j in self.joints if j.name == name)

    def obj(self, name):
        return next(o for o in self.objects if o.name == name)


# ------------------------------------------------------------------------------------------
# Furniture builders (cabinet frame: front plane y = 0, front faces -y)
# ------------------------------------------------------------------------------------------
def front_normal_world(yaw):
    return (math.sin(yaw), -math.cos(yaw), 0.0)


def add_stops(m, link, pre, xl, xr, zb, zt, Td, mullion=False, mat="carcass"):
    y0, y1 = Td + GAP, Td + GAP + TS
    m.box(link, pre + "stop_l", (xl, y0, zb), (xl + WS, y1, zt), mat)
    m.box(link, pre + "stop_r", (xr - WS, y0, zb), (xr, y1, zt), mat)
    m.box(link, pre + "stop_b", (xl + WS, y0, zb), (xr - WS, y1, zb + WSB), mat)
    m.box(link, pre + "stop_t", (xl + WS, y0, zt - WS), (xr - WS, y1, zt), mat)
    if mullion:
        m.box(link, pre + "stop_m", (-WS, y0, zb + WSB), (WS, y1, zt - WS), mat)
    return y1


def add_handle_bar(m, link, name, center_xz, vertical, length, depth=0.028, y_front=0.0,
                   thick=0.014):
    x, z = center_xz
    if vertical:
        lo, hi = (x - thick / 2, y_front - depth, z - length / 2), (x + thick / 2, y_front,
                                                                    z + length / 2)
    else:
        lo, hi = (x - length / 2, y_front - depth, z - thick / 2), (x + length / 2, y_front,
                                                                    z + thick / 2)
    m.box(link, name, lo, hi, "handle")
    return (x, y_front - depth, z)


DOOR_JOINT = dict(effort=20.0, velocity=1.5, damping=0.5, friction=0.1)
DRAWER_JOINT = dict(effort=60.0, velocity=0.5, damping=5.0, friction=1.0)


def add_door(m, cab, oname, hinge, xl_door, xr_door, zb, zt, Td, mass, cost, kind, upper,
             handle_z, yaw, mat="front", handle_len=0.14, handle_depth=0.028):
    """An inset door between xl_door and xr_door (its edges), zb..zt (opening edges)."""
    Wd, Hd = xr_door - xl_door, zt - zb - 2 * GAP
    if hinge == "left":
        xyz, axis, x0, x1 = (xl_door, 0.0, zb + GAP), (0.0, 0.0, -1.0), 0.0, Wd
        hx = Wd - 0.045
    else:
        xyz, axis, x0, x1 = (xr_door, 0.0, zb + GAP), (0.0, 0.0, 1.0), -Wd, 0.0
        hx = -(Wd - 0.045)
    link = oname
    m.add_link(link, cab, xyz=xyz, jtype="revolute", jname=oname + "_hinge", mass=mass,
               axis=axis, lower=0.0, upper=upper, **DOOR_JOINT)
    m.box(link, "panel", (x0, 0.0, 0.0), (x1, Td, Hd), mat)
    hz = {"top": Hd - 0.12, "bottom": 0.12, "middle": Hd / 2}.get(handle_z, handle_z)
    if isinstance(hz, str):
        raise ValueError(handle_z)
    handle = add_handle_bar(m, link, "handle", (hx, hz), True, handle_len, depth=handle_depth)
    m.objects.append(Obj(oname, oname + "_hinge", kind, cost, handle, cab, [(link, "panel")],
                         front_normal_world(yaw)))
    return link


def add_drawer(m, cab, oname, xl, xr, zb, zt, depth, travel, mass, cost, yaw):
    h = zt - zb
    CL, TBX, BZ, TBOT = 0.013, 0.012, 0.01, 0.01
    link = oname
    m.add_link(link, cab, xyz=(0.0, 0.0, zb), jtype="prismatic", jname=oname + "_slide",
               mass=mass, axis=(0.0, -1.0, 0.0), lower=0.0, upper=travel, **DRAWER_JOINT)
    m.box(link, "front", (xl + GAP, 0.0, GAP), (xr - GAP, T, h - GAP), "front")
    top = h - 0.04
    bx0, bx1, by0, by1 = xl + CL, xr - CL, T, T + depth
    m.box(link, "side_l", (bx0, by0, BZ), (bx0 + TBX, by1, top), "carcass")
    m.box(link, "side_r", (bx1 - TBX, by0, BZ), (bx1, by1, top), "carcass")
    m.box(link, "back", (bx0 + TBX, by1 - TBX, BZ), (bx1 - TBX, by1, top), "carcass")
    m.box(link, "bottom", (bx0 + TBX, by0, BZ), (bx1 - TBX, by1 - TBX, BZ + TBOT), "carcass")
    hz = h - min(0.07, h / 2)
    handle = add_handle_bar(m, link, "handle", (0.0, hz), False, min(0.2, 0.5 * (xr - xl)))
    m.objects.append(Obj(oname, oname + "_slide", "drawer", cost, handle, cab,
                         [(link, "front")], front_normal_world(yaw)))
    x0, x1 = bx0 + TBX + ROI_MARGIN, bx1 - TBX - ROI_MARGIN
    y0, y1 = by0 + ROI_MARGIN, by1 - TBX - ROI_MARGIN
    m.rois.append(Roi(oname + "_bottom", link, ((x0 + x1) / 2, (y0 + y1) / 2,
                                                BZ + TBOT + ROI_LIFT), (x1 - x0, y1 - y0, 0.0),
                      [oname], "drawer bottom"))
    return link


def cabinet(m, name, xyz, yaw_deg, W, D, H, z0, sections, *, Tc=T, plinth=True,
            carcass_mat="carcass"):
    """A carcass with stacked sections (bottom to top). Returns the cabinet link name.

    section: dict(type=door|double|drawer|dishwasher|panel|open, h=opening height (None =
    share the rest), plus per type: hinge, shelves (offsets above the opening bottom), roi,
    shelf_roi, name(s), mass, cost, handle, upper, Td, depth, travel).
    """
    yaw = math.radians(yaw_deg)
    m.add_link(name, "world", xyz=xyz, rpy=(0.0, 0.0, yaw))
    c = carcass_mat
    m.box(name, "side_l", (-W / 2, 0.0, z0), (-W / 2 + Tc, D, z0 + H), c)
    m.box(name, "side_r", (W / 2 - Tc, 0.0, z0), (W / 2, D, z0 + H), c)
    m.box(name, "bottom", (-W / 2 + Tc, 0.0, z0), (W / 2 - Tc, D, z0 + Tc), c)
    m.box(name, "top", (-W / 2 + Tc, 0.0, z0 + H - Tc), (W / 2 - Tc, D, z0 + H), c)
    m.box(name, "back", (-W / 2 + Tc, D - TB, z0 + Tc), (W / 2 - Tc, D, z0 + H - Tc), c)
    if plinth and z0 > 0.0:
        m.box(name, "plinth", (-W / 2, 0.06, 0.0), (W / 2, D - 0.02, z0), "dark")
    xl, xr = -W / 2 + Tc, W / 2 - Tc
    zi0, zi1 = z0 + Tc, z0 + H - Tc
    n = len(sections)
    avail = zi1 - zi0 - (n - 1) * T
    fixed = sum(s["h"] for s in sections if s.get("h"))
    nfree = sum(1 for s in sections if not s.get("h"))
    free_h = (avail - fixed) / nfree if nfree else 0.0
    assert nfree or abs(avail - fixed) < 1e-9, (name, avail, fixed)
    z = zi0
    for k, s in enumerate(sections):
        h = s.get("h") or free_h
        zb, zt = z, z + h
        if k < n - 1:
            m.box(name, "divider_%d" % k, (xl, 0.0, zt), (xr, D - TB, zt + T), c)
        z = zt + T
        pre = "s%d_" % k
        rpre = "" if n == 1 else pre  # ROI names
        t = s["type"]
        if t in ("door", "double", "dishwasher"):
            Td = s.get("Td", T)
            ys = add_stops(m, name, pre, xl, xr, zb, zt, Td, mullion=(t == "double"))
            reveal = []
            if t == "door":
                xs = (xl + GAP, xr - GAP)
                reveal.append(add_door(m, name, s["name"], s["hinge"], xs[0], xs[1], zb, zt, Td,
                                       s["mass"], s["cost"], s.get("kind", "door"),
                                       s.get("upper", 1.6), s.get("handle", "top"), yaw,
                                       mat=s.get("mat", "front"),
                                       handle_len=s.get("handle_len", 0.14),
                                       handle_depth=s.get("handle_depth", 0.028)))
            elif t == "double":
                nl, nr = s["names"]
                add_door(m, name, nl, "left", xl + GAP, -GAP / 2, zb, zt, Td, s["mass"],
                         s["cost"], "door", s.get("upper", 1.6), s.get("handle", "top"), yaw)
                add_door(m, name, nr, "right", GAP / 2, xr - GAP, zb, zt, Td, s["mass"],
                         s["cost"], "door", s.get("upper", 1.6), s.get("handle", "top"), yaw)
                reveal = [nl, nr]
            else:  # dishwasher: door hinged at its bottom edge about +x
                oname = s["name"]
                Wd, Hd = xr - xl - 2 * GAP, zt - zb - 2 * GAP
                m.add_link(oname, name, xyz=(0.0, 0.0, zb + GAP), jtype="revolute",
                           jname=oname + "_hinge", mass=s["mass"], axis=(1.0, 0.0, 0.0),
                           lower=0.0, upper=s.get("upper", 1.55), **DOOR_JOINT)
                m.box(oname, "panel", (-Wd / 2, 0.0, 0.0), (Wd / 2, Td, Hd), "appliance")
                handle = add_handle_bar(m, oname, "handle", (0.0, Hd - 0.05), False, 0.4)
                m.objects.append(Obj(oname, oname + "_hinge", "dishwasher", s["cost"], handle,
                                     name, [(oname, "panel")], front_normal_world(yaw)))
                reveal = [oname]
                # the rack: a plate on two rails, ROI on its top
                rz = zb + 0.12
                ry0, ry1 = ys + 0.03, D - TB - 0.03
                m.box(name, pre + "rail_l", (xl, ry0, rz - 0.01), (xl + 0.035, ry1, rz), "rack")
                m.box(name, pre + "rail_r", (xr - 0.035, ry0, rz - 0.01), (xr, ry1, rz), "rack")
                m.box(name, pre + "rack", (xl + 0.03, ry0, rz), (xr - 0.03, ry1, rz + 0.008),
                      "rack")
                x0, x1 = xl + 0.03 + ROI_MARGIN, xr - 0.03 - ROI_MARGIN
                y0, y1 = ry0 + ROI_MARGIN, ry1 - ROI_MARGIN
                m.rois.append(Roi(name + "_rack", name,
                                  ((x0 + x1) / 2, (y0 + y1) / 2, rz + 0.008 + ROI_LIFT),
                                  (x1 - x0, y1 - y0, 0.0), reveal, "dishwasher rack"))
            shelf_t = s.get("shelf_t", T)
            sy0 = ys + 0.02
            for i, off in enumerate(s.get("shelves", [])):
                zs = zb + off
                m.box(name, pre + "shelf_%d" % i, (xl, sy0, zs), (xr, D - TB, zs + shelf_t),
                      s.get("shelf_mat", c))
                if s.get("shelf_roi", True):
                    x0, x1 = xl + ROI_MARGIN, xr - ROI_MARGIN
                    y0, y1 = sy0 + ROI_MARGIN, D - TB - ROI_MARGIN
                    m.rois.append(Roi("%s_%sshelf_%d" % (name, rpre, i), name,
                                      ((x0 + x1) / 2, (y0 + y1) / 2, zs + shelf_t + ROI_LIFT),
                                      (x1 - x0, y1 - y0, 0.0), reveal, "shelf"))
            if s.get("roi", True) and t != "dishwasher":
                x0, x1 = xl + ROI_MARGIN, xr - ROI_MARGIN
                y0, y1 = ys + ROI_MARGIN, D - TB - ROI_MARGIN
                m.rois.append(Roi("%s_%sbottom" % (name, rpre), name,
                                  ((x0 + x1) / 2, (y0 + y1) / 2, zb + ROI_LIFT),
                                  (x1 - x0, y1 - y0, 0.0), reveal, "compartment bottom"))
        elif t == "drawer":
            add_drawer(m, name, s["name"], xl, xr, zb, zt, s.get("depth", D - 0.12),
                       s.get("travel", s.get("depth", D - 0.12)), s["mass"], s["cost"], yaw)
        elif t == "panel":  # a fixed front (blind corner)
            m.box(name, pre + "panel", (xl, 0.0, zb), (xr, T, zt), "front")
        elif t == "open":
            pass
        else:
            raise ValueError(t)
    return name


def sliding_cabinet(m, name, xyz, yaw_deg, W, D, H, z0, shelves, oname, mass, cost,
                    door_mat="front", Td=T, plinth=False):
    """A carcass with a door sliding along +x in front of it (the paper's toy cupboard).

    Jamb on the left, the top and bottom panels reach forward under/over the door (tracks),
    stop strips behind the gaps, and a cleat on the door's back beyond the right side panel.
    Returns (ROI list) and registers the object.
    """
    yaw = math.radians(yaw_deg)
    m.add_link(name, "world", xyz=xyz, rpy=(0.0, 0.0, yaw))
    c = "carcass"
    yf = -(GAP + Td)  # door front plane
    m.box(name, "side_l", (-W / 2, 0.0, z0), (-W / 2 + T, D, z0 + H), c)
    m.box(name, "jamb_l", (-W / 2, yf, z0), (-W / 2 + T, 0.0, z0 + H), c)
    m.box(name, "side_r", (W / 2 - T, 0.0, z0), (W / 2, D, z0 + H), c)
    m.box(name, "bottom", (-W / 2 + T, yf, z0), (W / 2 - T, D, z0 + T), c)
    m.box(name, "top", (-W / 2 + T, yf, z0 + H - T), (W / 2 - T, D, z0 + H), c)
    m.box(name, "back", (-W / 2 + T, D - TB, z0 + T), (W / 2 - T, D, z0 + H - T), c)
    if plinth and z0 > 0.0:
        m.box(name, "plinth", (-W / 2, 0.06, 0.0), (W / 2, D - 0.02, z0), "dark")
    xl, xr, zb, zt = -W / 2 + T, W / 2 - T, z0 + T, z0 + H - T
    y0, y1 = 0.0, TS
    m.box(name, "stop_l", (xl, y0, zb), (xl + WS, y1, zt), c)
    m.box(name, "stop_r", (xr - WS, y0, zb + WSB), (xr, y1, zt - WS), c)
    m.box(name, "stop_b", (xl + WS, y0, zb), (xr, y1, zb + WSB), c)
    m.box(name, "stop_t", (xl + WS, y0, zt - WS), (xr, y1, zt), c)
    # the door: child frame = cabinet frame at q = 0
    travel = xr - xl
    m.add_link(oname, name, jtype="prismatic", jname=oname + "_slide", mass=mass,
               axis=(1.0, 0.0, 0.0), lower=0.0, upper=travel, **DRAWER_JOINT)
    WC, DC = 0.02, 0.03  # cleat width (x) and depth behind the door (y)
    dx0, dx1 = xl + GAP, W / 2 + GAP + WC
    m.box(oname, "panel", (dx0, yf, zb + GAP), (dx1, -GAP, zt - GAP), door_mat)
    m.box(oname, "cleat", (W / 2 + GAP, -GAP, z0 + GAP), (dx1, DC, z0 + H), door_mat)
    handle = add_handle_bar(m, oname, "handle", (dx0 + 0.05, (zb + zt) / 2), True,
                            min(0.3, 0.4 * H), y_front=yf)
    m.objects.append(Obj(oname, oname + "_slide", "sliding_door", cost, handle, name,
                         [(oname, "panel")], front_normal_world(yaw)))
    sy0 = y1 + 0.02
    rois = []
    for i, zs in enumerate(shelves):
        m.box(name, "shelf_%d" % i, (xl, sy0, zs), (xr, D - TB, zs + T), c)
        x0, x1, ya, yb = xl + ROI_MARGIN, xr - ROI_MARGIN, sy0 + ROI_MARGIN, D - TB - ROI_MARGIN
        rois.append(Roi("%s_shelf_%d" % (name, i), name,
                        ((x0 + x1) / 2, (ya + yb) / 2, zs + T + ROI_LIFT), (x1 - x0, yb - ya, 0.0),
                        [oname], "shelf"))
    x0, x1, ya, yb = xl + ROI_MARGIN, xr - ROI_MARGIN, y1 + ROI_MARGIN, D - TB - ROI_MARGIN
    rois.append(Roi("%s_bottom" % name, name, ((x0 + x1) / 2, (ya + yb) / 2, zb + ROI_LIFT),
                    (x1 - x0, yb - ya, 0.0), [oname], "inside bottom"))
    m.rois.extend(rois)
    return rois


def floor_and_walls(m, x0, y0, x1, y1, height=2.5, thick=0.1, gaps=()):
    """Floor slab (link floor) and room walls (link walls) around [x0,x1]x[y0,y1].

    gaps: (side, a, b) openings in a wall, side in S N W E, a..b along the wall.
    """
    m.add_link("floor", "world")
    m.box("floor", "slab", (x0 - thick, y0 - thick, -0.02), (x1 + thick, y1 + thick, 0.0),
          "floor", role="floor")
    m.add_link("walls", "world")
    spans = {"S": (x0 - thick, x1 + thick), "N": (x0 - thick, x1 + thick), "W": (y0, y1),
             "E": (y0, y1)}
    for side, (a, b) in spans.items():
        cuts = sorted((g[1], g[2]) for g in gaps if g[0] == side)
        pieces, cur = [], a
        for ga, gb in cuts:
            pieces.append((cur, ga))
            cur = gb
        pieces.append((cur, b))
        for i, (pa, pb) in enumerate(pieces):
            if pb - pa < 1e-6:
                continue
            nm = "wall_%s%d" % (side, i)
            if side == "S":
                m.box("walls", nm, (pa, y0 - thick, 0.0), (pb, y0, height), "wall", role="wall")
            elif side == "N":
                m.box("walls", nm, (pa, y1, 0.0), (pb, y1 + thick, height), "wall", role="wall")
            elif side == "W":
                m.box("walls", nm, (x0 - thick, pa, 0.0), (x0, pb, height), "wall", role="wall")
            else:
                m.box("walls", nm, (x1, pa, 0.0), (x1 + thick, pb, height), "wall", role="wall")


def table(m, name, cx, cy, sx, sy, height=0.75, top_t=0.03, leg_r=0.025):
    m.add_link(name, "world", xyz=(cx, cy, 0.0))
    m.box(name, "top", (-sx / 2, -sy / 2, height - top_t), (sx / 2, sy / 2, height), "table")
    for i, (ix, iy) in enumerate([(-1, -1), (1, -1), (1, 1), (-1, 1)]):
        m.cyl(name, "leg_%d" % i, (ix * (sx / 2 - 0.06), iy * (sy / 2 - 0.06),
                                   (height - top_t) / 2), leg_r, height - top_t, "table")


def chair(m, name, cx, cy, yaw_deg, seat=0.42, seat_h=0.45, back_h=0.9):
    """A chair whose back is on the +y side of its frame (faces -y), rotated by yaw."""
    m.add_link(name, "world", xyz=(cx, cy, 0.0), rpy=(0.0, 0.0, math.radians(yaw_deg)))
    s = seat / 2
    m.box(name, "seat", (-s, -s, seat_h - 0.03), (s, s, seat_h), "chair")
    m.box(name, "back", (-s, s - 0.03, seat_h), (s, s, back_h), "chair")
    for i, (ix, iy) in enumerate([(-1, -1), (1, -1), (1, 1), (-1, 1)]):
        x, y = ix * (s - 0.02), iy * (s - 0.02)
        m.box(name, "leg_%d" % i, (x - 0.015, y - 0.015, 0.0), (x + 0.015, y + 0.015,
                                                                 seat_h - 0.03), "chair")


# ------------------------------------------------------------------------------------------
# The worlds
# ------------------------------------------------------------------------------------------
CUPBOARD = dict(W=0.8, D=0.4, H=1.0, shelf_z=0.5)


def build_cupboard():
    m = Model("cupboard")
    floor_link = "floor"
    m.add_link(floor_link, "world")
    m.box(floor_link, "slab", (-1.8, -1.8, -0.02), (1.8, 1.8, 0.0), "floor", role="floor")
    W, D, H = CUPBOARD["W"], CUPBOARD["D"], CUPBOARD["H"]
    # cupboard centred on the origin: its front plane at y = -D/2
    sliding_cabinet(m, "cupboard", (0.0, -D / 2, 0.0), 0.0, W, D, H, 0.0,
                    [CUPBOARD["shelf_z"]], "sliding_door", 5.0, (0.5, 1.0))
    m.rois[0].name, m.rois[1].name = "shelf_top", "inside_bottom"
    m.reachable = [dict(name="floor_area", min=(-1.8, -1.8), max=(1.8, 1.8), height=1.2)]
    m.initial_pose = (0.0, -1.5, 90.0)
    # panoramas at the opening's edges (the original's Camera_001/Camera_002 pair)
    xl = -W / 2 + T
    yf = -(GAP + T) - 0.01  # 1 cm in front of the door's front face (cupboard frame)
    for tag, z in (("upper", 0.75), ("lower", 0.26)):
        m.anchors.append(("door_edge_" + tag, "sliding_door", (xl + GAP, yf, z)))
        m.anchors.append(("opening_edge_" + tag, "cupboard", (xl, yf, z)))
    m.far = 4.0
    return m


COSTS = {
    "drawer": (0.3, 0.5),
    "door": (0.5, 0.8),
    "upper_door": (0.6, 0.8),
    "dishwasher": (0.7, 1.0),
    "fridge_door": (1.0, 1.5),
    "sliding_door": (0.5, 1.0),
}


def build_kitchen():
    m = Model("kitchen")
    RX, RY = 5.0, 4.0
    floor_and_walls(m, 0.0, 0.0, RX, RY, gaps=[("S", 0.8, 1.8)])
    zb, Hb, Db = 0.1, 0.77, 0.6  # base cabinets: plinth, carcass height, depth (top at 0.87)
    fy = RY - Db                 # front plane of the back row (y = 3.4)
    door = lambda nm, hinge, upper=1.6: dict(
        type="door", name=nm, hinge=hinge, shelves=[0.32], mass=4.0, cost=COSTS["door"],
        handle="top", upper=upper)
    drawer = lambda nm, h, mass: dict(type="drawer", name=nm, h=h, mass=mass,
                                      cost=COSTS["drawer"], depth=0.45, travel=0.45)
    # --- back row (fronts face -y), from the corner
    cabinet(m, "base_corner", (0.325, fy, 0.0), 0.0, 0.65, Db, Hb, zb,
            [dict(type="panel", roi=False)])
    cabinet(m, "base_a", (0.95, fy, 0.0), 0.0, 0.6, Db, Hb, zb, [door("base_a_door", "left")])
    cabinet(m, "sink", (1.55, fy, 0.0), 0.0, 0.6, Db, Hb, zb,
            [dict(type="double", names=("sink_door_l", "sink_door_r"), mass=3.0,
                  cost=COSTS["door"], handle="top")])
    cabinet(m, "dishwasher", (2.15, fy, 0.0), 0.0, 0.6, Db, Hb, zb,
            [dict(type="dishwasher", name="dishwasher_door", Td=0.03, mass=6.0,
                  cost=COSTS["dishwasher"], upper=1.55)], carcass_mat="steel")
    cabinet(m, "drawers_a", (2.75, fy, 0.0), 0.0, 0.6, Db, Hb, zb,
            [drawer("drawer_a3", None, 4.0), drawer("drawer_a2", 0.22, 3.5),
             drawer("drawer_a1", 0.16, 2.5)])  # numbered from the top
    # fridge: proud of the counter by 10 cm, hinged on the drawer side, opens to 115 deg
    cabinet(m, "fridge", (3.4, RY - 0.7, 0.0), 0.0, 0.7, 0.7, 1.85, 0.02,
            [dict(type="door", name="fridge_door", hinge="left", Td=0.035, mass=8.0,
                  cost=COSTS["fridge_door"], kind="fridge_door", upper=2.0, handle="middle",
                  handle_len=0.5, handle_depth=0.04, mat="appliance",
                  shelves=[0.42, 0.82, 1.22], shelf_t=0.006, shelf_mat="glass")],
            Tc=0.04, plinth=False, carcass_mat="appliance")
    # --- left leg (fronts face +x), from the corner
    # corner doors stop at 89 deg: past 90 deg they would hit the neighbouring carcass front
    cabinet(m, "base_b", (Db, 3.1, 0.0), 90.0, 0.6, Db, Hb, zb,
            [door("base_b_door", "right", 1.55)])
    cabinet(m, "drawers_b", (Db, 2.5, 0.0), 90.0, 0.6, Db, Hb, zb,
            [drawer("drawer_b2", None, 4.0), drawer("drawer_b1", 0.3, 3.5)])
    # countertops (plain-view ROI on the back one)
    m.add_link("countertop", "world")
    m.box("countertop", "back", (0.0, fy - 0.02, zb + Hb), (3.05, RY, zb + Hb + 0.03), "counter")
    m.box("countertop", "left", (0.0, 2.2, zb + Hb), (Db + 0.02, fy - 0.02, zb + Hb + 0.03),
          "counter")
    ztop = zb + Hb + 0.03 + ROI_LIFT
    m.rois.append(Roi("countertop", "countertop", (2.15, fy + 0.28, ztop), (1.7, 0.5, 0.0), [],
                      "countertop (plain view)"))
    # --- wall cabinets: bottom at 1.40 m, 0.35 deep, one shelf, ROI on the bottom only
    zu, Hu, Du = 1.40, 0.7, 0.35
    up = lambda nm, hinge, upper=1.6: [dict(type="door", name=nm, hinge=hinge, shelves=[0.33],
                                            mass=3.5, cost=COSTS["upper_door"], handle="bottom",
                                            shelf_roi=False, upper=upper)]
    fu = RY - Du
    cabinet(m, "upper_corner", (0.2, fu, 0.0), 0.0, 0.4, Du, Hu, zu,
            [dict(type="panel")], plinth=False)
    cabinet(m, "upper_a", (0.7, fu, 0.0), 0.0, 0.6, Du, Hu, zu, up("upper_a_door", "left"),
            plinth=False)
    cabinet(m, "upper_b", (1.3, fu, 0.0), 0.0, 0.6, Du, Hu, zu, up("upper_b_door", "right"),
            plinth=False)
    cabinet(m, "upper_c", (1.9, fu, 0.0), 0.0, 0.6, Du, Hu, zu, up("upper_c_door", "left"),
            plinth=False)
    cabinet(m, "upper_d", (Du, fu - 0.3, 0.0), 90.0, 0.6, Du, Hu, zu,
            up("upper_d_door", "right", 1.55), plinth=False)
    # --- pantry on the east wall, sliding door moving towards -y
    sliding_cabinet(m, "pantry", (RX - 0.5, 2.05, 0.0), -90.0, 0.9, 0.5, 2.0, 0.02,
                    [0.45, 0.85, 1.25], "pantry_door", 8.0, COSTS["sliding_door"])
    # --- table and chairs
    table(m, "table", 3.0, 1.3, 1.2, 0.8)
    m.rois.append(Roi("table_top", "table", (0.0, 0.0, 0.75 + ROI_LIFT), (1.1, 0.7, 0.0), [],
                      "table top (plain view)"))
    chair(m, "chair_1", 2.7, 1.95, 0.0)
    chair(m, "chair_2", 3.3, 1.95, 0.0)
    chair(m, "chair_3", 2.7, 0.65, 180.0)
    chair(m, "chair_4", 3.3, 0.65, 180.0)
    m.required_blocks = [("base_a_door", "base_b_door"), ("upper_a_door", "upper_d_door"),
                         ("fridge_door", "drawer_a3")]
    m.reachable = [dict(name="floor_area", min=(0.0, 0.0), max=(RX, RY), height_range=(1.2, 1.6))]
    m.initial_pose = (1.3, 0.8, 90.0)
    m.far = 4.0
    return m


def build_office():
    m = Model("office")
    RX, RY = 4.0, 3.0
    floor_and_walls(m, 0.0, 0.0, RX, RY, gaps=[("S", 2.9, 3.8)])
    # desk along the north wall: a top on a side panel and a drawer pedestal
    m.add_link("desk", "world", xyz=(1.0, RY - 0.72, 0.0))
    m.box("desk", "top", (-0.7, 0.0, 0.72), (0.7, 0.72, 0.75), "table")
    m.box("desk", "side", (-0.7, 0.05, 0.0), (-0.68, 0.7, 0.72), "table")
    m.box("desk", "modesty", (-0.68, 0.6, 0.35), (0.25, 0.618, 0.72), "table")
    m.box("desk", "monitor", (-0.3, 0.45, 0.75), (0.3, 0.48, 1.1), "dark")
    m.box("desk", "monitor_foot", (-0.1, 0.4, 0.75), (0.1, 0.55, 0.76), "dark")
    m.rois.append(Roi("desk_top", "desk", (0.0, 0.22, 0.75 + ROI_LIFT), (1.3, 0.36, 0.0), [],
                      "desk top in front of the monitor (plain view)"))
    drw = lambda nm, h, mass, depth: dict(type="drawer", name=nm, h=h, mass=mass,
                                          cost=COSTS["drawer"], depth=depth, travel=depth)
    cabinet(m, "pedestal", (1.49, RY - 0.7, 0.0), 0.0, 0.42, 0.6, 0.7, 0.02,
            [drw("desk_drawer_2", None, 3.5, 0.45), drw("desk_drawer_1", 0.14, 2.0, 0.45)],
            plinth=True)
    # filing cabinet (3 drawers) next to the desk
    cabinet(m, "filing", (2.35, RY - 0.6, 0.0), 0.0, 0.45, 0.6, 1.02, 0.03,
            [drw("filing_drawer_3", None, 4.5, 0.5), drw("filing_drawer_2", None, 4.0, 0.5),
             drw("filing_drawer_1", None, 3.5, 0.5)], carcass_mat="steel")
    # wardrobe against the west wall, two hinged doors, shelf at 1.0 m
    cabinet(m, "wardrobe", (0.6, 1.1, 0.0), 90.0, 1.0, 0.6, 2.0, 0.04,
            [dict(type="double", names=("wardrobe_door_l", "wardrobe_door_r"), mass=6.0,
                  cost=COSTS["door"], handle="middle", shelves=[0.95])], plinth=True)
    m.cyl("wardrobe", "rail", (0.0, 0.3, 1.8), 0.012, 0.92, "steel",
          rpy=(0.0, math.pi / 2, 0.0))
    # office chair in front of the desk (box seat on a cylinder post)
    m.add_link("office_chair", "world", xyz=(0.8, 1.9, 0.0))  # in the desk's knee space
    m.cyl("office_chair", "base", (0.0, 0.0, 0.04), 0.3, 0.06, "dark")
    m.cyl("office_chair", "post", (0.0, 0.0, 0.255), 0.03, 0.37, "dark")
    m.box("office_chair", "seat", (-0.24, -0.24, 0.44), (0.24, 0.24, 0.5), "chair")
    m.box("office_chair", "back", (-0.22, -0.27, 0.5), (0.22, -0.24, 0.95), "chair")
    m.reachable = [dict(name="floor_area", min=(0.0, 0.0), max=(RX, RY), height=1.4)]
    m.initial_pose = (3.0, 0.8, 90.0)
    m.far = 4.0
    return m


# ------------------------------------------------------------------------------------------
# Writers
# ------------------------------------------------------------------------------------------
def inertial(link):
    shapes = link.shapes
    vol = sum(s.volume() for s in shapes)
    M = link.mass if link.mass is not None else max(0.1, DENSITY * vol)
    com = (0.0, 0.0, 0.0)
    for s in shapes:
        com = vadd(com, vmul(s.center, s.volume() / vol))
    I = [[0.0] * 3 for _ in range(3)]
    for s in shapes:
        mi = M * s.volume() / vol
        sx, sy, sz = s.size
        if s.kind == "box":
            d = (mi * (sy * sy + sz * sz) / 12, mi * (sx * sx + sz * sz) / 12,
                 mi * (sx * sx + sy * sy) / 12)
        else:
            r, L = sx / 2, sz
            d = (mi * (3 * r * r + L * L) / 12, mi * (3 * r * r + L * L) / 12, mi * r * r / 2)
        R = rot_rpy(*s.rpy)
        Il = mmul(mmul(R, ((d[0], 0, 0), (0, d[1], 0), (0, 0, d[2]))), mtrans(R))
        dv = vsub(s.center, com)
        dd = dot(dv, dv)
        for a in range(3):
            for b in range(3):
                I[a][b] += Il[a][b] + mi * ((dd if a == b else 0.0) - dv[a] * dv[b])
    return M, com, I


def write_urdf(m, path):
    L = ['<?xml version="1.0"?>',
         "<!-- Generated by scripts/gen_worlds.py; edit the script, not this file. -->",
         '<robot name="%s">' % m.name]
    used = sorted({s.material for l in m.links for s in l.shapes})
    for mat in used:
        L.append('  <material name="%s"><color rgba="%s"/></material>' % (mat, fv(COLORS[mat])))
    for link in m.links:
        if link.name == "world":
            L.append('  <link name="world"/>')
            continue
        L.append('  <link name="%s">' % link.name)
        M, com, I = inertial(link)
        L.append('    <inertial><origin xyz="%s" rpy="0 0 0"/><mass value="%s"/>' %
                 (fv(com), fmt(M)))
        L.append('      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>'
                 '</inertial>' % tuple(fmt(v) for v in (I[0][0], I[0][1], I[0][2], I[1][1],
                                                         I[1][2], I[2][2])))
        for s in link.shapes:
            if s.kind == "box":
                g = '<box size="%s"/>' % fv(s.size)
            else:
                g = '<cylinder radius="%s" length="%s"/>' % (fmt(s.size[0] / 2), fmt(s.size[2]))
            o = '<origin xyz="%s" rpy="%s"/>' % (fv(s.center), fv(s.rpy))
            L.append('    <visual name="%s">%s<geometry>%s</geometry><material name="%s"/>'
                     '</visual>' % (s.name, o, g, s.material))
            L.append('    <collision name="%s">%s<geometry>%s</geometry></collision>' %
                     (s.name, o, g))
        L.append("  </link>")
    for j in m.joints:
        L.append('  <joint name="%s" type="%s">' % (j.name, j.type))
        L.append('    <parent link="%s"/><child link="%s"/>' % (j.parent, j.child))
        L.append('    <origin xyz="%s" rpy="%s"/>' % (fv(j.xyz), fv(j.rpy)))
        if j.type != "fixed":
            L.append('    <axis xyz="%s"/>' % fv(j.axis))
            L.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>' %
                     (fmt(j.lower), fmt(j.upper), fmt(j.effort), fmt(j.velocity)))
            L.append('    <dynamics damping="%s" friction="%s"/>' % (fmt(j.damping),
                                                                    fmt(j.friction)))
        L.append("  </joint>")
    L.append("</robot>")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


def write_yaml(m, path, urdf_name, texels_per_m=100, floor_links=("floor",), comment=""):
    L = ["# Generated by scripts/gen_worlds.py; edit the script, not this file.",
         "# Schema: docs/world-format.md. Z-up, metres." + (" " + comment if comment else ""),
         "name: %s" % m.name,
         "urdf: %s" % urdf_name,
         "floor_z_m: 0.0",
         "floor_links: [%s]" % ", ".join(floor_links),
         "",
         "roi:",
         "  texels_per_m: %s" % yf(texels_per_m),
         "  surfaces:"]
    for r in m.rois:
        L.append("    - name: %s" % r.name)
        L.append("      link: %s" % r.link)
        L.append("      box: {center_m: %s, size_m: %s}" % (yv(r.center), yv(r.size)))
        L.append("      faces: [+z]")
    L += ["", "articulations:"]
    for o in m.objects:
        j = m.joint(o.joint)
        L.append("  - name: %s" % o.name)
        L.append("    joint: %s" % o.joint)
        L.append("    kind: %s" % o.kind)
        L.append("    closed: %s" % yf(j.lower))
        L.append("    open: %s" % yf(j.upper))
        L.append("    initial: 0.0")
        L.append("    cost: {fixed: %s, per_unit: %s}" % (yf(o.cost[0]), yf(o.cost[1])))
        L.append("    handle_m: %s" % yv(o.handle))
    L += ["", "reachable:"]
    for r in m.reachable:
        L.append("  - name: %s" % r["name"])
        L.append("    type: plane")
        L.append("    min_m: %s" % yv(r["min"]))
        L.append("    max_m: %s" % yv(r["max"]))
        if "height" in r:
            L.append("    height_m: %s" % yf(r["height"]))
        else:
            L.append("    height_range_m: %s" % yv(r["height_range"]))
    x, y, yaw = m.initial_pose
    L += ["", "robot:",
          "  footprint_radius_m: 0.3",
          "  height_band_m: [0.02, 1.8]",
          "  initial_pose: {x_m: %s, y_m: %s, yaw_deg: %s}" % (yf(x), yf(y), yf(yaw)),
          "  camera:",
          "    fov_h_deg: 58.0",
          "    width_px: 640",
          "    height_px: 480",
          "    near_m: 0.05",
          "    far_m: %s" % yf(m.far),
          "    pan_deg: [-180.0, 180.0]",
          "    tilt_deg: [-90.0, 90.0]"]
    if m.anchors:
        L += ["", "panorama_anchors:"]
        for name, link, p in m.anchors:
            L.append("  - {name: %s, link: %s, position_m: %s}" % (name, link, yv(p)))
    L += ["",
          "# gain_per_texel: with 1 cm texels, the original's 1e-4 makes a 0.25 m^2 shelf worth",
          "# 0.25, less than opening anything costs; 1e-3 makes it worth 2.5.",
          "costs:",
          "  alpha: 1.0",
          "  gain_per_texel: 1.0e-3",
          "  beta: 1.0",
          "  travel_cost_per_m: 0.1",
          "  inflation_weight: 1.0",
          "",
          "grid:",
          "  resolution_m: 0.05",
          "  inscribed_radius_m: 0.3",
          "  inflation_radius_m: 0.55",
          "  cost_scaling_factor: 10.0"]
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


# ------------------------------------------------------------------------------------------
# Compat scene: COLLADA 1.4.1 in the original's conventions
# ------------------------------------------------------------------------------------------
def write_png(path, width, height, pixel):
    raw = b"".join(b"\x00" + b"".join(bytes(pixel(x, y)) for x in range(width))
                   for y in range(height))

    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0,
                                                             0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def box_triangles(lo, hi):
    """12 triangles (outward, counter-clockwise) as (positions, normals, indices)."""
    P, N, idx = [], [], []
    faces = [((0, 1), 0, -1), ((0, 1), 0, 1)]
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    quads = [
        ((x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0), (-1, 0, 0)),
        ((x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1), (1, 0, 0)),
        ((x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1), (0, -1, 0)),
        ((x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0), (0, 1, 0)),
        ((x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0), (0, 0, -1)),
        ((x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1), (0, 0, 1)),
    ]
    del faces
    for a, b, c, d, n in quads:
        base = len(P)
        P += [a, b, c, d]
        N += [n] * 4
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return P, N, idx


def collada_geometry(gid, P, N, idx, material, uv=None):
    L = ['    <geometry id="%s-mesh" name="%s">' % (gid, gid), "      <mesh>"]
    L.append('        <source id="%s-positions"><float_array id="%s-positions-array" count="%d">'
             '%s</float_array>' % (gid, gid, 3 * len(P), " ".join(fv(p) for p in P)))
    L.append('          <technique_common><accessor source="#%s-positions-array" count="%d" '
             'stride="3"><param name="X" type="float"/><param name="Y" type="float"/>'
             '<param name="Z" type="float"/></accessor></technique_common></source>' %
             (gid, len(P)))
    L.append('        <source id="%s-normals"><float_array id="%s-normals-array" count="%d">'
             '%s</float_array>' % (gid, gid, 3 * len(N), " ".join(fv(n) for n in N)))
    L.append('          <technique_common><accessor source="#%s-normals-array" count="%d" '
             'stride="3"><param name="X" type="float"/><param name="Y" type="float"/>'
             '<param name="Z" type="float"/></accessor></technique_common></source>' %
             (gid, len(N)))
    if uv is not None:
        L.append('        <source id="%s-map"><float_array id="%s-map-array" count="%d">%s'
                 '</float_array>' % (gid, gid, 2 * len(uv), " ".join(fv(t) for t in uv)))
        L.append('          <technique_common><accessor source="#%s-map-array" count="%d" '
                 'stride="2"><param name="S" type="float"/><param name="T" type="float"/>'
                 '</accessor></technique_common></source>' % (gid, len(uv)))
    L.append('        <vertices id="%s-vertices"><input semantic="POSITION" '
             'source="#%s-positions"/></vertices>' % (gid, gid))
    L.append('        <triangles material="%s" count="%d">' % (material, len(idx) // 3))
    L.append('          <input semantic="VERTEX" source="#%s-vertices" offset="0"/>' % gid)
    L.append('          <input semantic="NORMAL" source="#%s-normals" offset="1"/>' % gid)
    per = 2
    if uv is not None:
        L.append('          <input semantic="TEXCOORD" source="#%s-map" offset="2" set="0"/>' %
                 gid)
        per = 3
    L.append("          <p>%s</p>" % " ".join(" ".join([str(i)] * per) for i in idx))
    L += ["        </triangles>", "      </mesh>", "    </geometry>"]
    return L


def link_boxes(m, link):
    """(lo, hi) of each box of a link (all compat boxes are axis aligned in their link)."""
    out = []
    for s in m.by_name[link].shapes:
        assert s.kind == "box"
        h = vmul(s.size, 0.5)
        out.append((vsub(s.center, h), vadd(s.center, h)))
    return out


def merge_boxes(boxes, offset=(0.0, 0.0, 0.0)):
    P, N, idx = [], [], []
    for lo, hi in boxes:
        p, n, i = box_triangles(vadd(lo, offset), vadd(hi, offset))
        idx += [k + len(P) for k in i]
        P += p
        N += n
    return P, N, idx


def write_compat(cup, outdir):
    """The cupboard scene as a Collada file in the original implementation's conventions."""
    os.makedirs(outdir, exist_ok=True)
    W, D = CUPBOARD["W"], CUPBOARD["D"]
    cab_offset = (0.0, -D / 2, 0.0)  # the cupboard link's origin in the world
    # texture: 128 x 64; u in [0, .5] = shelf quad, [.5, 1] = bottom quad; 2-texel black margin
    TW, TH = 128, 64

    def pixel(x, y):
        half = x % (TW // 2)
        inside = 2 <= half < TW // 2 - 2 and 2 <= y < TH - 2
        return (255, 0, 0) if inside else (0, 0, 0)

    write_png(os.path.join(outdir, "target.png"), TW, TH, pixel)
    # target quads (the cupboard's two ROIs), in the world frame
    P, N, UV, idx = [], [], [], []
    for k, r in enumerate(cup.rois):
        c = vadd(r.center, cab_offset)
        hx, hy = r.size[0] / 2, r.size[1] / 2
        corners = [(c[0] - hx, c[1] - hy, c[2]), (c[0] + hx, c[1] - hy, c[2]),
                   (c[0] + hx, c[1] + hy, c[2]), (c[0] - hx, c[1] + hy, c[2])]
        u0, u1 = 0.5 * k, 0.5 * k + 0.5
        uvs = [(u0, 0.0), (u1, 0.0), (u1, 1.0), (u0, 1.0)]
        base = len(P)
        P += corners
        N += [(0.0, 0.0, 1.0)] * 4
        UV += uvs
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    geoms, nodes = [], []
    geoms += collada_geometry("target", P, N, idx, "roi-material", uv=UV)
    fP, fN, fI = merge_boxes([((-1.8, -1.8, -0.02), (1.8, 1.8, 0.0))])
    geoms += collada_geometry("floor", fP, fN, fI, "floor-material")
    h = cup.reachable[0]["height"]
    pP = [(-1.8, -1.8, h), (1.8, -1.8, h), (1.8, 1.8, h), (-1.8, 1.8, h)]
    geoms += collada_geometry("Plane", pP, [(0.0, 0.0, 1.0)] * 4, [0, 1, 2, 0, 2, 3],
                              "plane-material")
    cP, cN, cI = merge_boxes(link_boxes(cup, "cupboard"), cab_offset)
    geoms += collada_geometry("cupboard", cP, cN, cI, "carcass-material")
    dP, dN, dI = merge_boxes(link_boxes(cup, "sliding_door"))  # in the door node's frame
    geoms += collada_geometry("door", dP, dN, dI, "front-material")
    travel = cup.joint("sliding_door_slide").upper

    def inst(gid, mat, extra=""):
        return ('<instance_geometry url="#%s-mesh" name="%s"><bind_material><technique_common>'
                '<instance_material symbol="%s" target="#%s">%s</instance_material>'
                '</technique_common></bind_material></instance_geometry>' %
                (gid, gid, mat, mat, extra))

    x, y, _ = cup.initial_pose
    nodes.append('      <node id="floor" name="floor" type="NODE">%s</node>' %
                 inst("floor", "floor-material"))
    nodes.append('      <node id="Plane" name="Plane" type="NODE">%s</node>' %
                 inst("Plane", "plane-material"))
    nodes.append('      <node id="cupboard" name="cupboard" type="NODE">%s</node>' %
                 inst("cupboard", "carcass-material"))
    xl = -W / 2 + T
    az = 0.75
    ay = -(GAP + T) - 0.01 - D / 2
    nodes.append('      <node id="door" name="door" type="NODE"><translate sid="location">%s'
                 '</translate>%s\n        <node id="Camera_002" name="Camera_002" type="NODE">'
                 '<translate sid="location">%s</translate><instance_camera url="#pano-camera"/>'
                 '</node>\n      </node>' % (fv(cab_offset), inst("door", "front-material"),
                                            fv((xl + GAP, -(GAP + T) - 0.01, az))))
    nodes.append('      <node id="Camera_001" name="Camera_001" type="NODE"><translate '
                 'sid="location">%s</translate><instance_camera url="#pano-camera"/></node>' %
                 fv((xl, ay, az)))
    nodes.append('      <node id="target" name="target" type="NODE">%s</node>' %
                 inst("target", "roi-material", '<bind_vertex_input semantic="UVMap" '
                      'input_semantic="TEXCOORD" input_set="0"/>'))
    # robot camera at the initial pose, looking along +y (Collada cameras look down -Z)
    nodes.append('      <node id="Camera" name="Camera" type="NODE"><translate sid="location">'
                 '%s</translate><rotate sid="rotationX">1 0 0 90</rotate>'
                 '<instance_camera url="#Camera-camera"/></node>' % fv((x, y, h)))
    times = [0.0, 0.25, 0.5, 0.75, 1.0]
    keys = [vadd(cab_offset, (travel * t, 0.0, 0.0)) for t in times]
    color = lambda c: "<color>%s</color>" % fv(COLORS[c])
    effects = [("carcass", color("carcass")), ("front", color("front")),
               ("floor", color("floor")), ("plane", "<color>0.2 0.8 0.3 1</color>"),
               ("roi", '<texture texture="roi-sampler" texcoord="UVMap"/>')]
    L = ['<?xml version="1.0" encoding="utf-8"?>',
         "<!-- Generated by scripts/gen_worlds.py: the cupboard world in the original",
         "     implementation's Collada conventions (see README.md next to this file). -->",
         '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">',
         "  <asset><contributor><authoring_tool>articover scripts/gen_worlds.py</authoring_tool>"
         "</contributor><created>2026-01-01T00:00:00</created>"
         "<modified>2026-01-01T00:00:00</modified>"
         '<unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>',
         "  <library_cameras>",
         '    <camera id="Camera-camera" name="Camera"><optics><technique_common><perspective>'
         '<xfov sid="xfov">58</xfov><aspect_ratio>1.333333</aspect_ratio><znear sid="znear">'
         '0.05</znear><zfar sid="zfar">4</zfar></perspective></technique_common></optics>'
         '</camera>',
         '    <camera id="pano-camera" name="pano"><optics><technique_common><perspective>'
         '<xfov sid="xfov">90</xfov><aspect_ratio>1</aspect_ratio><znear sid="znear">0.01'
         '</znear><zfar sid="zfar">10</zfar></perspective></technique_common></optics>'
         '</camera>',
         "  </library_cameras>",
         "  <library_images>",
         '    <image id="target_png" name="target_png"><init_from>target.png</init_from></image>',
         "  </library_images>",
         "  <library_effects>"]
    for name, diffuse in effects:
        L.append('    <effect id="%s-effect"><profile_COMMON>' % name)
        if name == "roi":
            L.append('      <newparam sid="roi-surface"><surface type="2D"><init_from>target_png'
                     '</init_from></surface></newparam>')
            L.append('      <newparam sid="roi-sampler"><sampler2D><source>roi-surface</source>'
                     '</sampler2D></newparam>')
        L.append('      <technique sid="common"><lambert><diffuse>%s</diffuse></lambert>'
                 '</technique></profile_COMMON></effect>' % diffuse)
    L.append("  </library_effects>")
    L.append("  <library_materials>")
    for name, _ in effects:
        L.append('    <material id="%s-material" name="%s"><instance_effect url="#%s-effect"/>'
                 '</material>' % (name, name, name))
    L.append("  </library_materials>")
    L.append("  <library_geometries>")
    L += geoms
    L.append("  </library_geometries>")
    L += ["  <library_animations>",
          '    <animation id="door_location" name="door">',
          '      <source id="door_location-input"><float_array id="door_location-input-array" '
          'count="%d">%s</float_array>' % (len(times), fv(times)),
          '        <technique_common><accessor source="#door_location-input-array" count="%d" '
          'stride="1"><param name="TIME" type="float"/></accessor></technique_common></source>'
          % len(times),
          '      <source id="door_location-output"><float_array id="door_location-output-array" '
          'count="%d">%s</float_array>' % (3 * len(keys), " ".join(fv(k) for k in keys)),
          '        <technique_common><accessor source="#door_location-output-array" count="%d" '
          'stride="3"><param name="X" type="float"/><param name="Y" type="float"/>'
          '<param name="Z" type="float"/></accessor></technique_common></source>' % len(keys),
          '      <source id="door_location-interpolation"><Name_array '
          'id="door_location-interpolation-array" count="%d">%s</Name_array>' %
          (len(times), " ".join(["LINEAR"] * len(times))),
          '        <technique_common><accessor source="#door_location-interpolation-array" '
          'count="%d" stride="1"><param name="INTERPOLATION" type="name"/></accessor>'
          '</technique_common></source>' % len(times),
          '      <sampler id="door_location-sampler">'
          '<input semantic="INPUT" source="#door_location-input"/>'
          '<input semantic="OUTPUT" source="#door_location-output"/>'
          '<input semantic="INTERPOLATION" source="#door_location-interpolation"/></sampler>',
          '      <channel source="#door_location-sampler" target="door/location"/>',
          "    </animation>",
          "  </library_animations>",
          "  <library_visual_scenes>",
          '    <visual_scene id="Scene" name="Scene">']
    L += nodes
    L += ["    </visual_scene>", "  </library_visual_scenes>",
          '  <scene><instance_visual_scene url="#Scene"/></scene>', "</COLLADA>"]
    with open(os.path.join(outdir, "cupboard.dae"), "w") as f:
        f.write("\n".join(L) + "\n")


# ------------------------------------------------------------------------------------------
# Checks
# ------------------------------------------------------------------------------------------
class Box3:
    """An oriented box in the world: centre, axes (unit columns), half extents, tags."""
    __slots__ = ("c", "ax", "h", "lo", "hi", "link", "name", "role")

    def __init__(self, c, ax, h, link, name, role):
        self.c, self.ax, self.h, self.link, self.name, self.role = c, ax, h, link, name, role
        ext = [sum(abs(ax[i][k]) * h[i] for i in range(3)) for k in range(3)]
        self.lo = tuple(c[k] - ext[k] for k in range(3))
        self.hi = tuple(c[k] + ext[k] for k in range(3))


def link_poses(m, q):
    pose = {"world": Tf()}
    for j in m.joints:  # joints are added parent-first
        pose[j.child] = pose[j.parent] * j.origin() * j.motion(q.get(j.name, 0.0))
    return pose


def state_q(m, p):
    """Joint positions for articulation values p (object name -> p in [0,1])."""
    q = {}
    for o in m.objects:
        j = m.joint(o.joint)
        q[j.name] = j.lower + p.get(o.name, 0.0) * (j.upper - j.lower)
    return q


def world_boxes(m, p, links=None):
    pose = link_poses(m, state_q(m, p))
    out = []
    for link in m.links:
        if links is not None and link.name not in links:
            continue
        X = pose[link.name]
        for s in link.shapes:
            Xs = X * Tf(rot_rpy(*s.rpy), s.center)
            ax = tuple(tuple(Xs.R[k][i] for k in range(3)) for i in range(3))
            out.append(Box3(Xs.t, ax, vmul(s.size, 0.5), link.name, s.name, s.role))
    return out


def aabb_overlap(a, b, margin):
    return all(a.lo[k] - margin <= b.hi[k] + margin and b.lo[k] - margin <= a.hi[k] + margin
               for k in range(3))


def obb_overlap(a, b, margin):
    """Separating axis test (Ericson, RTCD 4.4.1) with both boxes grown by margin."""
    ha = [v + margin for v in a.h]
    hb = [v + margin for v in b.h]
    R = [[dot(a.ax[i], b.ax[j]) for j in range(3)] for i in range(3)]
    AR = [[abs(R[i][j]) + 1e-9 for j in range(3)] for i in range(3)]
    tv = vsub(b.c, a.c)
    t = [dot(tv, a.ax[i]) for i in range(3)]
    for i in range(3):
        if abs(t[i]) > ha[i] + sum(hb[j] * AR[i][j] for j in range(3)):
            return False
    for j in range(3):
        if abs(sum(t[i] * R[i][j] for i in range(3))) > sum(ha[i] * AR[i][j]
                                                            for i in range(3)) + hb[j]:
            return False
    for i in range(3):
        i1, i2 = (i + 1) % 3, (i + 2) % 3
        for j in range(3):
            j1, j2 = (j + 1) % 3, (j + 2) % 3
            ra = ha[i1] * AR[i2][j] + ha[i2] * AR[i1][j]
            rb = hb[j1] * AR[i][j2] + hb[j2] * AR[i][j1]
            if abs(t[i2] * R[i1][j] - t[i1] * R[i2][j]) > ra + rb:
                return False
    return True


def boxes_collide(A, B, margin):
    for a in A:
        for b in B:
            if a.link != b.link and aabb_overlap(a, b, margin) and obb_overlap(a, b, margin):
                return (a, b)
    return None


class BVH:
    def __init__(self, boxes):
        self.nodes = []  # (lo, hi, left, right, leaf boxes or None)
        self.root = self._build(list(boxes))

    def _build(self, boxes):
        lo = tuple(min(b.lo[k] for b in boxes) for k in range(3))
        hi = tuple(max(b.hi[k] for b in boxes) for k in range(3))
        idx = len(self.nodes)
        self.nodes.append(None)
        if len(boxes) <= 4:
            self.nodes[idx] = (lo, hi, -1, -1, boxes)
            return idx
        axis = max(range(3), key=lambda k: hi[k] - lo[k])
        boxes.sort(key=lambda b: b.lo[axis] + b.hi[axis])
        mid = len(boxes) // 2
        left = self._build(boxes[:mid])
        right = self._build(boxes[mid:])
        self.nodes[idx] = (lo, hi, left, right, None)
        return idx

    def blocked(self, o, d, tmax):
        """True if the segment o + t d, t in (0, tmax), hits any box."""
        inv = tuple(1.0 / v if abs(v) > 1e-15 else 1e15 for v in d)
        stack = [self.root]
        while stack:
            lo, hi, l, r, leaf = self.nodes[stack.pop()]
            t0, t1 = 1e-7, tmax
            ok = True
            for k in range(3):
                a, b = (lo[k] - o[k]) * inv[k], (hi[k] - o[k]) * inv[k]
                if a > b:
                    a, b = b, a
                if a > t0:
                    t0 = a
                if b < t1:
                    t1 = b
                if t0 > t1:
                    ok = False
                    break
            if not ok:
                continue
            if leaf is None:
                stack.append(l)
                stack.append(r)
                continue
            for bx in leaf:
                if ray_obb(o, d, bx, tmax):
                    return True
        return False


def ray_obb(o, d, b, tmax):
    p = vsub(b.c, o)
    t0, t1 = 1e-7, tmax
    for i in range(3):
        e, f, h = dot(b.ax[i], p), dot(b.ax[i], d), b.h[i]
        if abs(f) > 1e-12:
            a, c = (e - h) / f, (e + h) / f
            if a > c:
                a, c = c, a
            t0, t1 = max(t0, a), min(t1, c)
            if t0 > t1:
                return False
        elif abs(e) > h:
            return False
    return True


def roi_points(m, r, pose, step):
    X = pose[r.link]
    nx = max(2, int(round(r.size[0] / step)) + 1)
    ny = max(2, int(round(r.size[1] / step)) + 1)
    pts = []
    for i in range(nx):
        for j in range(ny):
            lp = (r.center[0] - r.size[0] / 2 + r.size[0] * i / (nx - 1),
                  r.center[1] - r.size[1] / 2 + r.size[1] * j / (ny - 1), r.center[2] + 0.0005)
            pts.append(X.apply(lp))
    return pts


def camera_points(m, boxes, step):
    """Feasible camera positions: on the reachable planes, base >= footprint from obstacles."""
    obst = [b for b in boxes if b.role != "floor" and b.hi[2] >= 0.02 and b.lo[2] <= 1.8]
    out = []
    for r in m.reachable:
        (x0, y0), (x1, y1) = r["min"], r["max"]
        hs = [r["height"]] if "height" in r else list(r["height_range"])
        nx, ny = int((x1 - x0) / step), int((y1 - y0) / step)
        for i in range(nx + 1):
            for j in range(ny + 1):
                x, y = x0 + (i + 0.5) * (x1 - x0) / (nx + 1), y0 + (j + 0.5) * (y1 - y0) / (ny + 1)
                if all(max(b.lo[0] - x, 0, x - b.hi[0]) ** 2 + max(b.lo[1] - y, 0, y - b.hi[1]) ** 2
                       >= 0.3 ** 2 for b in obst):
                    out += [(x, y, h) for h in hs]
    return out


def visible_fraction(bvh, pts, cams, far):
    seen, pairs = 0, 0
    for p in pts:
        hit = False
        for c in cams:
            d = vsub(c, p)
            L = norm(d)
            if L > far:
                continue
            if not bvh.blocked(p, vmul(d, 1.0 / L), L):
                pairs += 1
                hit = True
                break
        seen += hit
    return seen / max(1, len(pts)), pairs


def gap_points(box, step=0.015):
    """Points in the 2 mm gap around a closed front panel: loops on its front, middle and back."""
    th = min(range(3), key=lambda i: box.h[i])
    u, v = [i for i in range(3) if i != th]
    out = []
    for w in (-box.h[th], 0.0, box.h[th]):
        hu, hv = box.h[u] + GAP / 2, box.h[v] + GAP / 2
        per = 4 * (hu + hv)
        n = max(8, int(per / step))
        for k in range(n):
            s = per * k / n
            if s < 2 * hu:
                a, b = -hu + s, -hv
            elif s < 2 * hu + 2 * hv:
                a, b = hu, -hv + (s - 2 * hu)
            elif s < 4 * hu + 2 * hv:
                a, b = hu - (s - 2 * hu - 2 * hv), hv
            else:
                a, b = -hu, hv - (s - 4 * hu - 2 * hv)
            loc = [0.0, 0.0, 0.0]
            loc[th], loc[u], loc[v] = w, a, b
            out.append(vadd(box.c, vadd(vadd(vmul(box.ax[0], loc[0]), vmul(box.ax[1], loc[1])),
                                        vmul(box.ax[2], loc[2]))))
    return out


def check(m, report):
    errors = []
    t_links = {o.name: m.joint(o.joint).child for o in m.objects}
    moving_links = set(t_links.values())
    closed = world_boxes(m, {})
    # 1. closed parts keep >= 1.8 mm from everything else
    mov = [b for b in closed if b.link in moving_links]
    for a in mov:
        for b in closed:
            if b.link == a.link or (b.link in moving_links and b.link < a.link):
                continue
            if aabb_overlap(a, b, 0.0009) and obb_overlap(a, b, 0.0009):
                errors.append("closed: %s/%s within 1.8 mm of %s/%s" % (a.link, a.name, b.link,
                                                                           b.name))
    # 2. each object opens fully (others closed) without touching anything; outward motion
    for o in m.objects:
        link = t_links[o.name]
        others = [b for b in closed if b.link != link]
        c0 = None
        for k in range(21):
            p = k / 20
            mine = world_boxes(m, {o.name: p}, links={link})
            hit = boxes_collide(mine, others, 0.0002)
            if hit:
                errors.append("%s at p=%.2f touches %s/%s" % (o.name, p, hit[1].link,
                                                             hit[1].name))
                break
            cen = mine[0].c
            if k == 0:
                c0 = cen
        n = o.front_normal
        disp = vsub(cen, c0)
        if o.kind == "sliding_door":
            if norm(disp) < 0.3:
                errors.append("%s: slides only %.3f m" % (o.name, norm(disp)))
        elif dot(disp, n) <= 0.05:
            errors.append("%s: does not open outwards (%.3f m)" % (o.name, dot(disp, n)))
    # 3. blocking pairs
    blocks = []
    grid = (0.25, 0.5, 0.75, 1.0)
    for i, a in enumerate(m.objects):
        for b in m.objects[i + 1:]:
            la, lb = t_links[a.name], t_links[b.name]
            first = None
            for pa in grid:
                for pb in grid:
                    bx = world_boxes(m, {a.name: pa, b.name: pb}, links={la, lb})
                    A = [x for x in bx if x.link == la]
                    B = [x for x in bx if x.link == lb]
                    if boxes_collide(A, B, 0.0):
                        first = (pa, pb)
                        break
                if first:
                    break
            if first:
                blocks.append((a.name, b.name, first))
    names = {(a, b) for a, b, _ in blocks} | {(b, a) for a, b, _ in blocks}
    for a, b in m.required_blocks:
        if (a, b) not in names:
            errors.append("required blocking pair %s / %s does not block" % (a, b))
    report["blocks"] = blocks
    # 4. initial pose
    x, y, _ = m.initial_pose
    for b in closed:
        if b.role != "floor" and b.hi[2] >= 0.02 and b.lo[2] <= 1.8:
            if max(b.lo[0] - x, 0, x - b.hi[0]) ** 2 + max(b.lo[1] - y, 0, y - b.hi[1]) ** 2 < 0.09:
                errors.append("initial pose within 0.3 m of %s/%s" % (b.link, b.name))
    # 5. ROI visibility: hidden while closed, visible once opened; gap rays
    bvh_closed = BVH(closed)
    cams_closed = camera_points(m, closed, 0.3)
    report["cameras"] = len(cams_closed)
    pose0 = link_poses(m, state_q(m, {}))
    roi_rows = []
    nonwall = [b for b in closed if b.role != "wall"]
    bvh_nowall = BVH(nonwall)
    for r in m.rois:
        pts = roi_points(m, r, pose0, 0.08)
        f_closed, _ = visible_fraction(bvh_closed, pts, cams_closed, m.far)
        if r.reveal:
            if f_closed > 0:
                errors.append("ROI %s visible while closed (%.0f%% of samples)" %
                              (r.name, 100 * f_closed))
            # gap rays: from ROI samples through every gap of the container's fronts
            fronts = [b for b in closed if any((b.link, b.name) == f for o in m.objects
                                               if o.container == m.obj(r.reveal[0]).container
                                               for f in o.fronts)]
            gps = [g for fb in fronts for g in gap_points(fb, 0.03)]
            leaks = 0
            for p in roi_points(m, r, pose0, 0.08):
                for g in gps:
                    d = vsub(g, p)
                    L = norm(d)
                    d = vmul(d, 1.0 / L)
                    if d[2] < 0:
                        continue  # heads for the floor
                    if not bvh_nowall.blocked(p, d, L + 0.5):
                        leaks += 1
            if leaks:
                errors.append("ROI %s: %d rays escape through gaps" % (r.name, leaks))
            pts_open = {o: 1.0 for o in r.reveal}
            opened = world_boxes(m, pts_open)
            pose1 = link_poses(m, state_q(m, pts_open))
            f_open, _ = visible_fraction(BVH(opened), roi_points(m, r, pose1, 0.08),
                                         camera_points(m, opened, 0.3), m.far)
            roi_rows.append((r.name, f_closed, f_open, len(gps)))
            if f_open < 0.5:
                errors.append("ROI %s: only %.0f%% visible when opened" % (r.name, 100 * f_open))
        else:
            roi_rows.append((r.name, f_closed, None, 0))
            if f_closed < 0.5:
                errors.append("plain-view ROI %s only %.0f%% visible" % (r.name, 100 * f_closed))
    report["rois"] = roi_rows
    # 6. opening one object reveals no ROI of another compartment in the same carcass
    cont = {o.name: o.container for o in m.objects}
    n_same = 0
    for o in m.objects:
        others = [r for r in m.rois if r.reveal and o.name not in r.reveal and
                  cont[r.reveal[0]] == o.container]
        if not others:
            continue
        opened = world_boxes(m, {o.name: 1.0})
        bvh, cams = BVH(opened), camera_points(m, opened, 0.3)
        pose1 = link_poses(m, state_q(m, {o.name: 1.0}))
        for r in others:
            n_same += 1
            f, _ = visible_fraction(bvh, roi_points(m, r, pose1, 0.08), cams, m.far)
            if f > 0:
                errors.append("opening %s reveals %s (%.0f%%)" % (o.name, r.name, 100 * f))
    report["same_container_pairs"] = n_same
    return errors


def stats(m):
    tris = sum(12 for l in m.links for s in l.shapes if s.kind == "box")
    cyl = sum(1 for l in m.links for s in l.shapes if s.kind == "cylinder")
    area = sum(r.size[0] * r.size[1] for r in m.rois)
    return dict(links=len(m.links), joints=len(m.joints), objects=len(m.objects),
                rois=len(m.rois), shapes=sum(len(l.shapes) for l in m.links), box_tris=tris,
                cylinders=cyl, roi_area_m2=area)


def tables(m):
    """Markdown tables of a world's articulated objects and ROIs (for worlds/README.md)."""
    out = ["| object | kind | joint | type | range | cost (fixed + per unit) | reveals |",
           "|---|---|---|---|---|---|---|"]
    for o in m.objects:
        j = m.joint(o.joint)
        unit = "rad" if j.type == "revolute" else "m"
        rev = [r.name for r in m.rois if o.name in r.reveal]
        out.append("| %s | %s | %s | %s | %s..%s %s | %s + %s | %s |" % (
            o.name, o.kind, j.name, j.type, fmt(j.lower), fmt(j.upper), unit, fmt(o.cost[0]),
            fmt(o.cost[1]), ", ".join(rev) or "-"))
    out += ["", "| ROI | link | where | size (m) | inside |", "|---|---|---|---|---|"]
    for r in m.rois:
        out.append("| %s | %s | %s | %s x %s | %s |" % (r.name, r.link, r.where, fmt(r.size[0]),
                                                       fmt(r.size[1]),
                                                       ", ".join(r.reveal) or "plain view"))
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--no-check", action="store_true")
    ap.add_argument("--check-only", action="store_true")
    ap.add_argument("--world", action="append", help="only these worlds")
    ap.add_argument("--tables", action="store_true", help="print README tables and exit")
    args = ap.parse_args()
    builders = [("cupboard", build_cupboard), ("kitchen", build_kitchen),
                ("office", build_office)]
    ok = True
    for name, fn in builders:
        if args.world and name not in args.world:
            continue
        m = fn()
        if args.tables:
            print("## %s\n\n%s\n" % (name, tables(m)))
            continue
        if not args.check_only:
            d = os.path.join(WORLDS, name)
            os.makedirs(d, exist_ok=True)
            write_urdf(m, os.path.join(d, name + ".urdf"))
            write_yaml(m, os.path.join(d, name + ".yaml"), name + ".urdf")
            if name == "cupboard":
                write_compat(m, os.path.join(WORLDS, "compat_cupboard"))
        st = stats(m)
        print("%s: %s" % (name, ", ".join("%s=%s" % (k, fmt(v) if isinstance(v, float) else v)
                                          for k, v in st.items())))
        if args.no_check:
            continue
        report = {}
        errs = check(m, report)
        print("  feasible camera samples (closed): %d" % report["cameras"])
        print("  (object, neighbouring-compartment ROI) pairs checked hidden: %d" %
              report["same_container_pairs"])
        for a, b, pp in report["blocks"]:
            print("  blocking pair: %s / %s (first at p=%.2f, %.2f)" % (a, b, pp[0], pp[1]))
        for rn, fc, fo, ng in report["rois"]:
            if fo is None:
                print("  ROI %-28s plain view: %.0f%% of samples visible" % (rn, 100 * fc))
            else:
                print("  ROI %-28s closed: %.0f%% visible, %d gap points, 0 leaks required; "
                      "opened: %.0f%% visible" % (rn, 100 * fc, ng, 100 * fo))
        for e in errs:
            print("  ERROR: " + e)
        ok = ok and not errs
    if args.no_check or args.tables:
        return 0
    print("all checks passed" if ok else "CHECKS FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
