#!/usr/bin/env python3
"""Writes the synthetic photometry files under cases/ from their defining formulas, so every
number in them can be regenerated and checked (docs/photometry.md).

  cases/validation/v5_lambertian.ies  V5: I = 1000 cos(gamma) cd below the horizon, 0 above
  cases/validation/v5_lambertian.ldt  the same as EULUMDAT (cd/klm of a 1000 pi lm lamp)
  cases/office/downlight.ies          a 3000 lm LED downlight, I = I0 cos^2.5(gamma)
  cases/office/linear.ldt             a 1.2 m linear pendant, 4000 lm, 85 % down / 15 % up

Run from the repository root: python3 scripts/make_photometry.py
"""
import math
import os

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def write(path, lines):
    with open(os.path.join(ROOT, path), "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def wrap(values, per_line=10, fmt="{:.4f}"):
    out = []
    for k in range(0, len(values), per_line):
        out.append(" ".join(fmt.format(v) for v in values[k:k + per_line]))
    return out


def ies(path, keywords, lumens, gammas, cs, table, watts):
    lines = ["IESNA:LM-63-2002"]
    lines += ["[{}] {}".format(k, v) for k, v in keywords]
    lines.append("TILT=NONE")
    # lamps, lumens/lamp, multiplier, n vertical, n horizontal, type C, metres, w, l, h
    lines.append("1 {} 1.0 {} {} 1 2 0.0 0.0 0.0".format(lumens, len(gammas), len(cs)))
    lines.append("1.0 1.0 {}".format(watts))  # ballast factor, future use, input watts
    lines += wrap(gammas, 19, "{:g}")
    lines += wrap(cs, 19, "{:g}")
    for row in table:
        lines += wrap(row)
    write(path, lines)


def ldt(path, ident, isym, mc, ng, dg, name, dims, lorl, dff, lamp_flux, watts, cs, gammas,
        planes):
    lines = [ident, "1" if isym == 1 else "2", str(isym), str(mc), "{:g}".format(360.0 / mc),
             str(ng), "{:g}".format(dg), "synthetic", name, "exitance-" + os.path.basename(path),
             os.path.basename(path), "2026-12-12 exitance"]
    lines += ["{:g}".format(d) for d in dims]  # luminaire L, W, H; luminous area L, W, H x 4
    lines += ["{:.1f}".format(dff), "{:.1f}".format(lorl), "1.0", "0.0"]
    lines += ["1", "1", "LED", "{:.4f}".format(lamp_flux), "4000", "80", "{:g}".format(watts)]
    lines += ["0.000"] * 10  # direct ratios: not used here
    lines += ["{:g}".format(c) for c in cs]
    lines += ["{:g}".format(g) for g in gammas]
    for row in planes:
        lines += ["{:.6f}".format(v) for v in row]
    write(path, lines)


def main():
    gammas = [5.0 * k for k in range(37)]  # 0 .. 180 by 5 degrees

    # V5: Lambertian below the horizon.
    i0 = 1000.0
    lam = [i0 * math.cos(math.radians(g)) if g <= 90.0 else 0.0 for g in gammas]
    lam = [max(0.0, v) if abs(v) > 1e-9 else 0.0 for v in lam]
    ies("cases/validation/v5_lambertian.ies",
        [("TEST", "V5 of docs/validation.md: I = 1000 cos(gamma) cd for gamma <= 90, 0 above"),
         ("MANUFAC", "exitance (synthetic)"), ("LUMINAIRE", "Lambertian downward emitter"),
         ("ISSUEDATE", "2026-12-12")],
        "{:.4f}".format(math.pi * i0), gammas, [0.0], [lam], 0.0)
    flux = math.pi * i0  # the lamp: cd/klm = I / (flux / 1000)
    ldt("cases/validation/v5_lambertian.ldt",
        "exitance synthetic V5 (docs/validation.md): I = 1000 cos(gamma) cd, gamma<=90",
        1, 24, 37, 5.0, "Lambertian downward emitter", [0, 0, 0, 0, 0, 0, 0, 0, 0], 100.0,
        100.0, flux, 0.0, [15.0 * k for k in range(24)], gammas,
        [[v * 1000.0 / flux for v in lam]])

    # Office downlight: I0 cos^m, m = 2.5 (a medium-beam reflector, 0 above the horizon),
    # scaled to 3000 lm: flux = 2 pi I0 / (m + 1).
    m = 2.5
    i0 = 3000.0 * (m + 1.0) / (2.0 * math.pi)
    down = [i0 * math.cos(math.radians(g)) ** m if g < 90.0 else 0.0 for g in gammas]
    ies("cases/office/downlight.ies",
        [("TEST", "synthetic: I = I0 cos^2.5(gamma), I0 = 3000 lm * 3.5 / 2 pi"),
         ("MANUFAC", "exitance (synthetic)"), ("LUMCAT", "DL-3000-830"),
         ("LUMINAIRE", "recessed LED downlight, 3000 lm, 81 degree beam (half peak)"),
         ("LAMP", "LED module 3000 lm 3000 K"), ("ISSUEDATE", "2026-12-12")],
        "3000", gammas, [0.0], [down], 24.0)

    # Linear pendant, 1.2 m along C90-C270 (EULUMDAT convention for linear luminaires).
    # Downward part: transverse plane C0 a broad cos^1 curve, axial plane C90 a narrower
    # cos^2 one, blended as cos^2(C) T + sin^2(C) L; upward part: 15 % of the flux as a
    # cos(180 - gamma) lobe. Each part is scaled so the whole emits 4000 lm (LOR 100 %).
    cs = [15.0 * k for k in range(24)]
    quadrant = [c for c in cs if c <= 90.0]

    def shape(c, g):
        cc = math.cos(math.radians(c)) ** 2
        if g < 90.0:
            x = math.cos(math.radians(g))
            return ("down", cc * x + (1.0 - cc) * x ** 2)
        if g > 90.0:
            return ("up", -math.cos(math.radians(g)))
        return ("down", 0.0)

    # Flux of each part for unit amplitude, by the same midpoint quadrature on a fine grid.
    parts = {"down": 0.0, "up": 0.0}
    n = 720
    for i in range(n):
        c = 360.0 * (i + 0.5) / n
        for j in range(n):
            g = 180.0 * (j + 0.5) / n
            part, v = shape(c, g)
            parts[part] += v * math.sin(math.radians(g)) * math.radians(360.0 / n) * \
                math.radians(180.0 / n)
    lamp_flux = 4000.0
    amp = {"down": 0.85 * lamp_flux / parts["down"], "up": 0.15 * lamp_flux / parts["up"]}
    planes = []
    for c in quadrant:
        row = []
        for g in gammas:
            part, v = shape(c, g)
            row.append(amp[part] * v * 1000.0 / lamp_flux)  # cd/klm
        planes.append(row)
    ldt("cases/office/linear.ldt",
        "exitance synthetic linear pendant: 85 % direct (batwing-free), 15 % indirect",
        4, 24, 37, 5.0, "LED linear pendant 1200 mm, 4000 lm",
        [1200, 60, 50, 1150, 50, 0, 0, 0, 0], 100.0, 85.0, lamp_flux, 32.0, cs, gammas, planes)


if __name__ == "__main__":
    main()
