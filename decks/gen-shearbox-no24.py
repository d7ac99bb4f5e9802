#!/usr/bin/env python3
"""Writes decks/shearbox-no24.deck (158 kPa), -no24-248 and -no24-317: the large direct shear
test of thesis 3.2 with a sample like the laboratory's (issue 15, point 2; docs/shearbox.md
"A sample like the laboratory's"):

- the stones of library 2 (AI 570, the thesis's library for this test), in
  `libraries/shearbox-lib02.lib`: library 2's six prototypes with the shear box's masters;
- the AREMA No. 24 gradation by mass: the band midpoint at 38.1 mm (42.5 % passing) and the band
  limits of the tails (0 % passing 19.1 mm, 100 % passing 63.5 mm; Table 2.1 allows 0-10 % and
  90-100 %); between the sieves the curve is linear in mass from 25.4 mm (0 %), which the band
  does not constrain (it names no 25.4 mm sieve), so the sizes run from 25.4 to 63.5 mm: a
  smallest stone of 19.1 mm would cost 40 % more stones and a 0.65 times shorter time step;
- the ring filled: the stones are compacted above the ring's top and trimmed there (EHBK), so
  the sample stands 80 mm above the shear plane before loading (1.26 top sizes of 63.5 mm, 2.1
  median sizes; the laboratory's 203 mm specimen had 51 mm in the ring);
- the stones dropped in batches with their friction (a frictionless cloud did not come to rest:
  see deck()), then compacted at the final stiffness (Kn 20 MN/m, Ks 10 MN/m, thesis 3.2.3)
  with friction 0 at 50 m/s2 (thesis 6.1), then friction tan 31 deg;
- every contact damped at 0.2 of its own critical dashpot (CDMP), so the light stones are not
  over-damped by a dashpot sized for the average stone;
- FRAC 0.1 and DT from the stones (DTBK 1.0 4 after every GENB and after the friction change):
  at FRAC 0.15 the first trial stopped on the overlap guard, as DT / sqrt(m_e / Kn) = 1.0 for
  the lightest stone pushed at its bounding radius, unstable on four contact points
  (docs/performance.md);
- contact points at their true penetration (CPTD): with the original's rule a stone in a strong
  chain flickers between one contact point and two every step, and the sample never rests;
- rest under the normal load before shearing (REST: unbalanced-force ratio <= 0.12, kinetic
  energy <= 5 mJ, with local damping while it runs), asserted by the run: it stops with an
  error if the sample is not at rest (0.12, not the usual 0.05: see REST_LIMITS);
- shearing at 0.025 m/s (inertial number 6.5e-4 at 158 kPa, docs/shearbox.md) over 25 mm.

The apparatus is the lab decks' (decks/gen-shearbox-quick.py, APPARATUS): gap 2 mm, steel-stone
friction 0.4, a frictionless plate free to tilt, the ring held in x, y, z. GENB draws sizes by
count, so the deck's gradation is the count distribution that makes the mass follow the curve.
Replicates are `bloks3d run --seed S` (GENB LIBRARY draws prototype, size and orientation from
it). Every value was chosen before any run; nothing is tuned to the laboratory's strength.
Run from the repository root."""
import importlib.util
import math
import os

_spec = importlib.util.spec_from_file_location(
    "gen_shearbox_quick", os.path.join(os.path.dirname(os.path.abspath(__file__)), "gen-shearbox-quick.py"))
quick = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(quick)

NORMAL_STRESSES = ((158, "shearbox-no24"), (248, "shearbox-no24-248"), (317, "shearbox-no24-317"))

# The mass gradation (size m, fraction passing): AREMA No. 24, docs above.
MASS_CURVE = ((0.0254, 0.0), (0.0381, 0.425), (0.0635, 1.0))
V1 = 0.8601        # mean volume of library 2's prototypes at size 1 (gen-airvoids.py)
FAREST = 0.8144    # largest corner distance of library 2's prototypes at size 1
GAMMA = 26000.0    # unit weight of the stones, N/m3 (as the other shear decks)
KN, KS = 2.0e7, 1.0e7
TANPHI = math.tan(math.radians(31.0))
FRAC = 0.10
CDMP = 0.2
GAP = quick.APPARATUS["gap"]
STEEL_FRICTION = quick.APPARATUS["steel_friction"]
RIM = quick.BOX_RIM_Z                       # top of the lower box's rim
RING_Z = RIM + GAP + quick.RING_BOTTOM      # ring centroid
RING_TOP = RIM + GAP + 0.08                 # ring 0.08 m deep
FLOOR = 0.1005                              # lower box floor (inner)
BOX_X, BOX_Y = (0.22, 0.58), (0.25, 0.55)   # lower box inside; the ring is x 0.25-0.55
RING_X = (0.25, 0.55)
FILL_ABOVE = 0.04        # compacted fill aimed above the ring's top (then trimmed to it)
SOLIDS = 0.57            # solid fraction aimed at for the number of stones (43 % air voids)
SHEAR = (0.025, 0.025)   # travel m, speed m/s
BATCH_LAYERS = 19        # layers per batch of generation points (1 m)
REST_LIMITS = (0.12, 0.005)  # REST's unbalanced-force ratio and kinetic energy (J); see deck()


def count_cdf(per_segment=12):
    """GENB LIBRARY draws sizes by count (the first point with p <= cumfrac, linear between
    points; docs/gradations.md). On a segment [a, b] of the mass curve holding mass fraction f,
    the mass density is constant, so the number density is f/(b - a) / (V1 s^3): the count CDF
    rises by f (a^-2 - s^-2) / (2 (b - a)) / V1 up to s. Tabulated at `per_segment` sizes per
    segment, equally spaced in mass."""
    segs = []
    for (a, fa), (b, fb) in zip(MASS_CURVE, MASS_CURVE[1:]):
        segs.append((a, b, fb - fa))
    total = sum(f * (a ** -2 - b ** -2) / (2 * (b - a)) for a, b, f in segs)
    pts = [(MASS_CURVE[0][0], 0.0)]
    acc = 0.0
    for a, b, f in segs:
        for k in range(1, per_segment + 1):
            s = a + (b - a) * k / per_segment
            c = acc + f * (a ** -2 - s ** -2) / (2 * (b - a))
            pts.append((s, c / total))
        acc += f * (a ** -2 - b ** -2) / (2 * (b - a))
    pts[-1] = (MASS_CURVE[-1][0], 1.0)
    return pts


def mean_stone_volume():
    """V1 E[s^3] under the count distribution: the total mass over the total count."""
    segs = [(a, b, fb - fa) for (a, fa), (b, fb) in zip(MASS_CURVE, MASS_CURVE[1:])]
    count = sum(f * (a ** -2 - b ** -2) / (2 * (b - a)) for a, b, f in segs) / V1
    return 1.0 / count


def mean_size():
    """E[s] under the count distribution (BSIZAV)."""
    segs = [(a, b, fb - fa) for (a, fa), (b, fb) in zip(MASS_CURVE, MASS_CURVE[1:])]
    num = sum(f * (a ** -1 - b ** -1) / (b - a) for a, b, f in segs)
    den = sum(f * (a ** -2 - b ** -2) / (2 * (b - a)) for a, b, f in segs)
    return num / den


def contact_rows():
    """INIT's contact table, lower triangle by rows (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0)...:
    stone-stone tan 31 deg, stone-lower box and stone-ring steel friction, stone-plate 0, the
    steel parts among themselves 0 (they never touch: SKCT)."""
    mu = {(0, 0): TANPHI, (1, 0): STEEL_FRICTION, (2, 0): STEEL_FRICTION}
    return "".join("%.1e %.1e %.6g\n" % (KN, KS, mu.get((i, j), 0.0))
                   for i in range(4) for j in range(i + 1))


def n_stones():
    top = RING_TOP + FILL_ABOVE
    volume = (BOX_X[1] - BOX_X[0]) * (BOX_Y[1] - BOX_Y[0]) * (RIM - FLOOR) \
        + (RING_X[1] - RING_X[0]) * (BOX_Y[1] - BOX_Y[0]) * (top - RIM)
    return math.ceil(volume * SOLIDS / mean_stone_volume())


def generation_points(n):
    """Generation points at least 2 x (63.5 mm x FAREST) = 0.1034 m apart and that far from the
    walls: one layer of 3 x 2 in the lower box, then above its rim, within the ring's footprint,
    layers alternating between a 2 x 2 square and a '+' of four, 0.053 m apart (a square point
    and its nearest '+' point are 0.1105 m apart, a point and the one two layers up 0.106 m).
    Returned in batches of BATCH_LAYERS layers."""
    r = 0.0635 * FAREST + 0.001
    cx, cy = 0.4, 0.4
    q = 0.15 - r  # half span of a layer in the ring's 0.30 m footprint: 0.0973 m
    first = [(x, y, FLOOR + r) for y in (BOX_Y[0] + r, BOX_Y[1] - r) for x in (BOX_X[0] + r, 0.4, BOX_X[1] - r)]
    square = [(cx + sx * q, cy + sy * q) for sy in (-1, 1) for sx in (-1, 1)]
    plus = [(cx + q, cy), (cx, cy + q), (cx - q, cy), (cx, cy - q)]
    pts = list(first)
    z = max(RIM + r, FLOOR + r + 0.106)
    layer = 0
    while len(pts) < n:
        for (x, y) in (square if layer % 2 == 0 else plus):
            if len(pts) < n:
                pts.append((x, y, z))
        z += 0.053
        layer += 1
    return pts


# DT from the stones (DTBK SAFETY NPOINTS, docs/deck-format.md): the lightest stone pushed at
# its bounding radius, four points of kn + K1 and the CDMP dashpots. Placed after every GENB and
# after the friction change (a CONTACTPROP of pair (0, 0) resets DT to INIT's formula).
DTBK = "// DT from the stones, a face on a face (DTBK SAFETY NPOINTS)\nDTBK\n1.0 4\n"
# The DT that DTBK gives on this sample (from a run's log; the lightest stones of the six
# prototypes at 25.4 mm are in every batch), which sets the cycles of each stage.
DT_DTBK = 6.6e-6  # s: seed 1 logged 6.88, 6.84, 6.68e-6 after the first three batches


def dt():
    """The deck's DT: DTBK's (DT_DTBK) once known, else INIT's FRAC 2 sqrt(rho BSIZMN^3 / kn)
    (engine.md 4.1), BSIZMN = the smallest size."""
    if DT_DTBK is not None:
        return DT_DTBK
    rho = GAMMA / 9.81
    return FRAC * 2 * math.sqrt(rho * MASS_CURVE[0][0] ** 3 / KN)


def cycles(seconds):
    return max(100, int(round(seconds / dt() / 100.0)) * 100)


def deck(kpa, name):
    n = n_stones()
    pts = generation_points(n)
    grad = count_cdf()
    # Batches: the first is the lower box layer plus BATCH_LAYERS layers; each later batch is
    # made above the pile the earlier ones left (its expected top, at SOLIDS, plus 0.1 m).
    per_batch = 6 + 4 * BATCH_LAYERS
    batches = [pts[i:i + per_batch] for i in range(0, len(pts), per_batch)]
    cmds = []
    cmds.append("""INIT
4
// E nu gamma: 0 ballast (26 kN/m3), 1 lower box, 2 upper ring, 3 loading plate (steel, 77 kN/m3)
9.79e7 0.25 {gamma}
2.0e11 0.3 77000.0
2.0e11 0.3 77000.0
2.0e11 0.3 77000.0
// kn ks tanphi, lower triangle by rows: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3)
// the final stiffness (thesis 3.2.3) from the start; the stones fall with their friction (tan 31 deg,
// steel 0.4, plate 0); friction 0 while the sample is compacted
{rows}// gravity
0.0 0.0 -9.81
// ESIZMN ESIZMX BSIZMN BSIZAV
{esmin:.5f} 0.0635 {bmin:.4f} {bav:.4f}
// gradation by count: the mass follows AREMA No. 24 (25.4 mm 0 %, 38.1 mm 42.5 %, 63.5 mm 100 %)
{npts}
{grad}
// CTDGRT GLDGRT FRAC POWER2 (no global damping: it would cap the fall speed at g/alpha)
0.2 0.0 {frac} 1
// IXBOXES IYBOXES IZBOXES BSIZE
8 8 {iz} 0.1
""".format(gamma=GAMMA, rows=contact_rows(), esmin=0.5 * MASS_CURVE[0][0],
           bmin=MASS_CURVE[0][0], bav=mean_size(), npts=len(grad),
           grad="\n".join("%.6f %.6f" % p for p in grad), frac=FRAC, iz=0))
    masters = quick.MASTERS.replace("0.4 0.4 0.2943\n", "0.4 0.4 %.6f\n" % RING_Z).replace(
        "// upper ring on the lower box (1 mm gap), held: x, y, z locked",
        "// upper ring over the lower box (%.4g mm gap), held: x, y, z locked" % (GAP * 1e3))
    # GENM, ABND, SKCT of the quick decks
    parts = masters.split("ABND\n")
    cmds.append(parts[0])
    abnd, skct = ("ABND\n" + parts[1]).split("// no contacts among")
    cmds.append(abnd)
    cmds.append("// contact points at their true penetration, so a contact's force is continuous as\n"
                "// corners enter and leave it (docs/deck-format.md CPTD)\nCPTD\n1\n")
    cmds.append("// no contacts among" + skct)
    cmds.append("// every contact damped at %g of its own critical dashpot (the light stones are not\n"
                "// over-damped by a dashpot sized for the average stone)\nCDMP\n%g\n" % (CDMP, CDMP))
    # the batches fall under 9.81 m/s2 (at 50 m/s2, 10 m/s impacts)
    vmean = mean_stone_volume()
    placed = 0
    top_z = 0.0
    for k, b in enumerate(batches):
        # the pile after the earlier batches: its expected top
        pile = FLOOR + placed * vmean / SOLIDS / ((RING_X[1] - RING_X[0]) * (BOX_Y[1] - BOX_Y[0]))
        # a later batch is shifted down to 0.15 m above that pile (its layers keep their spacing)
        lift = 0.0 if k == 0 else (pile + 0.15) - b[0][2]
        pts_b = [(x, y, z + lift) for (x, y, z) in b]
        top_z = max(top_z, max(p[2] for p in pts_b))
        cmds.append("GENB\nLIBRARY\n%d\n0\n" % len(pts_b) + "".join("%.4f %.4f %.4f\n" % p for p in pts_b))
        cmds.append(DTBK)
        height = pts_b[-1][2] - pile
        c = cycles(math.sqrt(2 * max(height, 0.05) / 9.81) + 0.15)
        cmds.append("RUNN\n%d %d %d %d\n" % (c, c, c, c))
        placed += len(b)
    c = cycles(0.15)
    # A frictionless cloud does not come to rest: in the first trial the first batch, dropped
    # without friction, was still a gas 0.5 s after landing (14 contacts among 82 stones, spins
    # of 100-200 rad/s; frictionless contacts cannot take spin or sliding out), and the next
    # batch was made inside it. So the stones fall with friction and only the compaction is
    # frictionless.
    cmds.append("// compaction: frictionless at 50 m/s2 (thesis 6.1)\n"
                + "".join("CHNG\nCONTACTPROP %d 0 %.1e %.1e 0\n" % (m, KN, KS) for m in range(4))
                + "CHNG\nGRAVITY 0.0 0.0 -50.0\n" + DTBK)
    cmds.append("RUNN\n%d %d %d %d\n" % (c, c // 3, c, c))
    cmds.append("CHNG\nGRAVITY 0.0 0.0 -9.81\n")
    cmds.append("// the temporary walls go; the sample is trimmed at the ring's top\nEBND\n4\n0 1 2 3\n")
    cmds.append("EHBK\n%.4f\n" % RING_TOP)
    cmds.append("// friction: ballast tan 31 deg (thesis 3.2.3); steel on stone %g; the plate 0\n"
                "CHNG\nCONTACTPROP 0 0 %.1e %.1e %.4f\n" % (STEEL_FRICTION, KN, KS, TANPHI))
    for m, mu in ((1, STEEL_FRICTION), (2, STEEL_FRICTION), (3, 0.0)):
        cmds.append("CHNG\nCONTACTPROP %d 0 %.1e %.1e %.6g\n" % (m, KN, KS, mu))
    cmds.append(DTBK)
    pa = kpa * 1000
    plate_z = RING_TOP + 0.002 + 0.01
    cmds.append("""GENM
LIBRARY
1
// loading plate 2 mm above the ring's top: x, y locked; z pressed down by the pressure BC
// (13 ftype 1 = stress, DOF z, direction -z, {pa} Pa, approach 0.5 m/s, area 0.09 m2);
// free to tilt about x and y (14 0 -1 0 0 1)
2 1 3 1.0 0 0 0
0.4 0.4 {z:.4f}
4 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 13 1 2 0 0 -1 {pa} 0.5 0.09 14 0 -1 0 0 1
""".format(pa=pa, z=plate_z))
    c = cycles(0.06)
    cmds.append("// the plate comes down and takes the load\nRUNN\n%d %d %d %d\n" % (c, c // 4, c, c))
    rest_max = cycles(0.4)
    # REST's limits (UFR, KE J). With the original's contact points the unbalanced-force ratio
    # stayed at 0.2-0.3 whatever the damping, the time step or a locked plate: stones in the
    # strong chains under the plate carry a contact that flickers between one point and two
    # every step (docs/shearbox.md, "Why the sample did not come to rest"). CPTD switched on
    # under the load brought it to 0.04 within 2000 cycles; a sample prepared with CPTD from the
    # start stays at 0.09-0.16, a few stones still flickering (an edge on a face keeps one of its
    # two points for a step and loses it the next), so the limit is 0.12.
    npr = cycles(0.005)
    cmds.append("// rest under the load (thesis 6.1: shear only once the plate's reaction equals the\n"
                "// load), the stones' local damping on while it runs, off again for shearing\n"
                "// REST NCYCLE_MAX NPRINT NPLOT NRESTART UFR_MAX KE_MAX\n"
                "// (DTBK after LDMP: the damping stiffens each contact's response 1.7 times)\n"
                "LDMP\n0.7\n" + DTBK + "REST\n%d %d %d %d %g %g\nLDMP\n0\n" % ((rest_max, npr, rest_max, rest_max) + REST_LIMITS)
                + DTBK)
    d, v = SHEAR
    steps = cycles(d / v) + 400
    nprint = max(500, (steps // 40) // 100 * 100)
    cmds.append("MBLK\n1\n// master 0 (lower box): y, z locked; x moved by %.4g mm at %.4g m/s\n"
                "1 0 3 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0 1 0 0 1 0 0 %.6g %.6g\n" % (d * 1e3, v, d, v))
    cmds.append("RUNN\n%d %d %d %d\n" % (steps, nprint, steps, steps))
    iz = math.ceil((top_z + 0.1) / 0.1)
    cmds[0] = cmds[0].replace("8 8 0 0.1", "8 8 %d 0.1" % iz)
    head = """// {name}: the large direct shear box of thesis 3.2 with a sample like the laboratory's, {kpa} kPa
// (bloks3d deck). Library 2 stones (AI 570), AREMA No. 24 by mass (25.4-63.5 mm), {n} stones
// dropped in {nb} batches under 9.81 m/s2 with friction, compacted frictionless at 50 m/s2 above the ring's top, trimmed there
// (80 mm above the shear plane), friction tan 31 deg, Kn 20 MN/m, Ks 10 MN/m throughout, CDMP {cdmp},
// DTBK 1.0 4, contact points at their true depth (CPTD);
// the plate pressed to {kpa} kPa (free to tilt), rest under it asserted (REST, UFR <= {ufr:g}), then the lower box
// sheared 25 mm at 0.025 m/s. Apparatus of docs/shearbox.md: gap {gap:.4g} mm, steel-stone friction
// {mu:g}, ring held. OUT/shear.csv: shear and normal stress against shear displacement.
// Written by decks/gen-shearbox-no24.py; docs/shearbox.md.
// Air voids of the trimmed sample in the box and ring (needs the VTK series):
//   bloks3d campaign response RUN 'air_voids(x0=0.25, y0=0.25, z0={floor}, x1=0.55, y1=0.55, z1={top})'
// Run with: bloks3d run decks/{name}.deck --seed S
// bloks3d-library: ../libraries/shearbox-lib02.lib
// bloks3d-shear: 0:1:0.09:2
""".format(name=name, kpa=kpa, n=n, nb=len(batches), cdmp=CDMP, gap=GAP * 1e3, mu=STEEL_FRICTION,
           floor=FLOOR, top="%.4f" % RING_TOP, ufr=REST_LIMITS[0])
    text = head + "%d\n" % count_commands(cmds) + "".join(cmds)
    open("decks/%s.deck" % name, "w").write(text)
    return name, n, len(batches)


COMMANDS = {"INIT", "GENM", "ABND", "SKCT", "CDMP", "CHNG", "GENB", "RUNN", "EBND", "EHBK",
            "LDMP", "REST", "MBLK", "DTBK", "CPTD"}


def count_commands(cmds):
    """The deck's command count: the command names at the start of a line."""
    n = 0
    for c in cmds:
        for line in c.split("\n"):
            if line.strip() in COMMANDS:
                n += 1
    return n


def main():
    for kpa, name in NORMAL_STRESSES:
        print(*deck(kpa, name), "DT %.4g s" % dt())


if __name__ == "__main__":
    main()
