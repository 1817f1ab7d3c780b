#!/usr/bin/env python3
"""Generate Gauntlet's bundled worlds: assets/worlds/NAME.xml and NAME.yaml.

Each world is a standalone MJCF file holding only an <asset> and a <worldbody>
section (the harness composes it with a platform and its own compiler and
option sections) and a YAML sidecar with bounds, zones and routes.

Rules every world follows (tests/assets/worlds_test.cpp checks them):
- Static geometry only: geoms directly in the worldbody, no joints, no meshes,
  so physics, mj_ray, the Embree LiDAR and the renderer see the same surfaces.
- Every name starts with "NAME_"; materials are named by surface kind.
- Orientations are quaternions, never Euler angles, so the files read the same
  under any <compiler angle=...> the harness chooses.
- MuJoCo maps a 2D texture on a box through the box's local x and y, so a
  textured vertical face is a box rotated to put its local z along the face
  normal (see Face below).
- Route waypoints are [x, y, z_floor, speed]; straight segments between them
  keep at least 0.5 m between a 0.6 m wide platform and any geometry.

Standard library only, deterministic: running it again reproduces the
committed files byte for byte. `--check` compares instead of writing.
"""

import argparse
import math
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT_DIR = ROOT / "assets" / "worlds"

ALL_PLATFORMS = ["ugv", "quadruped", "handheld", "quadrotor"]
LEGGED_AND_AIR = ["quadruped", "handheld", "quadrotor"]

# Friction (sliding, torsional, rolling) by role.
FRICTION_FLOOR = (1.0, 0.005, 0.0001)
FRICTION_WALL = (0.8, 0.005, 0.0001)
FRICTION_FURNITURE = (0.6, 0.005, 0.0001)


def fmt(value):
    """Format a number with at most 6 decimals and no trailing zeros."""
    if isinstance(value, bool):
        raise TypeError("bool is not a number here")
    if isinstance(value, int):
        return str(value)
    r = round(float(value), 6)
    s = f"{r:.6f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def fvec(values):
    return " ".join(fmt(v) for v in values)


def qmul(a, b):
    """Hamilton product of quaternions (w, x, y, z)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def qyaw(psi):
    return (math.cos(psi / 2), 0.0, 0.0, math.sin(psi / 2))


class Face:
    """Which world axis a box's textured faces (its local +-z faces) point along.

    Z: identity (floors, ceilings, table tops).
    Y: local (x, y, z) = world (x, z, -y): walls running along x.
    X: local (x, y, z) = world (y, z, x): walls running along y.
    MuJoCo normalises the quaternions, so "1 1 0 0" is a 90 degree turn.
    """
    Z = "z"
    Y = "y"
    X = "x"


QUAT_FACE = {Face.Z: None, Face.Y: (1, 1, 0, 0), Face.X: (1, 1, 1, 1)}
QUAT_FACE_UNIT = {Face.Z: (1.0, 0.0, 0.0, 0.0),
                  Face.Y: (math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0)}


class Rng:
    """SplitMix64: the same numbers on every Python version and platform."""

    MASK = (1 << 64) - 1

    def __init__(self, seed):
        self.state = seed & self.MASK

    def next_u64(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & self.MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & self.MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & self.MASK
        return z ^ (z >> 31)

    def uniform(self, lo, hi):
        return lo + (hi - lo) * (self.next_u64() >> 11) / float(1 << 53)


class World:
    """Accumulates one world's MJCF and sidecar content."""

    def __init__(self, name, description, areas):
        self.name = name
        self.description = description
        self.areas = areas  # lines for the header comment
        self.textures = []
        self.materials = {}
        self.material_order = []
        self.body = []
        self.names = {}
        self.geom_count = 0
        self.light_count = 0
        self.bounds = None
        self.zones = []
        self.routes = []

    # ---- assets
    def _unique(self, name, namespace):
        """Reserve a name; MuJoCo keeps one namespace per element type."""
        taken = self.names.setdefault(namespace, set())
        if name in taken:
            raise ValueError(f"duplicate {namespace} name {name}")
        taken.add(name)
        return name

    def texture(self, kind, builtin, rgb1, rgb2=None, mark=None, markrgb=None,
                random=None, size=128, textype="2d"):
        name = self._unique(f"{self.name}_{kind}_tex", "texture")
        attrs = [("name", name), ("type", textype), ("builtin", builtin),
                 ("rgb1", fvec(rgb1))]
        if rgb2 is not None:
            attrs.append(("rgb2", fvec(rgb2)))
        if mark is not None:
            attrs.append(("mark", mark))
        if markrgb is not None:
            attrs.append(("markrgb", fvec(markrgb)))
        if random is not None:
            attrs.append(("random", fmt(random)))
        attrs += [("width", str(size)), ("height", str(size))]
        self.textures.append(attrs)
        return name

    def material(self, kind, rgba, friction, texture=None, tile_m=None,
                 specular=0.1, shininess=0.1):
        """A material; tile_m is the size of one texture tile in metres."""
        name = self._unique(f"{self.name}_{kind}", "material")
        attrs = [("name", name)]
        if texture is not None:
            rep = 1.0 / tile_m
            attrs += [("texture", texture), ("texrepeat", fvec((rep, rep))),
                      ("texuniform", "true")]
        attrs += [("rgba", fvec(rgba)), ("specular", fmt(specular)),
                  ("shininess", fmt(shininess))]
        self.materials[kind] = (attrs, friction)
        self.material_order.append(kind)
        return kind

    # ---- worldbody
    def comment(self, text):
        assert "--" not in text
        self.body.append(f"    <!-- {text} -->")

    def _geom(self, label, kind, gtype, pos, size, quat=None):
        if kind not in self.materials:
            raise KeyError(f"{self.name}: unknown material {kind}")
        name = self._unique(f"{self.name}_{label}", "geom")
        friction = self.materials[kind][1]
        parts = [f'name="{name}"', f'type="{gtype}"', f'pos="{fvec(pos)}"']
        if quat is not None:
            parts.append(f'quat="{fvec(quat)}"')
        parts += [f'size="{fvec(size)}"', f'material="{self.name}_{kind}"',
                  f'friction="{fvec(friction)}"']
        self.body.append("    <geom " + " ".join(parts) + "/>")
        self.geom_count += 1

    def box(self, label, kind, lo, hi, face=Face.Z):
        """Axis-aligned box from corner lo to corner hi (world metres)."""
        c = [(a + b) / 2 for a, b in zip(lo, hi)]
        h = [(b - a) / 2 for a, b in zip(lo, hi)]
        if min(h) <= 0:
            raise ValueError(f"{self.name}_{label}: empty box {lo} {hi}")
        if face == Face.Z:
            size = h
        elif face == Face.Y:
            size = (h[0], h[2], h[1])
        else:
            size = (h[1], h[2], h[0])
        self._geom(label, kind, "box", c, size, QUAT_FACE[face])

    def yawed_box(self, label, kind, center, half_along, half_across, z0, z1,
                  psi, face):
        """Box turned by yaw psi (rad): along-track, cross-track, vertical halves."""
        q = qmul(qyaw(psi), QUAT_FACE_UNIT[face])
        hz = (z1 - z0) / 2
        if face == Face.Z:
            size = (half_along, half_across, hz)
        else:
            size = (half_along, hz, half_across)
        self._geom(label, kind, "box", (center[0], center[1], (z0 + z1) / 2),
                   size, q)

    def cylinder(self, label, kind, x, y, z0, z1, r):
        self._geom(label, kind, "cylinder", (x, y, (z0 + z1) / 2),
                   (r, (z1 - z0) / 2))

    def sphere(self, label, kind, center, r):
        self._geom(label, kind, "sphere", center, (r,))

    def ellipsoid(self, label, kind, center, radii):
        self._geom(label, kind, "ellipsoid", center, radii)

    def light(self, pos, direction, diffuse, directional=False,
              attenuation=None):
        name = self._unique(f"{self.name}_light_{self.light_count}", "light")
        self.light_count += 1
        parts = [f'name="{name}"', f'pos="{fvec(pos)}"',
                 f'dir="{fvec(direction)}"',
                 f'directional="{"true" if directional else "false"}"',
                 f'diffuse="{fvec((diffuse, diffuse, diffuse))}"',
                 'specular="0.1 0.1 0.1"', 'castshadow="false"']
        if attenuation is not None:
            parts.append(f'attenuation="{fvec(attenuation)}"')
        self.body.append("    <light " + " ".join(parts) + "/>")

    # ---- sidecar
    def zone(self, name, lo, hi, description):
        self.zones.append((name, lo, hi, description))

    def route(self, name, description, closed, platforms, waypoints):
        self.routes.append((name, description, closed, platforms, waypoints))

    # ---- output
    def xml(self):
        out = ["<!--", f"  {self.name}: {self.description}", ""]
        out += [f"  {line}" if line else "" for line in self.areas]
        out += ["",
                "  Static geometry only (no joints, no meshes): physics, rays and",
                "  renders see the same boxes, cylinders, spheres and ellipsoids.",
                "  Builtin textures with random marks are drawn with rand(): seed it",
                "  (std::srand) before mj_loadXML for byte-identical images.",
                "  Generated by scripts/gen_worlds.py; edit the script, not this file.",
                "-->",
                f'<mujoco model="{self.name}">',
                "  <asset>"]
        for attrs in self.textures:
            out.append("    <texture " + " ".join(f'{k}="{v}"' for k, v in attrs) + "/>")
        for kind in self.material_order:
            attrs = self.materials[kind][0]
            out.append("    <material " + " ".join(f'{k}="{v}"' for k, v in attrs) + "/>")
        out.append("  </asset>")
        out.append("  <worldbody>")
        out += self.body
        out.append("  </worldbody>")
        out.append("</mujoco>")
        for line in out:
            assert "--" not in line.replace("<!--", "").replace("-->", ""), line
        return "\n".join(out) + "\n"

    def yaml(self):
        lo, hi = self.bounds
        out = ["# Generated by scripts/gen_worlds.py; edit the script, not this file.",
               f"world: {self.name}",
               f'description: "{self.description}"',
               f"bounds: {{min: [{fmt_list(lo)}], max: [{fmt_list(hi)}]}}",
               "zones:"]
        for name, zlo, zhi, desc in self.zones:
            out.append(f"  - {{name: {name}, min: [{fmt_list(zlo)}], "
                       f"max: [{fmt_list(zhi)}], description: \"{desc}\"}}")
        out.append("routes:")
        for name, desc, closed, platforms, waypoints in self.routes:
            out += [f"  - name: {name}",
                    f'    description: "{desc}"',
                    f"    closed: {'true' if closed else 'false'}",
                    f"    platforms: [{', '.join(platforms)}]",
                    "    waypoints:"]
            for wp in waypoints:
                out.append(f"      - [{fmt_list(wp)}]")
        for line in out:
            assert "\\" not in line
        return "\n".join(out) + "\n"


def fmt_list(values):
    return ", ".join(fmt(v) for v in values)


def route_length(waypoints, closed):
    pts = list(waypoints) + ([waypoints[0]] if closed else [])
    return sum(math.dist(a[:3], b[:3]) for a, b in zip(pts, pts[1:]))


# --------------------------------------------------------------------------
# calibration_box


def calibration_box():
    w = World("calibration_box",
              "Empty 10 m x 6 m x 3 m room centred at the origin for sensor-model checks in closed-form geometry.",
              ["Inner faces exactly at x = +-5, y = +-3, floor top z = 0, ceiling bottom",
               "z = 3; walls, floor and ceiling are 0.2 m thick outside these faces.",
               "Visually trackable: walls (checker target with random marks) and floor.",
               "Textureless: ceiling (plain)."])
    t_check = w.texture("target", "checker", (0.92, 0.92, 0.92), (0.12, 0.12, 0.12),
                        mark="random", markrgb=(0.55, 0.1, 0.1), random=0.04, size=128)
    t_floor = w.texture("concrete", "flat", (0.55, 0.55, 0.52), mark="random",
                        markrgb=(0.2, 0.2, 0.2), random=0.12, size=128)
    w.material("target", (1, 1, 1, 1), FRICTION_WALL, t_check, tile_m=1.0)
    w.material("concrete", (1, 1, 1, 1), FRICTION_FLOOR, t_floor, tile_m=3.0)
    w.material("drywall", (0.9, 0.9, 0.88, 1), FRICTION_WALL)

    w.comment("Floor and ceiling: top of the floor at z = 0, ceiling bottom at z = 3")
    w.box("floor", "concrete", (-5.2, -3.2, -0.2), (5.2, 3.2, 0.0))
    w.box("ceiling", "drywall", (-5.2, -3.2, 3.0), (5.2, 3.2, 3.2))
    w.comment("Walls: inner faces at x = +-5 and y = +-3")
    w.box("wall_east", "target", (5.0, -3.2, -0.2), (5.2, 3.2, 3.2), Face.X)
    w.box("wall_west", "target", (-5.2, -3.2, -0.2), (-5.0, 3.2, 3.2), Face.X)
    w.box("wall_north", "target", (-5.2, 3.0, -0.2), (5.2, 3.2, 3.2), Face.Y)
    w.box("wall_south", "target", (-5.2, -3.2, -0.2), (5.2, -3.0, 3.2), Face.Y)
    w.light((0, 0, 2.9), (0, 0, -1), 0.6)
    w.light((0, 0, 10), (0.3, 0.2, -1), 0.3, directional=True)

    w.bounds = ((-5, -3, -0.5), (5, 3, 3.5))
    w.zone("room", (-5, -3, 0), (5, 3, 3), "the whole interior of the room")
    w.route("center_hold", "a single point at the origin: the platform holds station",
            False, ALL_PLATFORMS, [(0, 0, 0, 0.5)])
    n = 24
    circle = []
    for i in range(n):
        a = 2 * math.pi * i / n
        circle.append((2 * math.cos(a), 2 * math.sin(a), 0, 1.0))
    w.route("circle", "counter-clockwise circle of radius 2 m about the origin (24-gon)",
            True, ALL_PLATFORMS, circle)
    w.route("line_x", "straight line along x from -3.5 m to 3.5 m through the origin",
            False, ALL_PLATFORMS, [(-3.5, 0, 0, 1.0), (3.5, 0, 0, 1.0)])
    return w


# --------------------------------------------------------------------------
# long_corridor


def long_corridor(textured=False):
    """The corridor; `textured` gives its middle textured walls and floor on
    the same geometry: degenerate along x for the LiDAR, not for a camera."""
    length = 320.0
    half_w = 1.2
    if textured:
        w = World("long_corridor_textured",
                  "The 320 m long_corridor with the same geometry, its middle walls and floor textured: featureless along x for a LiDAR, trackable for a camera.",
                  ["Axis along +x from x = 0 (start wall) to x = 320 (end wall); inner faces",
                   "at y = +-1.2, floor top z = 0, ceiling bottom z = 3.",
                   "Geometry identical to long_corridor: smooth walls between a furnished",
                   "start area (x 0..12) and end area (x 308..320), degenerate along x for",
                   "LiDAR in the corridor x 12..308.",
                   "Visually trackable everywhere: the corridor's walls are stained plaster",
                   "and its floor speckled concrete (random marks repeating every 4 m on the",
                   "walls, 6 m on the floor); only the ceiling is plain."])
    else:
        w = World("long_corridor",
                  "A 320 m straight corridor, 2.4 m wide and 3 m high, with smooth featureless walls between a furnished start area and a closed end.",
                  ["Axis along +x from x = 0 (start wall) to x = 320 (end wall); inner faces",
                   "at y = +-1.2, floor top z = 0, ceiling bottom z = 3.",
                   "Visually trackable: start area (x 0..12) and end area (x 308..320):",
                   "textured walls, floor and posters, a few pieces of furniture.",
                   "Textureless: the corridor x 12..308 (plain walls, floor and ceiling,",
                   "nothing on the walls): degenerate along x for LiDAR and camera."])
    t_wall = w.texture("brick", "checker", (0.62, 0.36, 0.28), (0.5, 0.28, 0.22),
                       mark="random", markrgb=(0.9, 0.85, 0.8), random=0.08)
    t_tile = w.texture("tile", "checker", (0.75, 0.75, 0.72), (0.45, 0.45, 0.45),
                       mark="random", markrgb=(0.1, 0.1, 0.1), random=0.06)
    t_poster = w.texture("poster", "checker", (0.1, 0.3, 0.7), (0.95, 0.8, 0.2),
                         mark="random", markrgb=(0.9, 0.1, 0.1), random=0.15, size=64)
    w.material("brick", (1, 1, 1, 1), FRICTION_WALL, t_wall, tile_m=1.0)
    w.material("tile", (1, 1, 1, 1), FRICTION_FLOOR, t_tile, tile_m=1.2)
    w.material("poster", (1, 1, 1, 1), FRICTION_WALL, t_poster, tile_m=0.8)
    if textured:
        t_plaster = w.texture("plaster", "flat", (0.7, 0.68, 0.62), mark="random",
                              markrgb=(0.3, 0.28, 0.25), random=0.12, size=256)
        t_concrete = w.texture("concrete", "flat", (0.58, 0.58, 0.55), mark="random",
                               markrgb=(0.25, 0.25, 0.24), random=0.12, size=256)
        w.material("drywall", (1, 1, 1, 1), FRICTION_WALL, t_plaster, tile_m=4.0)
        w.material("concrete", (1, 1, 1, 1), FRICTION_FLOOR, t_concrete, tile_m=6.0)
    else:
        w.material("drywall", (0.86, 0.86, 0.84, 1), FRICTION_WALL)
        w.material("concrete", (0.6, 0.6, 0.58, 1), FRICTION_FLOOR)
    w.material("ceiling", (0.92, 0.92, 0.92, 1), FRICTION_WALL)
    w.material("metal", (0.55, 0.57, 0.6, 1), FRICTION_FURNITURE, specular=0.5, shininess=0.5)
    w.material("red_metal", (0.75, 0.08, 0.06, 1), FRICTION_FURNITURE, specular=0.5, shininess=0.5)
    w.material("wood", (0.55, 0.38, 0.22, 1), FRICTION_FURNITURE)

    t = 0.2
    w.comment("Floor: textured in the start and end areas, plain in between")
    w.box("floor_start", "tile", (-t, -half_w - t, -t), (12, half_w + t, 0))
    w.box("floor_middle", "concrete", (12, -half_w - t, -t), (308, half_w + t, 0))
    w.box("floor_end", "tile", (308, -half_w - t, -t), (length + t, half_w + t, 0))
    w.box("ceiling", "ceiling", (-t, -half_w - t, 3), (length + t, half_w + t, 3 + t))
    w.comment("Side walls: inner faces at y = +-1.2")
    for side, y0, y1 in (("left", half_w, half_w + t), ("right", -half_w - t, -half_w)):
        w.box(f"wall_{side}_start", "brick", (-t, y0, -t), (12, y1, 3 + t), Face.Y)
        w.box(f"wall_{side}_middle", "drywall", (12, y0, -t), (308, y1, 3 + t), Face.Y)
        w.box(f"wall_{side}_end", "brick", (308, y0, -t), (length + t, y1, 3 + t), Face.Y)
    w.comment("End walls: inner faces at x = 0 and x = 320")
    w.box("wall_start", "brick", (-t, -half_w - t, -t), (0, half_w + t, 3 + t), Face.X)
    w.box("wall_end", "brick", (length, -half_w - t, -t), (length + t, half_w + t, 3 + t), Face.X)

    w.comment("Start area features (all within 0.3 m of a wall)")
    w.box("poster_start_0", "poster", (0, -0.6, 1.0), (0.02, 0.6, 2.2), Face.X)
    w.box("poster_start_1", "poster", (2.0, -half_w, 1.1), (3.2, -half_w + 0.02, 2.0), Face.Y)
    w.box("poster_start_2", "poster", (6.5, half_w - 0.02, 1.0), (7.5, half_w, 2.2), Face.Y)
    w.box("cabinet_start", "metal", (3.0, half_w - 0.3, 0), (4.2, half_w, 1.8))
    w.cylinder("extinguisher_start", "red_metal", 5.5, -half_w + 0.1, 0.3, 0.9, 0.09)
    w.box("door_jamb_start_0", "wood", (8.0, half_w - 0.1, 0), (8.1, half_w, 2.2))
    w.box("door_jamb_start_1", "wood", (9.1, half_w - 0.1, 0), (9.2, half_w, 2.2))
    w.box("door_head_start", "wood", (8.0, half_w - 0.1, 2.1), (9.2, half_w, 2.2))
    w.box("door_leaf_start", "wood", (8.1, half_w - 0.04, 0), (9.1, half_w, 2.1), Face.Y)
    w.box("bench_start", "wood", (9.6, -half_w, 0), (11.2, -half_w + 0.3, 0.45))
    w.comment("End area features")
    w.box("poster_end_0", "poster", (310.0, half_w - 0.02, 1.0), (311.2, half_w, 2.2), Face.Y)
    w.box("poster_end_1", "poster", (length - 0.02, -0.5, 0.8), (length, 0.7, 2.0), Face.X)
    w.box("cabinet_end", "metal", (314.0, -half_w, 0), (315.2, -half_w + 0.3, 1.6))
    w.cylinder("extinguisher_end", "red_metal", 312.5, half_w - 0.1, 0.3, 0.9, 0.09)

    w.light((0, 0, 10), (0, 0.5, -1), 0.35, directional=True)
    w.light((0, 0, 10), (0, -0.5, -1), 0.35, directional=True)
    w.light((6, 0, 2.8), (0, 0, -1), 0.3, attenuation=(1, 0.1, 0.02))
    w.light((314, 0, 2.8), (0, 0, -1), 0.3, attenuation=(1, 0.1, 0.02))

    w.bounds = ((0, -half_w, -0.5), (length, half_w, 3.5))
    w.zone("start_area", (0, -half_w, 0), (12, half_w, 3),
           "furnished, textured first 12 m")
    w.zone("corridor", (12, -half_w, 0), (308, half_w, 3),
           "the middle: smooth textured walls, degenerate along x for LiDAR only" if textured else
           "the featureless middle: plain walls, degenerate along x")
    w.zone("end_area", (308, -half_w, 0), (length, half_w, 3),
           "textured last 12 m before the end wall")
    w.route("traverse", "centreline from the start wall to the end wall at 1.5 m/s",
            False, ALL_PLATFORMS, [(1.5, 0, 0, 1.5), (length - 1.5, 0, 0, 1.5)])
    return w


# --------------------------------------------------------------------------
# open_field


def open_field():
    half = 125.0
    w = World("open_field",
              "Flat 250 m x 250 m ground with a few trees, a shed, rocks and poles more than 40 m from the centre.",
              ["Ground top at z = 0 over x, y in [-125, 125]; no object within 40 m of",
               "the origin, so LiDAR returns near the centre come from the ground only.",
               "Visually trackable: the ground (grass with random marks), rocks, shed.",
               "Textureless: the sky (a plain gradient skybox), tree trunks and poles."])
    t_grass = w.texture("grass", "flat", (0.3, 0.45, 0.18), mark="random",
                        markrgb=(0.55, 0.6, 0.3), random=0.2, size=128)
    t_rock = w.texture("rock", "flat", (0.45, 0.43, 0.4), mark="random",
                       markrgb=(0.25, 0.24, 0.22), random=0.25, size=64)
    t_wood = w.texture("wood", "checker", (0.5, 0.34, 0.2), (0.42, 0.28, 0.16),
                       mark="random", markrgb=(0.2, 0.12, 0.06), random=0.1, size=64)
    w.texture("sky", "gradient", (0.55, 0.7, 0.9), (0.92, 0.95, 1.0), size=256,
              textype="skybox")
    w.material("grass", (1, 1, 1, 1), FRICTION_FLOOR, t_grass, tile_m=4.0)
    w.material("rock", (1, 1, 1, 1), FRICTION_WALL, t_rock, tile_m=1.5)
    w.material("wood", (1, 1, 1, 1), FRICTION_WALL, t_wood, tile_m=1.0)
    w.material("bark", (0.35, 0.25, 0.15, 1), FRICTION_WALL)
    w.material("foliage", (0.16, 0.36, 0.12, 1), FRICTION_WALL)
    w.material("metal", (0.5, 0.52, 0.55, 1), FRICTION_WALL, specular=0.5, shininess=0.5)

    w.comment("Ground: a finite box with its top at z = 0")
    w.box("ground", "grass", (-half, -half, -0.5), (half, half, 0))
    w.comment("Trees: trunk cylinder and crown sphere")
    trees = [(52, 38, 0.35, 4.0, 2.2), (-60, 42, 0.3, 3.5, 1.8), (70, -35, 0.4, 5.0, 2.6),
             (-48, -55, 0.3, 3.2, 1.7), (85, 60, 0.35, 4.5, 2.4), (-90, -20, 0.4, 5.0, 2.5),
             (30, 80, 0.3, 3.8, 2.0), (-25, -95, 0.35, 4.2, 2.2)]
    for i, (x, y, r, h, crown) in enumerate(trees):
        w.cylinder(f"tree_trunk_{i}", "bark", x, y, 0, h, r)
        w.sphere(f"tree_crown_{i}", "foliage", (x, y, h + crown * 0.6), crown)
    w.comment("Shed at (-70, 60): body, roof slab, door panel")
    w.box("shed_body", "wood", (-73, 58, 0), (-67, 62, 2.5), Face.Y)
    w.box("shed_roof", "metal", (-73.4, 57.6, 2.5), (-66.6, 62.4, 2.7))
    w.box("shed_door", "metal", (-70.6, 57.96, 0), (-69.4, 58.0, 2.1), Face.Y)
    w.comment("Rocks: half-buried ellipsoids")
    rocks = [(45, -20, 1.2, 0.9, 0.7), (-55, 10, 0.8, 1.0, 0.6), (65, 12, 1.5, 1.2, 1.0),
             (-40, -38, 1.0, 0.8, 0.7), (20, -60, 2.0, 1.6, 1.2), (-15, 65, 1.3, 1.1, 0.9),
             (95, -75, 2.5, 2.0, 1.6), (-100, 80, 2.0, 1.5, 1.3)]
    for i, (x, y, a, b, c) in enumerate(rocks):
        w.ellipsoid(f"rock_{i}", "rock", (x, y, 0.1), (a, b, c))
    w.comment("A line of poles along y = -45")
    for i, x in enumerate(range(-90, 91, 30)):
        w.cylinder(f"pole_{i}", "bark", x, -45, 0, 8, 0.15)
    w.light((0, 0, 50), (0.4, 0.3, -1), 0.8, directional=True)
    w.light((0, 0, 50), (-0.3, -0.5, -1), 0.3, directional=True)

    w.bounds = ((-120, -120, -1), (120, 120, 20))
    w.zone("center", (-15, -15, -1), (15, 15, 10),
           "open ground around the origin, nothing but the ground within 40 m")
    w.zone("far_edge", (80, -120, -1), (120, 120, 20),
           "eastern strip near the edge of the ground")
    w.route("loop", "60 m x 40 m rectangle about the origin at 2.5 m/s",
            True, ALL_PLATFORMS,
            [(-30, -20, 0, 2.5), (30, -20, 0, 2.5), (30, 20, 0, 2.5), (-30, 20, 0, 2.5)])
    w.route("line", "straight line along x from -100 m to 100 m through the centre",
            False, ALL_PLATFORMS, [(-100, 0, 0, 2.0), (100, 0, 0, 2.0)])
    return w


# --------------------------------------------------------------------------
# outdoor_trail


def trail_point(s, straight=600.0, radius=100.0):
    """Point and heading on the trail at arc length s from its start.

    A stadium: the south straight from (-300, -100) to (300, -100) heading
    +x, the east semicircle about (300, 0), the north straight back, the
    west semicircle about (-300, 0); counter-clockwise.
    """
    half = straight / 2
    arc = math.pi * radius
    s %= 2 * straight + 2 * arc
    if s < straight:
        return (-half + s, -radius), 0.0
    s -= straight
    if s < arc:
        th = s / radius
        return (half + radius * math.sin(th), -radius * math.cos(th)), th
    s -= arc
    if s < straight:
        return (half - s, radius), math.pi
    s -= straight
    th = s / radius
    return (-half - radius * math.sin(th), radius * math.cos(th)), math.pi + th


def outdoor_trail():
    w = World("outdoor_trail",
              "Flat 900 m x 500 m grassland with a 1.8 km stadium-shaped trail lined by trees and rocks, for fast vehicles.",
              ["Ground top at z = 0 over x in [-450, 450], y in [-250, 250].",
               "The trail: straights along y = -100 (eastbound) and y = 100 (westbound)",
               "from x = -300 to 300, joined by semicircles of radius 100 m about",
               "(+-300, 0). Trees stand 12-30 m either side of it and rocks 10-20 m,",
               "nothing within 10 m, so a 2.5 m wide vehicle at 15 m/s keeps clear and",
               "a LiDAR sees trunks on both sides all the way round."])
    t_grass = w.texture("grass", "flat", (0.32, 0.46, 0.2), mark="random",
                        markrgb=(0.5, 0.56, 0.28), random=0.2, size=128)
    t_rock = w.texture("rock", "flat", (0.45, 0.43, 0.4), mark="random",
                       markrgb=(0.25, 0.24, 0.22), random=0.25, size=64)
    w.texture("sky", "gradient", (0.55, 0.7, 0.9), (0.92, 0.95, 1.0), size=256,
              textype="skybox")
    w.material("grass", (1, 1, 1, 1), FRICTION_FLOOR, t_grass, tile_m=4.0)
    w.material("rock", (1, 1, 1, 1), FRICTION_WALL, t_rock, tile_m=1.5)
    w.material("bark", (0.35, 0.25, 0.15, 1), FRICTION_WALL)
    w.material("foliage", (0.16, 0.36, 0.12, 1), FRICTION_WALL)

    w.comment("Ground: a finite box with its top at z = 0")
    w.box("ground", "grass", (-450, -250, -0.5), (450, 250, 0))
    rng = Rng(0x7A11)
    length = 2 * 600 + 2 * math.pi * 100
    w.comment("Trees along the trail: trunk cylinder and crown sphere, 12-30 m either side")
    k = 0
    s = 0.0
    while s < length:
        (x, y), h = trail_point(s)
        nx, ny = -math.sin(h), math.cos(h)  # left of the direction of travel
        for side in (1, -1):
            off = rng.uniform(12.0, 30.0)
            r = rng.uniform(0.25, 0.45)
            height = rng.uniform(3.0, 6.0)
            crown = rng.uniform(1.5, 2.8)
            tx, ty = x + side * off * nx, y + side * off * ny
            w.cylinder(f"tree_trunk_{k}", "bark", tx, ty, 0, height, r)
            w.sphere(f"tree_crown_{k}", "foliage", (tx, ty, height + crown * 0.6), crown)
            k += 1
        s += rng.uniform(18.0, 30.0)
    w.comment("Rocks: half-buried ellipsoids 10-20 m from the trail")
    s = 7.0
    k = 0
    while s < length:
        (x, y), h = trail_point(s)
        nx, ny = -math.sin(h), math.cos(h)
        side = 1 if rng.uniform(0, 1) < 0.5 else -1
        off = rng.uniform(10.0 + 2.5, 20.0)
        a = rng.uniform(0.6, 2.0)
        w.ellipsoid(f"rock_{k}", "rock", (x + side * off * nx, y + side * off * ny, 0.1),
                    (a, a * rng.uniform(0.6, 1.0), a * rng.uniform(0.4, 0.8)))
        k += 1
        s += rng.uniform(40.0, 70.0)
    w.light((0, 0, 80), (0.4, 0.3, -1), 0.8, directional=True)
    w.light((0, 0, 80), (-0.3, -0.5, -1), 0.3, directional=True)

    w.bounds = ((-440, -240, -1), (440, 240, 30))
    w.zone("south_straight", (-300, -110, -1), (300, -90, 10), "the eastbound straight")
    w.zone("north_straight", (-300, 90, -1), (300, 110, 10), "the westbound straight")
    points = []
    s = 0.0
    while s < length - 1e-9:
        (x, y), _ = trail_point(s)
        points.append((round(x, 3), round(y, 3), 0, 15.0))
        # 10 m apart on the straights, 5 m (about 3 degrees) on the curves
        s += 10.0 if (s % (600 + math.pi * 100)) < 600 else 5.0
    w.route("trail", "the 1.8 km stadium trail, counter-clockwise at 15 m/s",
            True, ["atv"], points)
    return w


# --------------------------------------------------------------------------
# tunnel


def rock_and_gravel(w):
    """The caves' trackable surfaces: rock walls and a gravel floor."""
    t_rock = w.texture("rock", "flat", (0.42, 0.38, 0.33), mark="random",
                       markrgb=(0.2, 0.18, 0.16), random=0.2, size=128)
    t_gravel = w.texture("gravel", "flat", (0.36, 0.34, 0.31), mark="random",
                         markrgb=(0.6, 0.58, 0.55), random=0.15, size=128)
    w.material("rock", (1, 1, 1, 1), FRICTION_WALL, t_rock, tile_m=2.0)
    w.material("gravel", (1, 1, 1, 1), FRICTION_FLOOR, t_gravel, tile_m=2.0)


class TunnelPath:
    """Centreline: 24 m straight, 75 deg left arc, 75 deg right arc (R 35 m), 50 m straight."""

    S1 = 24.0
    R = 35.0
    A = math.radians(75.0)
    S2 = 50.0

    def __init__(self):
        self.arc = self.R * self.A
        self.length = self.S1 + 2 * self.arc + self.S2
        self.p1 = (self.S1 + self.R * math.sin(self.A), self.R * (1 - math.cos(self.A)))
        self.c2 = (self.p1[0] + self.R * math.sin(self.A), self.p1[1] - self.R * math.cos(self.A))
        self.p2 = (self.c2[0], self.c2[1] + self.R)

    def at(self, s):
        """Point and heading (rad) at arc length s."""
        if s <= self.S1:
            return (s, 0.0), 0.0
        s -= self.S1
        if s <= self.arc:
            th = s / self.R
            return (self.S1 + self.R * math.sin(th), self.R * (1 - math.cos(th))), th
        s -= self.arc
        if s <= self.arc:
            th = self.A - s / self.R
            return (self.c2[0] - self.R * math.sin(th), self.c2[1] + self.R * math.cos(th)), th
        s -= self.arc
        return (self.p2[0] + s, self.p2[1]), 0.0


def tunnel():
    path = TunnelPath()
    rng = Rng(0x7A11E1)
    w = World("tunnel",
              "A 166 m cave-like S-shaped tunnel, 3 to 5 m wide and 2.8 to 4.2 m high, with rocky irregular walls and a dead end.",
              ["Open portal in a cliff at x = 0 facing an apron (x < 0); 24 m straight,",
               "a 75 deg left and a 75 deg right bend of radius 35 m, then 50 m",
               "straight to a closed end. Floor top z = 0 everywhere; walls and",
               "ceiling are 2 m box segments whose width and height step irregularly,",
               "with rocks (spheres) bulging up to 0.4 m from the walls.",
               "Visually trackable: entrance and bends (rock and gravel textures).",
               "Textureless: the deep straight (plain shotcrete walls and ceiling)."])
    rock_and_gravel(w)
    w.material("shotcrete", (0.55, 0.55, 0.53, 1), FRICTION_WALL)
    w.material("shotcrete_floor", (0.45, 0.45, 0.43, 1), FRICTION_FLOOR)
    w.material("boulder", (0.4, 0.37, 0.33, 1), FRICTION_WALL)

    deep_start = path.length - path.S2
    thick = 0.8
    ext = 0.3
    z_bot, z_top = -0.5, 5.0
    nseg = math.ceil(path.length / 2.0)
    ds = path.length / nseg

    def profile(s):
        hl = 2.0 + 0.3 * math.sin(2 * math.pi * s / 37.0) + rng.uniform(-0.12, 0.12)
        hr = 2.0 + 0.3 * math.sin(2 * math.pi * s / 23.0 + 1.0) + rng.uniform(-0.12, 0.12)
        h = 3.45 + 0.45 * math.sin(2 * math.pi * s / 29.0) + rng.uniform(-0.25, 0.25)
        return (min(2.5, max(1.55, hl)), min(2.5, max(1.55, hr)), min(4.2, max(2.8, h)))

    w.comment("Apron outside the portal and the cliff face around it")
    first = profile(0.0)
    w.box("apron", "gravel", (-16, -12, z_bot), (0, 12, 0))
    w.box("cliff_left", "rock", (-1.0, first[0], z_bot), (0, 12, 8), Face.X)
    w.box("cliff_right", "rock", (-1.0, -12, z_bot), (0, -first[1], 8), Face.X)
    w.box("cliff_top", "rock", (-1.0, -first[1], first[2]), (0, first[0], 8), Face.X)

    w.comment(f"{nseg} segments of {fmt(ds)} m: floor, ceiling, left and right wall")
    profiles = []
    rock_i = 0
    for i in range(nseg):
        s0, s1 = i * ds, (i + 1) * ds
        p0, _ = path.at(s0)
        p1, _ = path.at(s1)
        psi = math.atan2(p1[1] - p0[1], p1[0] - p0[0])
        chord = math.dist(p0, p1)
        mid = ((p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2)
        hl, hr, h = first if i == 0 else profile((s0 + s1) / 2)
        profiles.append((hl, hr, h))
        nl = (-math.sin(psi), math.cos(psi))
        deep = s0 >= deep_start
        wall_kind = "shotcrete" if deep else "rock"
        floor_kind = "shotcrete_floor" if deep else "gravel"
        off = (hl - hr) / 2
        cen = (mid[0] + nl[0] * off, mid[1] + nl[1] * off)
        half_across = (hl + hr) / 2 + thick
        a = chord / 2 + ext
        w.yawed_box(f"floor_{i}", floor_kind, cen, a, half_across, z_bot, 0, psi, Face.Z)
        w.yawed_box(f"ceiling_{i}", wall_kind, cen, a, half_across, h, z_top, psi, Face.Z)
        lc = (mid[0] + nl[0] * (hl + thick / 2), mid[1] + nl[1] * (hl + thick / 2))
        rc = (mid[0] - nl[0] * (hr + thick / 2), mid[1] - nl[1] * (hr + thick / 2))
        w.yawed_box(f"wall_left_{i}", wall_kind, lc, a, thick / 2, z_bot, z_top, psi, Face.Y)
        w.yawed_box(f"wall_right_{i}", wall_kind, rc, a, thick / 2, z_bot, z_top, psi, Face.Y)
        # Rocks: a wall bulge or a boulder at the foot of the wall on most
        # segments outside the deep straight; protrusion <= 0.4 m keeps at
        # least 1.15 m free either side of the centreline.
        if not deep and i % 2 == 1:
            for side, hw in ((1, hl), (-1, hr)):
                if rng.uniform(0, 1) < 0.35:
                    continue
                r = rng.uniform(0.45, 0.95)
                protrude = rng.uniform(0.12, 0.4)
                along = rng.uniform(-0.6, 0.6)
                lat = side * (hw - protrude + r)
                z = rng.uniform(0.0, 2.4) if rng.uniform(0, 1) < 0.6 else 0.0
                c = (mid[0] + math.cos(psi) * along + nl[0] * lat,
                     mid[1] + math.sin(psi) * along + nl[1] * lat, z)
                w.sphere(f"rock_{rock_i}", "boulder", c, r)
                rock_i += 1
        # Ceiling rocks every fifth segment: at most 0.3 m below the ceiling.
        if not deep and i % 5 == 2:
            r = rng.uniform(0.4, 0.7)
            lat = rng.uniform(-0.8, 0.8)
            c = (mid[0] + nl[0] * lat, mid[1] + nl[1] * lat, h + r - rng.uniform(0.1, 0.3))
            w.sphere(f"rock_{rock_i}", "boulder", c, r)
            rock_i += 1

    w.comment("Dead end")
    pe, he = path.at(path.length)
    hl, hr, _ = profiles[-1]
    ce = (pe[0] + math.cos(he) * 0.4, pe[1] + math.sin(he) * 0.4)
    w.yawed_box("end_wall", "shotcrete", ce, 0.4, max(hl, hr) + thick + 0.3, z_bot, z_top,
                he, Face.Y)

    w.light((0, 0, 50), (0.5, 0.2, -1), 0.5, directional=True)
    for s in (10.0, 50.0, 100.0, 150.0):
        (x, y), _ = path.at(s)
        w.light((x, y, 2.6), (0, 0, -1), 0.4, attenuation=(1, 0.15, 0.03))

    # Zones, from the centreline.
    def bbox(s_lo, s_hi, margin):
        xs, ys = [], []
        n = 100
        for j in range(n + 1):
            (x, y), _ = path.at(s_lo + (s_hi - s_lo) * j / n)
            xs.append(x)
            ys.append(y)
        return ((round(min(xs) - margin, 2), round(min(ys) - margin, 2), -0.5),
                (round(max(xs) + margin, 2), round(max(ys) + margin, 2), 4.5))

    w.bounds = ((-16, -12, -0.5), (round(pe[0] + 1, 2), round(pe[1] + 4, 2), 5.0))
    w.zone("entrance", (-8, -3, -0.5), (20, 3, 4.5),
           "the apron, the portal and the first 20 m of straight tunnel")
    def clamp(box):
        (blo, bhi) = w.bounds
        return (tuple(max(a, b) for a, b in zip(box[0], blo)),
                tuple(min(a, b) for a, b in zip(box[1], bhi)))

    lo, hi = clamp(bbox(path.S1, path.S1 + 2 * path.arc, 3.0))
    w.zone("bend", lo, hi, "the S bend: a left then a right arc of radius 35 m")
    lo, hi = clamp(bbox(deep_start + 5, path.length, 3.0))
    w.zone("deep", lo, hi, "the last 45 m of straight tunnel: plain shotcrete, dead end")

    wps = [(-6, 0, 0, 1.0), (path.S1, 0, 0, 1.0)]
    n_arc = math.ceil(path.arc / 4.0)
    for j in range(1, 2 * n_arc + 1):
        (x, y), _ = path.at(path.S1 + 2 * path.arc * j / (2 * n_arc))
        wps.append((round(x, 4), round(y, 4), 0, 1.0))
    (x, y), _ = path.at(path.length - 2.5)
    wps.append((round(x, 4), round(y, 4), 0, 1.0))
    w.route("through", "from the apron through the portal and the S bend to 2.5 m before the dead end",
            False, ALL_PLATFORMS, wps)
    return w


def tunnel_figure8():
    """Two ring tunnels of radius R tangent at the origin: a figure-eight."""
    R = 12.0          # centreline radius of each lobe, m
    HW = 2.0          # half width of the passage, m
    H = 3.2           # ceiling height, m
    thick = 0.6
    z_bot, z_top = -0.5, H + 0.4
    rng = Rng(0xF16E8)
    w = World("tunnel_figure8",
              "A figure-eight cave tunnel: two ring tunnels of radius 12 m, 4 m wide and 3.2 m high, "
              "tangent at a shared central passage, with rocky walls.",
              ["Lobe centres (0, 12) and (0, -12); the centreline of each lobe is a",
               "12 m circle and the two meet tangentially at the origin, where both",
               "run along +x: a figure-eight drive passes the origin twice a lap.",
               "Walls are 1.5 m box segments on each lobe's inner and outer circle;",
               "where a lobe's outer wall would cross the other lobe's passage it",
               "is left out, so the passages merge near the origin and the outer",
               "walls close the wedges at x = +-7.2 m. Rocks (spheres) bulge up to",
               "0.4 m from the walls. Floor gravel, walls and ceiling rock: visually",
               "trackable everywhere."])
    rock_and_gravel(w)
    w.material("boulder", (0.4, 0.37, 0.33, 1), FRICTION_WALL)

    ext_x, ext_y = R + HW + thick + 1.0, 2 * R + HW + thick + 1.0
    w.comment("Floor and ceiling slabs over the whole figure-eight")
    w.box("floor", "gravel", (-ext_x, -ext_y, z_bot), (ext_x, ext_y, 0))
    w.box("ceiling", "rock", (-ext_x, -ext_y, H), (ext_x, ext_y, z_top))

    centres = [(0.0, R), (0.0, -R)]

    def inside_passage(p, c):
        d = math.dist(p, c)
        return R - HW + 0.05 < d < R + HW - 0.05

    nseg = math.ceil(2 * math.pi * (R + HW) / 1.5)
    rock_i = 0
    for lobe, c in enumerate(centres):
        other = centres[1 - lobe]
        w.comment(f"Lobe {lobe + 1}: {nseg} segments on its inner and outer circle")
        for side, radius in (("inner", R - HW - thick / 2), ("outer", R + HW + thick / 2)):
            dth = 2 * math.pi / nseg
            for i in range(nseg):
                th = (i + 0.5) * dth
                cen = (c[0] + radius * math.cos(th), c[1] + radius * math.sin(th))
                face = (c[0] + (radius + (-1 if side == "outer" else 1) * thick / 2) * math.cos(th),
                        c[1] + (radius + (-1 if side == "outer" else 1) * thick / 2) * math.sin(th))
                if inside_passage(face, other) or inside_passage(cen, other):
                    continue
                half_along = radius * math.sin(dth / 2) + 0.05
                psi = th + math.pi / 2
                w.yawed_box(f"wall_{side}_{lobe + 1}_{i}", "rock", cen, half_along, thick / 2, z_bot, z_top,
                            psi, Face.Y)
                # Rocks on about half the segments, bulging at most 0.4 m
                # into the passage (1.6 m stay free either side of the
                # centreline); none within 8 m of the merge.
                if math.dist(cen, (0.0, 0.0)) < 8.0 or i % 2 == 0 or rng.uniform(0, 1) < 0.4:
                    continue
                r = rng.uniform(0.45, 0.9)
                protrude = rng.uniform(0.12, 0.4)
                wall_r = R - HW if side == "inner" else R + HW
                rr = wall_r + (r - protrude) * (-1 if side == "inner" else 1)
                z = rng.uniform(0.0, 2.2) if rng.uniform(0, 1) < 0.6 else 0.0
                w.sphere(f"rock_{rock_i}", "boulder", (c[0] + rr * math.cos(th), c[1] + rr * math.sin(th), z), r)
                rock_i += 1

    w.light((0, 0, 50), (0.5, 0.2, -1), 0.5, directional=True)
    # Three lights per lobe (the renderer takes at most 8 in all).
    for c in centres:
        for k in range(3):
            th = 2 * math.pi * k / 3 + math.pi / 2
            w.light((c[0] + R * math.cos(th), c[1] + R * math.sin(th), H - 0.4), (0, 0, -1), 0.4,
                    attenuation=(1, 0.15, 0.03))

    w.bounds = ((-ext_x, -ext_y, z_bot), (ext_x, ext_y, z_top))
    w.zone("merge", (-7.2, -HW - 1.0, -0.5), (7.2, HW + 1.0, H),
           "the shared central passage where the two lobes meet")
    w.zone("north", (-ext_x, 4.0, -0.5), (ext_x, ext_y, H), "the north lobe, away from the merge")
    w.zone("south", (-ext_x, -ext_y, -0.5), (ext_x, -4.0, H), "the south lobe, away from the merge")
    # Four 10 m stretches of passage, one per quarter lap, for degradations
    # (smoke) and the windows that score them.
    w.zone("north_end", (-5.0, 2 * R - 5.0, -0.5), (5.0, ext_y, H), "the far end of the north lobe")
    w.zone("north_west", (-ext_x, R - 5.0, -0.5), (-R + 5.0, R + 5.0, H), "the west side of the north lobe")
    w.zone("south_end", (-5.0, -ext_y, -0.5), (5.0, -2 * R + 5.0, H), "the far end of the south lobe")
    w.zone("south_east", (R - 5.0, -R - 5.0, -0.5), (ext_x, -R + 5.0, H), "the east side of the south lobe")

    # The figure8 route generator's points: from the origin along +x, the
    # north lobe counter-clockwise, then the south lobe clockwise.
    n = max(72, min(720, math.ceil(2 * math.pi * R / 0.5)))
    wps = []
    for lobe, (c, turn) in enumerate(((centres[0], 1), (centres[1], -1))):
        for k in range(n):
            th = -math.pi / 2 * turn + turn * 2 * math.pi * k / n
            wps.append((round(c[0] + R * math.cos(th), 4), round(c[1] + R * math.sin(th), 4), 0, 1.5))
    wps.append((0.0, 0.0, 0, 1.5))
    w.route("figure8", "one lap of the figure-eight from the origin: the north lobe, then the south lobe",
            False, ALL_PLATFORMS, wps)
    return w


# --------------------------------------------------------------------------
# office

OFFICE_T = 0.12     # interior wall thickness, m
OFFICE_H = 3.0      # ceiling height, m
DOOR_H = 2.25       # door head height, m


def office_wall(w, label, axis, at, lo, hi, openings, kind="drywall"):
    """A wall along `axis` ('x' or 'y') whose centre line is at `at`, from lo to hi.

    openings: (centre, width, lintel) door gaps; lintel False leaves the gap
    full height. The wall runs half a thickness past each end to close corners.
    """
    t = OFFICE_T / 2
    a, b = lo - t, hi + t
    face = Face.Y if axis == "x" else Face.X

    def piece(name, u0, u1, z0, z1):
        if axis == "x":
            w.box(name, kind, (u0, at - t, z0), (u1, at + t, z1), face)
        else:
            w.box(name, kind, (at - t, u0, z0), (at + t, u1, z1), face)

    pos = a
    k = 0
    for j, (c, width, lintel) in enumerate(sorted(openings)):
        c0, c1 = c - width / 2, c + width / 2
        assert c0 > pos + 0.1 and c1 < b - 0.1, (label, c, width)
        piece(f"{label}_{k}", pos, c0, 0, OFFICE_H)
        k += 1
        if lintel:
            piece(f"{label}_head_{j}", c0, c1, DOOR_H, OFFICE_H)
        pos = c1
    piece(f"{label}_{k}", pos, b, 0, OFFICE_H)


def desk_cluster(w, label, cx, cy, rotated):
    """Four desks back to back (3.2 m x 1.6 m, top at 0.75 m), screen, four chairs."""
    ax, ay = (0.8, 1.6) if rotated else (1.6, 0.8)
    w.box(f"{label}_top", "wood", (cx - ax, cy - ay, 0.72), (cx + ax, cy + ay, 0.75))
    if rotated:
        w.box(f"{label}_leg_0", "metal", (cx - ax, cy - ay, 0), (cx + ax, cy - ay + 0.04, 0.72))
        w.box(f"{label}_leg_1", "metal", (cx - ax, cy + ay - 0.04, 0), (cx + ax, cy + ay, 0.72))
        w.box(f"{label}_screen", "fabric", (cx - 0.015, cy - ay, 0.75), (cx + 0.015, cy + ay, 1.2))
        chairs = [(cx + sx * 1.25, cy + sy * 0.8) for sx in (-1, 1) for sy in (-1, 1)]
    else:
        w.box(f"{label}_leg_0", "metal", (cx - ax, cy - ay, 0), (cx - ax + 0.04, cy + ay, 0.72))
        w.box(f"{label}_leg_1", "metal", (cx + ax - 0.04, cy - ay, 0), (cx + ax, cy + ay, 0.72))
        w.box(f"{label}_screen", "fabric", (cx - ax, cy - 0.015, 0.75), (cx + ax, cy + 0.015, 1.2))
        chairs = [(cx + sx * 0.8, cy + sy * 1.25) for sx in (-1, 1) for sy in (-1, 1)]
    for i, (x, y) in enumerate(chairs):
        w.cylinder(f"{label}_chair_{i}", "fabric", x, y, 0, 0.48, 0.25)


def office():
    X, Y = 42.0, 26.0
    w = World("office",
              "An 84 m x 52 m office floor: ring corridor, main corridor, open plan, meeting room, kitchen, conference room, lab and 20 perimeter offices.",
              ["Interior x in [-42, 42], y in [-26, 26], floor top z = 0, ceiling z = 3.",
               "Ring corridor (3 m between wall centres) around a core x in [-34, 34],",
               "y in [-18, 18]; a 3 m main corridor along y = 0 crosses the core.",
               "Perimeter offices outside the ring. Doors 1.2 m (2 m on routes), 2.25 m high.",
               "Visually trackable: open plan, meeting room, kitchen, conference room,",
               "lab, perimeter offices (textured floors, wood, posters), main corridor",
               "floor (tile).",
               "Textureless: the ring corridor (plain vinyl floor, plain walls), all",
               "walls otherwise (plain drywall) and the ceiling."])
    t_carpet = w.texture("carpet", "flat", (0.32, 0.36, 0.45), mark="random",
                         markrgb=(0.6, 0.62, 0.7), random=0.18)
    t_wood = w.texture("wood", "checker", (0.62, 0.45, 0.28), (0.55, 0.39, 0.23),
                       mark="random", markrgb=(0.35, 0.22, 0.1), random=0.1, size=64)
    t_tile = w.texture("tile", "checker", (0.8, 0.8, 0.78), (0.55, 0.56, 0.58),
                       mark="random", markrgb=(0.2, 0.2, 0.2), random=0.05)
    t_poster = w.texture("poster", "checker", (0.15, 0.4, 0.75), (0.95, 0.75, 0.2),
                         mark="random", markrgb=(0.85, 0.15, 0.1), random=0.15, size=64)
    t_epoxy = w.texture("epoxy", "flat", (0.5, 0.52, 0.5), mark="random",
                        markrgb=(0.25, 0.27, 0.25), random=0.12)
    w.material("carpet", (1, 1, 1, 1), FRICTION_FLOOR, t_carpet, tile_m=4.0)
    w.material("wood", (1, 1, 1, 1), FRICTION_FURNITURE, t_wood, tile_m=1.0)
    w.material("wood_floor", (1, 1, 1, 1), FRICTION_FLOOR, t_wood, tile_m=2.0)
    w.material("tile", (1, 1, 1, 1), FRICTION_FLOOR, t_tile, tile_m=1.2)
    w.material("epoxy", (1, 1, 1, 1), FRICTION_FLOOR, t_epoxy, tile_m=3.0)
    w.material("poster", (1, 1, 1, 1), FRICTION_WALL, t_poster, tile_m=0.8)
    w.material("vinyl", (0.72, 0.72, 0.7, 1), FRICTION_FLOOR)
    w.material("drywall", (0.88, 0.88, 0.86, 1), FRICTION_WALL)
    w.material("concrete", (0.62, 0.62, 0.6, 1), FRICTION_WALL)
    w.material("ceiling", (0.93, 0.93, 0.93, 1), FRICTION_WALL)
    w.material("glass", (0.6, 0.75, 0.8, 0.35), FRICTION_WALL, specular=0.8, shininess=0.9)
    w.material("metal", (0.55, 0.57, 0.6, 1), FRICTION_FURNITURE, specular=0.5, shininess=0.5)
    w.material("fabric", (0.25, 0.28, 0.32, 1), FRICTION_FURNITURE)
    w.material("whiteboard", (0.97, 0.97, 0.97, 1), FRICTION_WALL, specular=0.4, shininess=0.6)
    w.material("plant", (0.2, 0.45, 0.18, 1), FRICTION_FURNITURE)

    w.comment("Floor tiles (top at z = 0), one per area, edges on wall centre lines")
    tiles = [("north_offices", "carpet", -X, 21, X, Y), ("south_offices", "carpet", -X, -Y, X, -21),
             ("west_offices", "carpet", -X, -21, -37, 21), ("east_offices", "carpet", 37, -21, X, 21),
             ("ring_north", "vinyl", -37, 18, 37, 21), ("ring_south", "vinyl", -37, -21, 37, -18),
             ("ring_west", "vinyl", -37, -18, -34, 18), ("ring_east", "vinyl", 34, -18, 37, 18),
             ("main_corridor", "tile", -34, -1.5, 34, 1.5), ("open_plan", "carpet", -34, 1.5, 8, 18),
             ("meeting_room", "carpet", 8, 1.5, 22, 18), ("kitchen", "tile", 22, 1.5, 34, 18),
             ("offices", "carpet", -34, -18, -8, -1.5), ("conference_room", "wood_floor", -8, -18, 8, -1.5),
             ("lab", "epoxy", 8, -18, 34, -1.5)]
    for name, kind, x0, y0, x1, y1 in tiles:
        w.box(f"floor_{name}", kind, (x0, y0, -0.2), (x1, y1, 0))
    w.box("ceiling", "ceiling", (-X - 0.2, -Y - 0.2, OFFICE_H), (X + 0.2, Y + 0.2, OFFICE_H + 0.2))

    w.comment("Exterior walls: inner faces at x = +-42, y = +-26")
    w.box("ext_north", "concrete", (-X - 0.2, Y, -0.2), (X + 0.2, Y + 0.2, OFFICE_H + 0.2), Face.Y)
    w.box("ext_south", "concrete", (-X - 0.2, -Y - 0.2, -0.2), (X + 0.2, -Y, OFFICE_H + 0.2), Face.Y)
    w.box("ext_east", "concrete", (X, -Y - 0.2, -0.2), (X + 0.2, Y + 0.2, OFFICE_H + 0.2), Face.X)
    w.box("ext_west", "concrete", (-X - 0.2, -Y - 0.2, -0.2), (-X, Y + 0.2, OFFICE_H + 0.2), Face.X)

    D, R = 1.2, 2.0   # door widths: ordinary, on a route
    band_doors = [(x, D, True) for x in (-32, -24, -12, 0, 12, 24, 32)]
    side_doors = [(y, D, True) for y in (-14, 0, 14)]
    w.comment("Ring corridor outer walls and perimeter office partitions")
    office_wall(w, "wall_ring_outer_n", "x", 21, -X, X, band_doors)
    office_wall(w, "wall_ring_outer_s", "x", -21, -X, X, band_doors)
    office_wall(w, "wall_ring_outer_w", "y", -37, -21, 21, side_doors)
    office_wall(w, "wall_ring_outer_e", "y", 37, -21, 21, side_doors)
    for i, x in enumerate((-30, -18, -6, 6, 18, 30)):
        office_wall(w, f"wall_north_part_{i}", "y", x, 21, Y, [])
        office_wall(w, f"wall_south_part_{i}", "y", x, -Y, -21, [])
    for i, y in enumerate((-7, 7)):
        office_wall(w, f"wall_west_part_{i}", "x", y, -X, -37, [])
        office_wall(w, f"wall_east_part_{i}", "x", y, 37, X, [])

    w.comment("Core walls (ring corridor inner walls, main corridor, rooms)")
    office_wall(w, "wall_core_n", "x", 18, -34, 34, [(-16, R, True), (0, D, True), (28, D, True)])
    office_wall(w, "wall_core_s", "x", -18, -34, 34, [(-27, D, True), (0, R, True), (21, D, True)])
    office_wall(w, "wall_core_w", "y", -34, -18, 18, [(-10, D, True), (0, 3.0, False), (7.5, D, True)])
    office_wall(w, "wall_core_e", "y", 34, -18, 18, [(-10, D, True), (0, 3.0, False), (8, D, True)])
    office_wall(w, "wall_main_n", "x", 1.5, -34, 34,
                [(-27, R, True), (-20, R, True), (-5, R, True), (15, D, True), (28, D, True)])
    office_wall(w, "wall_main_s", "x", -1.5, -34, 34,
                [(-27, D, True), (-14, D, True), (0, R, True), (14, D, True), (28, D, True)])
    office_wall(w, "wall_meeting_glass", "y", 8, 1.5, 18, [(10, D, True)], kind="glass")
    office_wall(w, "wall_meeting_kitchen", "y", 22, 1.5, 18, [(14, D, True)])
    office_wall(w, "wall_offices_conference", "y", -8, -18, -1.5, [])
    office_wall(w, "wall_conference_lab", "y", 8, -18, -1.5, [(-10, D, True)])
    office_wall(w, "wall_offices_part", "y", -21, -18, -1.5, [(-10, D, True)])

    w.comment("Open plan: desk clusters, pillars, posters")
    clusters = [(-15, 4.75, False), (-9.5, 4.75, False), (0.5, 4.75, False),
                (-11, 11, False), (-5, 11, False), (1, 11, False),
                (-11, 15, False), (-5, 15, False), (1, 15, False),
                (-31, 5, True), (-31, 10, True), (-31, 15, True),
                (-23.5, 6, False), (-22, 15.5, False)]
    for i, (cx, cy, rot) in enumerate(clusters):
        desk_cluster(w, f"open_desk_{i}", cx, cy, rot)
    for i, (px, py) in enumerate(((-31, 12.5), (-8, 13), (-2, 13), (4, 13))):
        w.box(f"pillar_{i}", "concrete", (px - 0.25, py - 0.25, 0), (px + 0.25, py + 0.25, OFFICE_H))
    f_n = 18 - OFFICE_T / 2
    f_s = 1.5 + OFFICE_T / 2
    for i, x in enumerate((-29, -23, -8, 4)):
        w.box(f"poster_open_n_{i}", "poster", (x - 0.75, f_n - 0.02, 1.2), (x + 0.75, f_n, 2.2), Face.Y)
    for i, x in enumerate((-31, -12, 4)):
        w.box(f"poster_open_s_{i}", "poster", (x - 0.75, f_s, 1.2), (x + 0.75, f_s + 0.02, 2.2), Face.Y)
    fw = -34 + OFFICE_T / 2
    w.box("poster_open_w_0", "poster", (fw, 2.5, 1.2), (fw + 0.02, 4.0, 2.2), Face.X)
    w.box("poster_open_w_1", "poster", (fw, 16.0, 1.2), (fw + 0.02, 17.5, 2.2), Face.X)

    w.comment("Meeting room: table, chairs, whiteboard, cabinets")
    w.box("meeting_table_top", "wood", (12, 8.9, 0.72), (18, 11.1, 0.75))
    w.box("meeting_table_leg_0", "metal", (12.3, 9.2, 0), (12.4, 10.8, 0.72))
    w.box("meeting_table_leg_1", "metal", (17.6, 9.2, 0), (17.7, 10.8, 0.72))
    for i, x in enumerate((12.6, 13.8, 15.0, 16.2, 17.4)):
        w.cylinder(f"meeting_chair_s_{i}", "fabric", x, 8.4, 0, 0.48, 0.25)
        w.cylinder(f"meeting_chair_n_{i}", "fabric", x, 11.6, 0, 0.48, 0.25)
    fe = 22 - OFFICE_T / 2
    w.box("meeting_whiteboard", "whiteboard", (fe - 0.03, 7, 0.9), (fe, 12.5, 2.1), Face.X)
    w.box("meeting_cabinet_0", "wood", (9, f_n - 0.5, 0), (11, f_n, 0.9))
    w.box("meeting_cabinet_1", "wood", (18, f_n - 0.5, 0), (20.5, f_n, 0.9))
    w.box("poster_meeting", "poster", (13, f_n - 0.02, 1.2), (16, f_n, 2.2), Face.Y)

    w.comment("Kitchen: counter, cabinets, fridge, round tables and stools")
    fk = 34 - OFFICE_T / 2
    w.box("kitchen_counter", "metal", (fk - 0.65, 11.5, 0), (fk, 17.4, 0.9))
    w.box("kitchen_upper", "wood", (fk - 0.35, 11.5, 1.5), (fk, 17.4, 2.2))
    w.box("kitchen_fridge", "metal", (fk - 0.75, 2.5, 0), (fk, 3.7, 1.9))
    for i, (tx, ty) in enumerate(((25.5, 5.5), (25.5, 12.0), (29.5, 8.5))):
        w.cylinder(f"kitchen_table_{i}", "wood", tx, ty, 0.72, 0.75, 0.6)
        w.cylinder(f"kitchen_table_stem_{i}", "metal", tx, ty, 0, 0.72, 0.06)
        for j in range(3):
            a = 2 * math.pi * j / 3 + 0.4
            w.cylinder(f"kitchen_stool_{i}_{j}", "fabric", tx + math.cos(a), ty + math.sin(a),
                       0, 0.45, 0.2)
    w.box("poster_kitchen", "poster", (24, f_n - 0.02, 1.2), (26, f_n, 2.2), Face.Y)

    w.comment("Conference room: two tables either side of a 3 m aisle on x = 0")
    for side, name in ((1, "e"), (-1, "w")):
        x0, x1 = sorted((side * 1.5, side * 4.5))
        w.box(f"conference_table_{name}_top", "wood", (x0, -14, 0.72), (x1, -5, 0.75))
        w.box(f"conference_table_{name}_leg_0", "metal", (x0 + 0.2, -13.8, 0), (x1 - 0.2, -13.7, 0.72))
        w.box(f"conference_table_{name}_leg_1", "metal", (x0 + 0.2, -5.3, 0), (x1 - 0.2, -5.2, 0.72))
        for i, y in enumerate((-12.5, -10.5, -8.5, -6.5)):
            w.cylinder(f"conference_chair_{name}_{i}", "fabric", side * 5.1, y, 0, 0.48, 0.25)
    fcw = -8 + OFFICE_T / 2
    fce = 8 - OFFICE_T / 2
    w.box("conference_screen", "metal", (fcw, -12, 0.8), (fcw + 0.05, -7, 2.2), Face.X)
    w.box("poster_conference_0", "poster", (fce - 0.02, -7, 1.2), (fce, -5, 2.2), Face.X)
    w.box("poster_conference_1", "poster", (fce - 0.02, -15, 1.2), (fce, -13, 2.2), Face.X)
    w.box("conference_cabinet", "wood", (-6, -2.1, 0), (-3, -1.5 - OFFICE_T / 2, 0.9))

    w.comment("Lab: workbenches, cabinets, machines, pillars")
    for i, (bx, by) in enumerate(((14, -6), (14, -13), (26, -6), (26, -13))):
        w.box(f"lab_bench_{i}_top", "wood", (bx - 2, by - 0.5, 0.86), (bx + 2, by + 0.5, 0.9))
        w.box(f"lab_bench_{i}_leg_0", "metal", (bx - 2, by - 0.5, 0), (bx - 1.9, by + 0.5, 0.86))
        w.box(f"lab_bench_{i}_leg_1", "metal", (bx + 1.9, by - 0.5, 0), (bx + 2, by + 0.5, 0.86))
    fls = -18 + OFFICE_T / 2
    w.box("lab_cabinet_0", "metal", (10, fls, 0), (14, fls + 0.55, 2.0))
    w.box("lab_cabinet_1", "metal", (24, fls, 0), (32, fls + 0.55, 2.0))
    w.box("lab_machine_0", "metal", (30.4, -5.6, 0), (31.6, -4.4, 1.6))
    w.box("lab_machine_1", "metal", (30.4, -14.6, 0), (31.6, -13.4, 1.6))
    for i, (px, py) in enumerate(((20, -9.5), (8.9, -15.5))):
        w.box(f"lab_pillar_{i}", "concrete", (px - 0.25, py - 0.25, 0), (px + 0.25, py + 0.25, OFFICE_H))
    w.box("poster_lab", "poster", (18, fls, 1.2), (20, fls + 0.02, 2.2), Face.Y)

    w.comment("Offices south-west of the main corridor")
    desk_cluster(w, "office_desk_0", -27.5, -7, False)
    desk_cluster(w, "office_desk_1", -14.5, -7, False)
    w.box("office_cabinet_0", "metal", (-33, fls, 0), (-29, fls + 0.5, 1.8))
    w.box("office_cabinet_1", "metal", (-20, fls, 0), (-16, fls + 0.5, 1.8))
    w.box("poster_office_0", "poster", (-30, fls, 1.2), (-28.5, fls + 0.02, 2.2), Face.Y)
    w.box("poster_office_1", "poster", (-13, fls, 1.2), (-11.5, fls + 0.02, 2.2), Face.Y)

    w.comment("Perimeter offices: a desk, a chair and a cabinet each")
    t2 = OFFICE_T / 2
    for i, x0 in enumerate((-42, -30, -18, -6, 6, 18, 30)):
        x1 = x0 + 12
        cx = (x0 + x1) / 2 + 2.5
        for name, wall_y, s in (("n", Y, 1), ("s", -Y, -1)):
            y_in = wall_y - s * 0.8
            ya, yb = sorted((wall_y, y_in))
            w.box(f"room_{name}{i}_desk", "wood", (cx - 0.8, ya, 0.72), (cx + 0.8, yb, 0.75))
            w.box(f"room_{name}{i}_desk_leg", "metal", (cx - 0.8, ya, 0), (cx - 0.76, yb, 0.72))
            w.cylinder(f"room_{name}{i}_chair", "fabric", cx, wall_y - s * 1.3, 0, 0.48, 0.25)
            left = x0 + (t2 if x0 > -X else 0)
            ca, cb = sorted((wall_y, wall_y - s * 0.5))
            w.box(f"room_{name}{i}_cabinet", "metal", (left + 0.1, ca, 0), (left + 1.1, cb, 1.4))
    for i, (y0, y1) in enumerate(((-21, -7), (-7, 7), (7, 21))):
        cy = (y0 + y1) / 2 + 3
        for name, wall_x, s in (("w", -X, -1), ("e", X, 1)):
            x_in = wall_x - s * 0.8
            xa, xb = sorted((wall_x, x_in))
            w.box(f"room_{name}{i}_desk", "wood", (xa, cy - 0.8, 0.72), (xb, cy + 0.8, 0.75))
            w.box(f"room_{name}{i}_desk_leg", "metal", (xa, cy - 0.8, 0), (xb, cy - 0.76, 0.72))
            w.cylinder(f"room_{name}{i}_chair", "fabric", wall_x - s * 1.3, cy, 0, 0.48, 0.25)
            ca, cb = sorted((wall_x, wall_x - s * 0.5))
            w.box(f"room_{name}{i}_cabinet", "metal", (ca, y0 + t2 + 0.1, 0), (cb, y0 + t2 + 1.1, 1.4))

    w.comment("Ring corridor: plants in the outer corners, hose cabinets on the walls")
    for i, (px, py) in enumerate(((-36.4, 20.4), (36.4, 20.4), (-36.4, -20.4), (36.4, -20.4))):
        w.cylinder(f"plant_pot_{i}", "metal", px, py, 0, 0.5, 0.3)
        w.sphere(f"plant_leaves_{i}", "plant", (px, py, 0.85), 0.35)
    fo = 21 - t2
    for i, x in enumerate((-20, 6, 20)):
        w.box(f"hose_cabinet_n_{i}", "metal", (x - 0.3, fo - 0.15, 1.0), (x + 0.3, fo, 1.8))
        w.box(f"hose_cabinet_s_{i}", "metal", (x - 0.3, -fo, 1.0), (x + 0.3, -fo + 0.15, 1.8))

    w.light((0, 0, 10), (0.3, 0.4, -1), 0.4, directional=True)
    w.light((0, 0, 10), (-0.4, -0.3, -1), 0.3, directional=True)
    for x, y in ((-20, 10), (15, 10), (0, -10), (20, -10), (-35.5, 0), (0, 19.5)):
        w.light((x, y, 2.8), (0, 0, -1), 0.25, attenuation=(1, 0.08, 0.01))

    w.bounds = ((-X, -Y, -0.5), (X, Y, 3.5))
    zones = [("main_corridor", (-34, -1.5), (34, 1.5), "3 m corridor along y = 0 across the core"),
             ("open_plan", (-34, 1.5), (8, 18), "open-plan desk area north of the main corridor"),
             ("meeting_room", (8, 1.5), (22, 18), "meeting room behind a glass wall"),
             ("kitchen", (22, 1.5), (34, 18), "kitchen with counter and round tables"),
             ("conference_room", (-8, -18), (8, -1.5), "conference room crossed by the loop"),
             ("lab", (8, -18), (34, -1.5), "lab with workbenches and machines"),
             ("offices", (-34, -18), (-8, -1.5), "two offices south-west of the main corridor"),
             ("ring_north", (-37, 18), (37, 21), "north leg of the textureless ring corridor"),
             ("ring_south", (-37, -21), (37, -18), "south leg of the textureless ring corridor"),
             ("ring_west", (-37, -21), (-34, 21), "west leg of the textureless ring corridor"),
             ("ring_east", (34, -21), (37, 21), "east leg of the textureless ring corridor")]
    for name, lo, hi, desc in zones:
        w.zone(name, (lo[0], lo[1], 0), (hi[0], hi[1], OFFICE_H), desc)
    w.route("loop",
            "main corridor, south through the conference room, west and north along the ring, through the open plan and back",
            True, ALL_PLATFORMS,
            [(-12, 0, 0, 1.0), (0, 0, 0, 1.0), (0, -19.5, 0, 1.0), (-35.5, -19.5, 0, 1.0),
             (-35.5, 19.5, 0, 1.0), (-16, 19.5, 0, 1.0), (-16, 12, 0, 1.0), (-27, 12, 0, 1.0),
             (-27, 0, 0, 1.0)])
    w.route("short_loop", "15 m x 8 m rectangle: main corridor and open plan through two doors",
            True, ALL_PLATFORMS,
            [(-20, 0, 0, 1.0), (-5, 0, 0, 1.0), (-5, 8, 0, 1.0), (-20, 8, 0, 1.0)])
    return w


# --------------------------------------------------------------------------
# multi_floor

MF_X, MF_Y = 16.0, 11.0         # inner faces of the exterior walls
MF_FLOOR = (0.0, 3.5, 7.0)      # floor tops
MF_SLAB = 0.25                  # slab thickness
MF_RISE, MF_GO, MF_LANDING = 0.175, 0.3, 1.5
MF_STAIR_X0, MF_STAIR_X1 = 5.0, 11.9   # first riser of flight A, top of flight A
MF_A_Y = (7.25, 9.05)           # flight A (floor 0 to 1), climbs along +x
MF_B_Y = (9.2, 11.0)            # flight B (floor 1 to 2), climbs along -x


def stair_flight(w, label, kind, u0, direction, z0, y0, y1):
    """Two runs of 10 risers with a landing between, from floor z0 up 3.5 m.

    u0: x of the first riser; direction +1 or -1 along x. Treads are solid
    boxes down to z0; each runs 5 cm on under the next, higher one (hidden
    inside it) so no ray slips through the seam at a riser. Returns the
    ground-reference waypoints on the pitch line (through the nosings): one
    going before the first riser, the landing's two ends and the top nosing.
    """
    g, r, L = MF_GO, MF_RISE, MF_LANDING
    under = 0.05

    def xspan(a, b, last=False):
        return (u0 + direction * a, u0 + direction * (b + (0.0 if last else under)))

    k = 0
    for step in range(1, 10):
        xa, xb = sorted(xspan((step - 1) * g, step * g))
        w.box(f"{label}_step_{k}", kind, (xa, y0, z0), (xb, y1, z0 + step * r))
        k += 1
    xa, xb = sorted(xspan(9 * g, 9 * g + L))
    w.box(f"{label}_landing", kind, (xa, y0, z0), (xb, y1, z0 + 10 * r))
    for step in range(11, 20):
        a = 9 * g + L + (step - 11) * g
        xa, xb = sorted(xspan(a, a + g, last=(step == 19)))
        w.box(f"{label}_step_{k}", kind, (xa, y0, z0), (xb, y1, z0 + step * r))
        k += 1
    yc = (y0 + y1) / 2
    return [(u0 - direction * g, yc, z0),
            (u0 + direction * 9 * g, yc, z0 + 10 * r),
            (u0 + direction * (8 * g + L), yc, z0 + 10 * r),
            (u0 + direction * (18 * g + L), yc, z0 + 20 * r)]


def multi_floor():
    X, Y = MF_X, MF_Y
    T = 0.25
    w = World("multi_floor",
              "A three-storey 32 m x 22 m building with floors at 0, 3.5 and 7 m joined by straight stair flights with landings in one stairwell.",
              ["Interior x in [-16, 16], y in [-11, 11]; floor tops z = 0, 3.5, 7.0,",
               "slabs 0.25 m thick, roof bottom z = 10.25. Each floor: four south rooms",
               "behind a wall at y = -3, a north-west room, two pillars.",
               "Stairwell x in [4.7, 12.2], y in [7.25, 11]: flight A (floor 0 to 1,",
               "y 7.25..9.05) climbs along +x, flight B (floor 1 to 2, y 9.2..11) along",
               "-x; 20 risers of 0.175 m, goings 0.3 m, 1.8 m wide, 1.5 m landing",
               "halfway; slab openings over each flight keep 2.2 m headroom.",
               "Visually trackable: floor 0 (textured concrete), floor 1 (carpet),",
               "stairs, posters.",
               "Textureless: floor 2 (plain floor), walls and ceilings (plain)."])
    t_conc = w.texture("concrete", "flat", (0.55, 0.55, 0.52), mark="random",
                       markrgb=(0.25, 0.25, 0.24), random=0.15)
    t_carpet = w.texture("carpet", "flat", (0.45, 0.3, 0.28), mark="random",
                         markrgb=(0.7, 0.6, 0.5), random=0.18)
    t_poster = w.texture("poster", "checker", (0.2, 0.5, 0.3), (0.95, 0.85, 0.3),
                         mark="random", markrgb=(0.1, 0.1, 0.6), random=0.15, size=64)
    w.material("concrete", (1, 1, 1, 1), FRICTION_FLOOR, t_conc, tile_m=3.0)
    w.material("stair_concrete", (1, 1, 1, 1), FRICTION_FLOOR, t_conc, tile_m=1.0)
    w.material("carpet", (1, 1, 1, 1), FRICTION_FLOOR, t_carpet, tile_m=4.0)
    w.material("vinyl", (0.8, 0.8, 0.78, 1), FRICTION_FLOOR)
    w.material("poster", (1, 1, 1, 1), FRICTION_WALL, t_poster, tile_m=0.8)
    w.material("drywall", (0.88, 0.88, 0.86, 1), FRICTION_WALL)
    w.material("exterior", (0.62, 0.62, 0.6, 1), FRICTION_WALL)
    w.material("ceiling", (0.93, 0.93, 0.93, 1), FRICTION_WALL)
    w.material("metal", (0.5, 0.52, 0.55, 1), FRICTION_FURNITURE, specular=0.5, shininess=0.5)
    w.material("wood", (0.55, 0.38, 0.22, 1), FRICTION_FURNITURE)

    f0, f1, f2 = MF_FLOOR
    roof = f2 + 3.5 - MF_SLAB
    XO, YO = X + T, Y + T
    ax0, ax1 = MF_STAIR_X0, MF_STAIR_X1
    w.comment("Ground slab, floor slabs with stair openings, roof")
    w.box("slab0", "concrete", (-XO, -YO, -0.3), (XO, YO, f0))
    lo1 = f1 - MF_SLAB
    w.box("slab1_west", "carpet", (-XO, -YO, lo1), (ax0, YO, f1))
    w.box("slab1_east", "carpet", (ax1, -YO, lo1), (XO, YO, f1))
    w.box("slab1_south", "carpet", (ax0, -YO, lo1), (ax1, MF_A_Y[0], f1))
    w.box("slab1_north", "carpet", (ax0, MF_A_Y[1], lo1), (ax1, YO, f1))
    lo2 = f2 - MF_SLAB
    w.box("slab2_west", "vinyl", (-XO, -YO, lo2), (ax0, YO, f2))
    w.box("slab2_east", "vinyl", (ax1, -YO, lo2), (XO, YO, f2))
    w.box("slab2_south", "vinyl", (ax0, -YO, lo2), (ax1, MF_B_Y[0], f2))
    w.box("roof", "ceiling", (-XO, -YO, roof), (XO, YO, roof + MF_SLAB))
    w.comment("Exterior walls, full height")
    w.box("ext_north", "exterior", (-XO, Y, -0.3), (XO, YO, roof + MF_SLAB), Face.Y)
    w.box("ext_south", "exterior", (-XO, -YO, -0.3), (XO, -Y, roof + MF_SLAB), Face.Y)
    w.box("ext_east", "exterior", (X, -YO, -0.3), (XO, YO, roof + MF_SLAB), Face.X)
    w.box("ext_west", "exterior", (-XO, -YO, -0.3), (-X, YO, roof + MF_SLAB), Face.X)

    w.comment("Flight A: floor 0 to floor 1; flight B: floor 1 to floor 2")
    a_pts = stair_flight(w, "stair_a", "stair_concrete", ax0, +1, f0, *MF_A_Y)
    b_pts = stair_flight(w, "stair_b", "stair_concrete", ax1, -1, f1, *MF_B_Y)

    t = 0.15
    w.comment("Stairwell walls and railings")
    w.box("stair_a_wall_south", "drywall", (ax0, MF_A_Y[0] - t, f0), (ax1, MF_A_Y[0], lo1), Face.Y)
    w.box("stair_divider_0", "drywall", (ax0, MF_A_Y[1], f0), (ax1, MF_B_Y[0], lo1), Face.Y)
    w.box("stair_rail_1_south", "metal", (ax0, MF_A_Y[0] - 0.1, f1), (ax1, MF_A_Y[0], f1 + 1.0), Face.Y)
    w.box("stair_rail_1_west", "metal", (ax0 - 0.1, MF_A_Y[0], f1), (ax0, MF_A_Y[1], f1 + 1.0), Face.X)
    w.box("stair_divider_1", "drywall", (ax0, MF_A_Y[1], f1), (ax1, MF_B_Y[0], lo2), Face.Y)
    w.box("stair_rail_2_south", "metal", (ax0, MF_A_Y[1], f2), (ax1, MF_B_Y[0], f2 + 1.0), Face.Y)
    w.box("stair_rail_2_east", "metal", (ax1, MF_B_Y[0], f2), (ax1 + t, Y, f2 + 1.0), Face.X)

    wt = 0.12
    for k, z0 in enumerate(MF_FLOOR):
        z1 = (MF_FLOOR[k + 1] - MF_SLAB) if k < 2 else roof
        w.comment(f"Floor {k}: rooms, pillars, furniture")

        def wall(label, axis, at, lo, hi, doors):
            a, b = lo - wt / 2, hi + wt / 2
            pos = a
            for j, c in enumerate(sorted(doors)):
                c0, c1 = c - 0.6, c + 0.6
                if axis == "x":
                    w.box(f"{label}_{j}", "drywall", (pos, at - wt / 2, z0), (c0, at + wt / 2, z1), Face.Y)
                    w.box(f"{label}_head_{j}", "drywall", (c0, at - wt / 2, z0 + DOOR_H), (c1, at + wt / 2, z1), Face.Y)
                else:
                    w.box(f"{label}_{j}", "drywall", (at - wt / 2, pos, z0), (at + wt / 2, c0, z1), Face.X)
                    w.box(f"{label}_head_{j}", "drywall", (at - wt / 2, c0, z0 + DOOR_H), (at + wt / 2, c1, z1), Face.X)
                pos = c1
            j = len(doors)
            if axis == "x":
                w.box(f"{label}_{j}", "drywall", (pos, at - wt / 2, z0), (b, at + wt / 2, z1), Face.Y)
            else:
                w.box(f"{label}_{j}", "drywall", (at - wt / 2, pos, z0), (at + wt / 2, b, z1), Face.X)

        wall(f"f{k}_wall_south_rooms", "x", -3, -X, X, [-12, -4, 4, 12])
        for i, x in enumerate((-8, 0, 8)):
            wall(f"f{k}_wall_room_part_{i}", "y", x, -Y, -3, [])
        wall(f"f{k}_wall_nw_room_e", "y", -8, 3, Y, [5])
        wall(f"f{k}_wall_nw_room_s", "x", 3, -X, -8, [-12])
        for i, (px, py) in enumerate(((-3, 8.5), (8, 2.75))):
            w.box(f"f{k}_pillar_{i}", "exterior", (px - 0.25, py - 0.25, z0), (px + 0.25, py + 0.25, z1))
        for i, cx in enumerate((-12, -4, 4, 12)):
            w.box(f"f{k}_room_{i}_table", "wood", (cx - 1.0, -9.5, z0 + 0.72), (cx + 1.0, -8.5, z0 + 0.75))
            w.box(f"f{k}_room_{i}_table_leg", "metal", (cx - 0.9, -9.4, z0), (cx + 0.9, -9.3, z0 + 0.72))
            w.box(f"f{k}_room_{i}_cabinet", "metal", (cx - 3.5, -Y, z0), (cx - 2.5, -Y + 0.5, z0 + 1.6))
        w.box(f"f{k}_nw_table", "wood", (-14, 6, z0 + 0.72), (-10, 8, z0 + 0.75))
        w.box(f"f{k}_nw_table_leg", "metal", (-13.8, 6.9, z0), (-10.2, 7.1, z0 + 0.72))
        fw = -3 + wt / 2
        w.box(f"f{k}_poster_0", "poster", (-14, fw, z0 + 1.2), (-12.8, fw + 0.02, z0 + 2.2), Face.Y)
        w.box(f"f{k}_poster_1", "poster", (6, fw, z0 + 1.2), (7.5, fw + 0.02, z0 + 2.2), Face.Y)
        w.box(f"f{k}_poster_2", "poster", (-X, -1.0, z0 + 1.2), (-X + 0.02, 0.5, z0 + 2.2), Face.X)

    w.light((0, 0, 20), (0.3, 0.4, -1), 0.4, directional=True)
    w.light((0, 0, 20), (-0.4, -0.3, -1), 0.3, directional=True)
    for z0 in MF_FLOOR:
        w.light((0, 0, z0 + 3.0), (0, 0, -1), 0.25, attenuation=(1, 0.1, 0.02))
        w.light((9, 9, z0 + 3.0), (0, 0, -1), 0.2, attenuation=(1, 0.1, 0.02))

    w.bounds = ((-X, -Y, -0.5), (X, Y, roof + MF_SLAB))
    w.zone("floor0", (-X, -Y, -0.5), (X, Y, lo1), "ground floor")
    w.zone("floor1", (-X, -Y, lo1), (X, Y, lo2), "first floor")
    w.zone("floor2", (-X, -Y, lo2), (X, Y, roof), "second floor (plain floor)")
    w.zone("stairwell", (4.5, MF_A_Y[0], -0.5), (12.5, Y, roof), "both flights and their landings")

    slow = 0.5

    def stair(points):
        return [(x, y, z, slow) for x, y, z in points]

    ya, yb = (MF_A_Y[0] + MF_A_Y[1]) / 2, (MF_B_Y[0] + MF_B_Y[1]) / 2
    tour = ([(-12, 0, f0, 1.0), (2.5, 0, f0, 1.0), (2.5, ya, f0, 1.0)] + stair(a_pts) +
            [(13.2, ya, f1, 1.0), (13.2, 0, f1, 1.0), (-5, 0, f1, 1.0), (-5, 5.5, f1, 1.0),
             (15, 5.5, f1, 1.0), (15, yb, f1, 1.0)] + stair(b_pts) +
            [(3, yb, f2, 1.0), (3, 0, f2, 1.0), (-12, 0, f2, 1.0)])
    w.route("tour", "ground floor, flight A to floor 1, a loop on floor 1, flight B to floor 2, walk west",
            False, LEGGED_AND_AIR, tour)
    w.route("ground_loop", "18 m x 5.5 m rectangle on the ground floor",
            True, ALL_PLATFORMS,
            [(-5, 0, f0, 1.0), (13, 0, f0, 1.0), (13, 5.5, f0, 1.0), (-5, 5.5, f0, 1.0)])
    return w


def long_corridor_textured():
    return long_corridor(textured=True)


WORLDS = [calibration_box, office, long_corridor, long_corridor_textured, tunnel, tunnel_figure8, open_field,
          multi_floor, outdoor_trail]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=OUT_DIR,
                        help="output folder (default: assets/worlds)")
    parser.add_argument("--check", action="store_true",
                        help="compare with the files in --out instead of writing")
    parser.add_argument("--summary", action="store_true",
                        help="print geom counts and route lengths")
    args = parser.parse_args()

    stale = []
    for make in WORLDS:
        w = make()
        for suffix, text in ((".xml", w.xml()), (".yaml", w.yaml())):
            path = args.out / f"{w.name}{suffix}"
            if args.check:
                if not path.exists() or path.read_text() != text:
                    stale.append(str(path))
            else:
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(text)
        if args.summary:
            lengths = ", ".join(f"{r[0]} {route_length(r[4], r[2]):.1f} m" for r in w.routes)
            print(f"{w.name}: {w.geom_count} geoms, {w.light_count} lights; {lengths}")
    if stale:
        print("out of date (run scripts/gen_worlds.py):\n  " + "\n  ".join(stale),
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
