#!/usr/bin/env python3
"""Writes the air-void decks of thesis 5.4 (Table 5.1): stones of library 2 (AI 570) with the
characteristic gradation curves a-f (0.45-power chart truncated at 22, 30, 36, 41, 46, 56 mm; top
size 76 mm) dropped in layers at 9.81 m/s2 into a 30.5 cm cylinder (thesis 5.4 step 1), shaken by
switching gravity, compacted at -50 m/s2 and trimmed to a fixed height; docs/experiments.md gives
what the decks do, and why. Each contact has its own dashpot (CDMP 0.2) and the time step is set
from the stones generated so far (DTBK 1.0 4 after every batch), so every stage is a span of
simulated time (RUNT), not a cycle count.

  decks/airvoids-<c>.deck        thesis size: 30.5 cm diameter, trimmed at 61 cm
  decks/airvoids-quick-<c>.deck  CI size: the same cylinder and stones, trimmed at 15 cm
  decks/airvoids-smooth-<c>.deck thesis size, prepared frictionless (the accelerated preparation
                                 of thesis 6.1): tan phi = 0 on every pair while the stones fall,
                                 are shaken and compacted, tan 31 deg restored before the trim

Everything below was chosen before any run, and no value is tuned to hit the thesis's numbers.
Run from the repository root; the decks are checked in (the generation points are not random,
the stones' prototypes, sizes and orientations come from `bloks3d run --seed`)."""
import math

CURVES = {"a": 0.022, "b": 0.030, "c": 0.036, "d": 0.041, "e": 0.046, "f": 0.056}
D = 0.076            # top size, m (5.4: 7.6 cm)
POWER = 0.45         # the 0.45-power chart (Eq. 2.1, n = 0.45)
R = 0.1525           # cylinder radius, m (30.5 cm diameter)
CX = CY = 0.4        # cylinder axis
FLOOR = 0.1          # floor height, m
SIDES = 16           # walls: a regular 16-gon of planes around the 30.5 cm circle
KN, KS = 2.0e7, 1.0e7            # 5.4: Kn 20 MN/m, Ks 10 MN/m
TANPHI = math.tan(math.radians(31.0))  # 5.4: theta 31 deg
GAMMA = 26000.0      # unit weight of the stones, N/m3 (specific gravity 2.65)
FRAC = 0.15          # time step fraction of the critical one (as the other decks)
V1 = 0.8601          # mean volume of library 2's prototypes at size 1 (sieve dimension 1)
FAREST = 0.8144      # largest prototype corner distance at size 1
SPACING = 0.13       # generation points at least 2 x (76 mm x 0.8144) + TOLCTC apart
ZETA = 0.2           # CDMP: every contact's damping ratio from its own pair's mass
DT_SAFETY, DT_POINTS = 1.0, 4   # DTBK: the stable step of the lightest stone on 4 points (a face)
DROP_G = 9.81        # 5.4 step 1: the stones are dropped at 9.8 m/s2
LOOSE = 0.30         # a batch is made above the earlier stones packed at this solid fraction
                     # (70% air voids: the fresh top of a heap with friction is looser than
                     # 60%, which let batch 7 of curve a be made inside it), a top size ...
CLEAR = 0.15         # ... and this clearance (m)

SIZES = {
    # name: (trim height above the floor, fill height aimed at, middle region (r, z0, z1) above
    #        the floor, contact stiffness factor, gravity switches, compaction time (s))
    "full": (0.61, 0.80, (0.10, 0.10, 0.50), 1.0, 2, 0.3),
    # CI: trimmed at 15 cm; contacts 10 times softer (a time step sqrt(10) times longer; the
    # overlaps under the -50 m/s2 compaction stay below 0.2% of the smallest stone); one switch.
    "quick": (0.15, 0.22, (0.10, 0.03, 0.12), 0.1, 1, 0.3),
}


def count_cdf(dmin, n=40):
    """GENB LIBRARY draws sizes by count (deck-format.md, docs/gradations.md: the first point
    with p <= cumfrac, linear between points). For the mass to follow the curve
    P(d) = (d^0.45 - dmin^0.45)/(D^0.45 - dmin^0.45), the number density is
    dP/dd / d^3 ~ d^-3.55, whose CDF is F(d) = (dmin^-2.55 - d^-2.55)/(dmin^-2.55 - D^-2.55);
    tabulated at n + 1 sizes equally spaced in P (each segment holds 1/n of the mass)."""
    k = 3.0 - POWER  # exponent of d in the CDF: 3 - 0.45 = 2.55
    a, b = dmin ** -k, D ** -k
    pts = []
    for i in range(n + 1):
        p = i / n
        d = (dmin ** POWER + p * (D ** POWER - dmin ** POWER)) ** (1.0 / POWER)
        pts.append((d, (a - d ** -k) / (a - b)))
    pts[0] = (dmin, 0.0)
    pts[-1] = (D, 1.0)
    return pts


def mean_stone_volume(dmin):
    """Mean stone volume of the count distribution: V1 E[d^3]."""
    k = 3.0 - POWER
    num = (D ** POWER - dmin ** POWER) / POWER
    den = (dmin ** -k - D ** -k) / k
    return V1 * num / den


def init_sizes(curve):
    """INIT's size lines for curve `curve`: ESIZMN ESIZMX BSIZMN BSIZAV, then the gradation by
    count (`count_cdf`)."""
    dmin = CURVES[curve]
    grad = count_cdf(dmin)
    dav = (mean_stone_volume(dmin) / V1) ** (1 / 3)
    return ("// ESIZMN ESIZMX BSIZMN BSIZAV\n%.4f %.3f %.3f %.4f\n"
            "// gradation by count (GENB draws sizes by count; this count curve makes the mass "
            "follow curve %s)\n%d\n%s\n"
            % (0.5 * dmin, D, dmin, dav, curve, len(grad), "\n".join("%.6f %.6f" % p for p in grad)))


def layer_points():
    """Four points per layer at radius 0.09 (the largest stone's bounding sphere clear of the
    walls), alternate layers turned by 45 deg, layers 0.105 m apart: no two bounding spheres
    of the largest stones can meet."""
    r = R - D * FAREST - 0.0015
    out = []
    for turn in (0.0, math.pi / 4):
        out.append([(CX + r * math.cos(turn + k * math.pi / 2), CY + r * math.sin(turn + k * math.pi / 2))
                    for k in range(4)])
    chord = 2 * r * math.sin(math.pi / 8)
    dz = math.sqrt(SPACING ** 2 - chord ** 2)
    return out, dz


def walls():
    lines = ["// floor (z = %.3f) and %d walls tangent to the %.1f cm circle about (%.1f, %.1f)"
             % (FLOOR, SIDES, 200 * R, CX, CY),
             "1 %.4f %.4f %.4f 0 0 1 0" % (CX, CY, FLOOR)]
    for k in range(SIDES):
        t = 2 * math.pi * k / SIDES
        c, s = math.cos(t), math.sin(t)
        lines.append("1 %.6f %.6f 0.5 %.12f %.12f 0 0" % (CX + R * c, CY + R * s, -c, -s))
    return "ABND\n%d\n" % (SIDES + 1) + "\n".join(lines) + "\n"


def deck(curve, size, smooth=False):
    dmin = CURVES[curve]
    trim, fill, (mr, mz0, mz1), kfac, switches, compact = SIZES[size]
    kn, ks = KN * kfac, KS * kfac
    vs = mean_stone_volume(dmin)
    # Stones for a fill of `fill` at 40% air voids (a loose pile), rounded up to whole layers.
    nstones = math.ceil(math.pi * R * R * fill * 0.60 / vs)
    layers, dz = layer_points()
    nlayers = math.ceil(nstones / 4)
    # Batches of at most 16 layers (1.7 m): each falls onto the pile, then the next is made.
    per_batch = 16
    nbatch = math.ceil(nlayers / per_batch)
    # The bottom layer of batch b lies above the pile the earlier batches can make (their mean
    # volume at the solid fraction LOOSE), a top size and CLEAR; the domain reaches above the
    # last batch's top layer.
    area = math.pi * R * R
    gen_z0 = [FLOOR + b * per_batch * 4 * vs / (area * LOOSE) + D + CLEAR for b in range(nbatch)]
    top = gen_z0[-1] + (per_batch - 1) * dz
    iz = math.ceil((top + 0.15) / 0.1)
    name = "airvoids-%s" % curve if size == "full" else "airvoids-quick-%s" % curve
    if smooth:
        name = "airvoids-smooth-%s" % curve
    tp = 0.0 if smooth else TANPHI
    settle = 0.75 if smooth else 0.25   # frictionless stones take longer to come to rest
    grad = count_cdf(dmin)
    out = []
    out.append("""// {name}: air voids of characteristic gradation curve {curve} (thesis 5.4, Table 5.1), bloks3d deck.
// Library 2 (AI 570) stones, mass passing P(d) = (d^0.45 - {dmin_mm:.0f}^0.45)/(76^0.45 - {dmin_mm:.0f}^0.45), d in mm,
// dropped in {nbatch} batch(es) of up to {per_batch} layers (4 stones a layer) into a {dia:.1f} cm
// cylinder (a floor and {sides} walls tangent to the circle, all with the stones' Kn, Ks, tan 31 deg),
// each batch made above the pile and falling at 9.81 m/s2; contact dashpots of damping ratio {zeta} (CDMP),
// the time step from the stones (DTBK {dts:g} {dtp:g}) after each batch; then gravity switched to +9.81 and back {switches} time(s) (shaking), -50 m/s2
// (compaction), stones with a corner above {trim_cm:.0f} cm deleted (EHBK), gravity back to -9.81.{prep}
// {nstones} stones generated ({size} size). Written by decks/gen-airvoids.py; docs/experiments.md.
// Air voids of the trimmed sample (the thesis's measure) and of its middle:
//   air_voids_cylinder(x={cx}, y={cy}, r={r}, z0={floor}, z1={ztrim})
//   air_voids_cylinder(x={cx}, y={cy}, r={mr}, z0={mz0}, z1={mz1})
// Run with: bloks3d run decks/{name}.deck --seed S
// bloks3d-library: ../libraries/lib02.lib
""".format(name=name, curve=curve, dmin_mm=dmin * 1000, nbatch=nbatch, per_batch=per_batch,
           dia=200 * R, sides=SIDES, switches=switches, trim_cm=trim * 100, nstones=nstones, size=size,
           prep="" if not smooth else "\n// Smooth preparation (thesis 6.1's accelerated one): tan phi = 0 on every pair until the trim, then tan 31 deg;\n// each batch gets %g s more to settle." % (settle - 0.25),
           cx=CX, cy=CY, r=R, zeta=ZETA, dts=DT_SAFETY, dtp=DT_POINTS, floor=FLOOR, ztrim="%.2f" % (FLOOR + trim),
           mr=mr, mz0="%.2f" % (FLOOR + mz0), mz1="%.2f" % (FLOOR + mz1)))
    cmds = []
    cmds.append("""INIT
2
// E nu gamma: 0 stones, 1 container (floor and walls)
9.79e7 0.25 {gamma}
2.0e11 0.3 {gamma}
// kn ks tanphi: (0,0) stone-stone, (1,0) stone-container, (1,1): {kwhat}
{kn:.1e} {ks:.1e} {tp:.4f}
{kn:.1e} {ks:.1e} {tp:.4f}
{kn:.1e} {ks:.1e} {tp:.4f}
// gravity
0.0 0.0 -9.81
{sizes}// CTDGRT GLDGRT FRAC POWER2 (no global damping: it would cap the fall speed; CDMP below
// replaces CTDGRT's one dashpot by each pair's own)
0.2 0.0 {frac} 1
// IXBOXES IYBOXES IZBOXES BSIZE
8 8 {iz} 0.1
""".format(gamma=GAMMA, kn=kn, ks=ks,
           kwhat="5.4's Kn, Ks, tan 31 deg" if kfac == 1.0 else
           "5.4's tan 31 deg; Kn, Ks %g of 5.4's (CI scale)" % kfac if not smooth else
           "5.4's Kn, Ks; tan phi 0 until the trim (smooth preparation), then tan 31 deg", tp=tp,
           sizes=init_sizes(curve), frac=FRAC, iz=iz))
    cmds.append(walls())
    cmds.append("CDMP\n%g\n" % ZETA)
    cmds.append("CHNG\nGRAVITY 0.0 0.0 %.2f\n" % -DROP_G)
    left = nstones
    run = lambda seconds, prints: "RUNT\n%g %g %g %g\n" % (seconds, seconds / prints, seconds, seconds)
    for b in range(nbatch):
        n = min(left, per_batch * 4)
        left -= n
        pts = []
        for l in range(math.ceil(n / 4)):
            z = gen_z0[b] + l * dz
            for (x, y) in layers[l % 2]:
                if len(pts) < n:
                    pts.append((x, y, z))
        cmds.append("GENB\nLIBRARY\n%d\n0\n" % len(pts) + "".join("%.4f %.4f %.4f\n" % p for p in pts))
        cmds.append("DTBK\n%g %g\n" % (DT_SAFETY, DT_POINTS))
        # The top layer's fall onto the floor, then `settle` s for the bouncing stones to settle.
        fall = math.sqrt(2 * (pts[-1][2] - FLOOR) / DROP_G) + settle
        cmds.append(run(round(fall, 2), 10))
    for _ in range(switches):
        cmds.append("CHNG\nGRAVITY 0.0 0.0 9.81\n")
        cmds.append(run(0.05, 1))
        cmds.append("CHNG\nGRAVITY 0.0 0.0 -9.81\n")
        cmds.append(run(0.25, 5))
    cmds.append("CHNG\nGRAVITY 0.0 0.0 -50.0\n")
    cmds.append(run(compact, 6))
    if smooth:
        for (i, j) in ((0, 0), (1, 0), (1, 1)):
            cmds.append("CHNG\nCONTACTPROP %d %d %.1e %.1e %.4f\n" % (i, j, kn, ks, TANPHI))
    cmds.append("EHBK\n%.3f\n" % (FLOOR + trim))
    cmds.append("CHNG\nGRAVITY 0.0 0.0 -9.81\n")
    cmds.append(run(0.1, 5))
    text = "".join(out) + "%d\n" % len(cmds) + "".join(cmds)
    open("decks/%s.deck" % name, "w").write(text)
    return name, nstones


if __name__ == "__main__":
    for size in ("quick", "full"):
        for curve in CURVES:
            print(*deck(curve, size))
    for curve in CURVES:
        print(*deck(curve, "full", smooth=True))
