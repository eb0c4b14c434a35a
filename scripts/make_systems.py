#!/usr/bin/env python3
"""Write the two example navigation systems of config/systems/ (calibration and limits files), and print the
currents they need for 20 mT at their centre.

Both systems are made of point dipoles, one per coil, each placed at a distance R from the workspace centre with its
axis pointing at the centre. A dipole of coefficient c at distance R makes 2 c / R^3 per ampere at the centre, along
its axis (the n = 1 exterior term of the multipole format: B = c / r^3 (3 (z.r^) r^ - z)), so the field per ampere
at the centre, g = 2 c / R^3, fixes c once R is chosen. The numbers:

three_coils (the Navion class): three coils 120 degrees apart in azimuth (at 60, 180 and 300 degrees), their axes
  69 degrees from the vertical, R = 0.25 m, g = 0.547 mT/A. The tilt and the azimuths are the ones that give the
  Navion-class ratios of the currents for 20 mT along x, y and z (about 26, 22 and 34 A; the largest current of
  each, against 35 A limits); g then sets the z figure to 34 A, and R the field's variation over the 3 cm of a
  catheter at 20 mT (up to some 7 to 8 mT and 18 degrees, as in systems of that class).
eight_coils (the OctoMag / CardioMag class): eight coils 45 degrees apart in azimuth, the even ones below the
  workspace with their axes 45 degrees above the horizontal, the odd ones above it with their axes 20 degrees below
  the horizontal (a lower and an upper ring, so that the field and the five gradient rows at the centre have full
  rank 8), R = 0.15 m, g = 1.0 mT/A, 16 A limits: some 5 A per coil for 20 mT at the centre.

Run from the repository root: python3 scripts/make_systems.py (it rewrites the four files; the output is
deterministic). Only the standard library is used.

python3 scripts/make_systems.py --figure MSCR draws docs/system_max_field.svg instead: the largest field at the
centre of each example along the directions of the x-y and x-z planes, as `MSCR currents` (the built tool, e.g.
build/mscr) computes it from the files.
"""
import json
import math
import os
import subprocess
import sys

HEADER = """# {title}
# An example navigation system of the mscr_planner project (BSD-3-Clause), in the multipole (MPEM) calibration
# format of ETH's mag_manip: one dipole (B_Coeff of order 1, T m^3/A) per coil, made by scripts/make_systems.py
# (see docs/system.md). Not the calibration of any real system: point the planner at your own system's file.
"""


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def axis(azimuth_deg, elevation_deg):
    """The unit vector at an azimuth (from x, about z) and an elevation (above the x-y plane)."""
    a, e = math.radians(azimuth_deg), math.radians(elevation_deg)
    return [math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)]


def coils_of(axes, distance, gain):
    """Each coil: a dipole at -distance * axis (so that its axis points at the centre) of coefficient
    gain * distance^3 / 2, the one that makes `gain` tesla per ampere at the centre."""
    c = gain * distance ** 3 / 2.0
    return [{"position": [-distance * x for x in z], "direction": unit(z), "coeff": c} for z in axes]


def fmt(x):
    """Twelve digits, and the rounding noise of cos(90 degrees) written as the 0 it stands for."""
    return "%.12g" % (0.0 if abs(x) < 1e-12 else x)


def write_calibration(path, title, name, coils, half_width):
    lines = [HEADER.format(title=title).rstrip("\n"), "System_Name: " + name, "Coil_List:"]
    for k in range(len(coils)):
        lines.append("  - coil_%d" % (k + 1))
    for k, c in enumerate(coils):
        lines += [
            "coil_%d:" % (k + 1),
            "  Source_List:",
            "    - dipole",
            "  dipole:",
            "    A_Coeff: ~",
            "    B_Coeff: [%s]" % fmt(c["coeff"]),
            "    Source_Direction: [%s]" % ", ".join(fmt(x) for x in c["direction"]),
            "    Source_Position: [%s]" % ", ".join(fmt(x) for x in c["position"]),
        ]
    w = fmt(half_width)
    lines.append("Workspace_Dimensions: [[-%s, %s], [-%s, %s], [-%s, %s]]" % (w, w, w, w, w, w))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def write_limits(path, title, name, max_current, n):
    text = HEADER.format(title=title) + "system_name: %s\nnum_electromagnets: %d\nmax_currents: [%s]\n" % (
        name, n, ", ".join(fmt(max_current) for _ in range(n)))
    with open(path, "w") as f:
        f.write(text)


def field_at_centre(coils):
    """The 3 x N actuation at the origin: each dipole's 2 c / R^3 along its axis."""
    cols = []
    for c in coils:
        r = math.sqrt(sum(x * x for x in c["position"]))
        cols.append([2.0 * c["coeff"] / r ** 3 * z for z in c["direction"]])
    return [[cols[k][i] for k in range(len(coils))] for i in range(3)]


def solve3(m, b):
    """m^-1 b for a 3 x 3 m (Cramer's rule)."""
    def det(a):
        return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    d = det(m)
    out = []
    for j in range(3):
        mj = [row[:] for row in m]
        for i in range(3):
            mj[i][j] = b[i]
        out.append(det(mj) / d)
    return out


def min_norm_currents(a, b):
    """A^T (A A^T)^-1 b: the minimum-norm currents of field b at the centre."""
    n = len(a[0])
    aat = [[sum(a[i][k] * a[j][k] for k in range(n)) for j in range(3)] for i in range(3)]
    y = solve3(aat, b)
    return [sum(a[i][k] * y[i] for i in range(3)) for k in range(n)]


def report(name, coils, field=0.020):
    a = field_at_centre(coils)
    for i, label in enumerate("xyz"):
        b = [0.0, 0.0, 0.0]
        b[i] = field
        currents = min_norm_currents(a, b)
        print("%s: %g mT along %s: largest current %.1f A (%s)" % (
            name, field * 1e3, label, max(abs(x) for x in currents), ", ".join("%.1f" % x for x in currents)))


def main():
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config", "systems")
    os.makedirs(out, exist_ok=True)

    three = coils_of([axis(60.0 + 120.0 * k, 90.0 - 69.0) for k in range(3)], distance=0.25, gain=0.547e-3)
    # The axes point at the centre from the coils: the coils sit at -R * axis, below the workspace's equator.
    write_calibration(os.path.join(out, "three_coils.yaml"), "three_coils: a 3-coil system of the Navion class",
                      "three_coils_example", three, half_width=0.06)
    write_limits(os.path.join(out, "three_coils_limits.yaml"), "three_coils_limits: 35 A per coil",
                 "three_coils_example", 35.0, 3)
    report("three_coils", three)

    eight_axes = [axis(45.0 * k, 45.0 if k % 2 == 0 else -20.0) for k in range(8)]
    eight = coils_of(eight_axes, distance=0.15, gain=1.0e-3)
    write_calibration(os.path.join(out, "eight_coils.yaml"),
                      "eight_coils: an 8-coil system of the OctoMag / CardioMag class", "eight_coils_example", eight,
                      half_width=0.05)
    write_limits(os.path.join(out, "eight_coils_limits.yaml"), "eight_coils_limits: 16 A per coil",
                 "eight_coils_example", 16.0, 8)
    report("eight_coils", eight)


def max_field(mscr, name, direction):
    """The largest field [mT] along direction at the centre of config/systems/<name>, by the tool."""
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    system = os.path.join(root, "config", "systems", name + ".yaml")
    limits = os.path.join(root, "config", "systems", name + "_limits.yaml")
    field = ",".join("%.9f" % (1000.0 * x) for x in direction)
    out = subprocess.run([mscr, "currents", "--system", system, "--limits", limits, "--at-m", "0,0,0",
                          "--field-mT", field, "--json"], capture_output=True, text=True)
    return json.loads(out.stdout)["max_field_mT"]


def figure(mscr):
    """docs/system_max_field.svg: one polar panel per example, the x-y plane solid and the x-z plane dashed."""
    size, radius, top, steps = 340, 140.0, 80.0, 120
    panels = []
    for index, (name, title) in enumerate([("three_coils", "three_coils (35 A)"), ("eight_coils", "eight_coils (16 A)")]):
        cx, cy = size * index + size / 2, size / 2 + 20
        parts = ['<text x="%g" y="24" text-anchor="middle" font-size="15">%s</text>' % (cx, title)]
        for ring in (20, 40, 60, 80):
            parts.append('<circle cx="%g" cy="%g" r="%.1f" fill="none" stroke="#ccc"/>' % (cx, cy, radius * ring / top))
            parts.append('<text x="%g" y="%.1f" font-size="10" fill="#888">%d mT</text>' % (
                cx + 3, cy - radius * ring / top - 2, ring))
        parts.append('<line x1="%g" y1="%g" x2="%g" y2="%g" stroke="#ccc"/>' % (cx - radius, cy, cx + radius, cy))
        parts.append('<line x1="%g" y1="%g" x2="%g" y2="%g" stroke="#ccc"/>' % (cx, cy - radius, cx, cy + radius))
        parts.append('<text x="%g" y="%g" font-size="11">x</text>' % (cx + radius + 4, cy + 4))
        for plane, style, label in (((0, 1), "", "y"), ((0, 2), ' stroke-dasharray="5,3"', "z")):
            points = []
            for k in range(steps + 1):
                a = 2.0 * math.pi * k / steps
                d = [0.0, 0.0, 0.0]
                d[plane[0]], d[plane[1]] = math.cos(a), math.sin(a)
                t = max_field(mscr, name, d)
                points.append("%.1f,%.1f" % (cx + radius * t / top * math.cos(a), cy - radius * t / top * math.sin(a)))
            parts.append('<polyline points="%s" fill="none" stroke="#1f5fa8" stroke-width="1.6"%s/>' % (
                " ".join(points), style))
        parts.append('<text x="%g" y="%g" font-size="11">y (solid), z (dashed)</text>' % (cx - 50, cy - radius - 6))
        panels.append("\n".join(parts))
    svg = ('<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif">\n'
           '<rect width="100%%" height="100%%" fill="white"/>\n%s\n</svg>\n') % (2 * size, size + 40, "\n".join(panels))
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "system_max_field.svg")
    with open(path, "w") as f:
        f.write(svg)
    print("wrote", os.path.normpath(path))


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--figure":
        figure(sys.argv[2])
    elif len(sys.argv) == 1:
        main()
    else:
        sys.exit("usage: make_systems.py [--figure MSCR]")
