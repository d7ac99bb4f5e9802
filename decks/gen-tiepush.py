#!/usr/bin/env python3
"""Writes the tie lateral pull-out decks of thesis 6.3 (Fig. 6.11, Fig. 6.13): a smooth and a
checkerboard-textured tie pushed sideways (along its length, across the track) over a bed of
angular ballast, the lateral resistance S being the largest reaction against the push.

    decks/tiepush-quick-smooth.deck      decks/tiepush-quick-textured.deck     (a tie with an end)
    decks/tiepush-endless-smooth.deck    decks/tiepush-endless-textured.deck   (CI: an endless
        tie, periodic along its length: base and cribs, no end, no shoulder)
    decks/tiepush-rigid-bed-smooth.deck  decks/tiepush-rigid-bed-textured.deck (CI: the
        measure on a fixed block, where it must read Coulomb's mu N)

    examples/tamping/{before,after}.deck.in and .toml  (thesis 6.3 Fig. 6.12: the endless
        smooth tie's pull-out under 3000 N before and after tamping, for libraries 1 and 4)

The two decks of a pair are the same text up to the tie, so with the same --seed they build the
same bed (GENB LIBRARY draws from the run's seed), and a smooth and a textured replicate of one
seed differ only by the texture: a paired comparison. examples/tie-pullout/ runs both as
campaigns with replicates; tests/tiepush.rs asserts the thesis's trend on the endless pair.

The procedure (thesis 6.3, steps 1-3 and 6, before any tamping):
1. the stones are generated on a lattice and fall under gravity onto the base;
2. the stone surfaces are made frictionless and gravity goes to 50 m/s^2: the bed compacts;
3. the tie is placed above the bed and settles into it, still frictionless at 50 m/s^2; then
   the friction comes back (tan 35 deg), gravity goes back to 9.81 m/s^2 and the tie is pressed
   by its vertical load;
4. the tie is pushed along its length at a constant speed (x held, z under the load); the
   reaction against the push (masters.csv fy_mean) is the lateral resistance.
The thesis compacts the bed at friction 0 by pressing a rigid plate on it; the quick deck
compacts it by the 50 m/s^2 gravity alone (a frictionless bed levels itself) and says so here.

Choices made before running (none tuned to a result), the quick deck at about half scale:
- stones: libraries/tie-ai630.lib (AI 630, F&E 1:1, written by `bloks3d shape generate --ai 630
  --fe 1.0 --count 6 --seed 6300`), the thesis's "AI=630, F&E 1 to 1, theta = 35 deg"; sizes
  32-38 mm (the upper part of the No. 4 gradation, 19-38 mm: smaller stones would not fit CI);
  Kn 2 MN/m, Ks 1 MN/m, tan 35 deg = 0.7002 between stones and between stones and tie (the thesis
  names one surface friction; the tie's is taken equal, so the texture adds only geometry);
- the bed: 0.28 m along the track (x) x 0.42 m across it (y), frictionless walls (the planes of
  symmetry between ties and at the track centre, and the box end beyond the shoulder) on a
  rough rigid base (tan 35 deg: on a frictionless floor the whole bed slides with the tie),
  192 stones, about 0.13 m deep; the cribs beside the tie are 0.09 m wide (2.4 stones: with
  1.5 stones the stones jam between the tie's side and the wall);
- the tie: a 0.10 x 0.25 x 0.05 m segment (the thesis's half tie is 0.203 x 1.295 x 0.178 m),
  2400 kg/m^3, from y = 0.102 to 0.352 (2 mm from the wall at the track centre, 0.17 m of
  shoulder bed ahead of its other end); the endless tie is 0.10 m wide over the whole period;
- the texture: a checkerboard of 50 mm squares on the bottom, every other one raised by 15 mm
  (5 of the 10 squares), the squares being blocks of the tie's master. A recess must be able
  to take a stone; the first choice, 25 mm squares raised 10 mm, could only be bridged by the
  32-38 mm stones (its trial runs are in docs/experiments.md);
- the contact dashpots: CDMP 0.2 (each pair damped at 0.2 of its own critical value; with the
  original's one dashpot for all pairs a textured run stopped on the energy guard);
- the load: the thesis's 5000 N on the half tie's bottom (1.295 x 0.203 m, 19.0 kPa) taken
  over the segment's 0.10 x 0.25 m: 475 N, over the endless tie's 0.10 x 0.40 m: 760 N (its
  weight adds); the pull-out before and after tamping: 3000 N, 11.4 kPa, 456 N;
- the push: 25 mm at 0.02 m/s (the thesis: 0.2 m at 0.01 m/s; inertial number about 1.5e-3)."""
import argparse
import os
import random
from importlib.util import module_from_spec, spec_from_file_location

_spec = spec_from_file_location("ght", __file__.replace("gen-tiepush.py", "gen-halftrack.py"))
_ght = module_from_spec(_spec)
_spec.loader.exec_module(_ght)
box_block = _ght.box_block

TAN35 = 0.7002
BOX = (0.1, 0.38, 0.1, 0.52)  # x0 x1 y0 y1 (m)
FLOOR = 0.1
SIZE = (0.032, 0.038)  # m, uniform by count
# The farthest corner of a tie-ai630 prototype from its centroid is at most 0.866 sieve sizes
# (a unit-sieve prism, corners at +-0.5): 0.0329 m at 38 mm. The lattice keeps 0.035 m from the
# walls and 0.07 m between centroids, so no two bodies start in contact.
PITCH = 0.07
LAYERS = 8
TIE = {"size": (0.10, 0.25, 0.05), "y0": 0.102, "load": 475.0}
SQUARE, RAISE = 0.05, 0.015
TIE_BOTTOM = 0.30  # m: the tie's (or its texture's) lowest face when it is placed
PUSH = (0.025, 0.02)  # m, m/s

DT = 4.1676e-5  # s: the deck's DT (FRAC 0.1, kn 2 MN/m, BSIZMN 0.032, 26 kN/m3), run.log
DROP_S, COMPACT_S, CONSOLIDATE_S, LOAD_S = 0.6, 0.15, 0.2, 0.1
NPRINT = 250


def cycles(seconds):
    return int(round(seconds / DT))


# The endless variant: the tie spans a periodic axis along its length (y), PBND over
# [ENDLESS_Y0, ENDLESS_Y1): an endless tie over an endless bed, no tie end and no shoulder. The
# bed is 6 lattice columns across the period (pitch 0.0667 m > 2 x 0.0329 m), the tie four
# 0.10 m pieces of one master (each well under half the period, so the stones meet the
# nearest image of each: docs/engine.md 4.9) with 16 squares beneath it, 8 raised.
ENDLESS_Y = (0.1, 0.5)
ENDLESS_LOAD = 760.0  # N: 19.0 kPa over 0.10 x 0.40 m


def lattice(seed, endless=False):
    """LAYERS layers of 4 x 6 points, jittered along x and y by up to 1 mm."""
    rng = random.Random(seed)
    x0, y0 = BOX[0], BOX[2]
    pitch_y = (ENDLESS_Y[1] - ENDLESS_Y[0]) / 6 if endless else PITCH
    first_y = ENDLESS_Y[0] + 0.5 * pitch_y if endless else y0 + 0.035
    pts = []
    for k in range(LAYERS):
        z = FLOOR + 0.035 + PITCH * k
        for j in range(6):
            for i in range(4):
                pts.append((x0 + 0.035 + PITCH * i + rng.uniform(-0.001, 0.001),
                            first_y + pitch_y * j + rng.uniform(-0.001, 0.001), z))
    return pts


HEAD = """// tiepush-{kind}: {what} {segment} pushed sideways over a bed of angular ballast
// (thesis 6.3, tie lateral pull-out, Fig. 6.11 and 6.13; written by decks/gen-tiepush.py, which
// says what each value is and why). Stages: {stones} stones dropped, friction off and gravity
// 50 m/s2 (the bed compacts), the tie placed (it settles into the frictionless bed), friction on
// (tan 35 deg), gravity 9.81, {load:.0f} N on the tie, then the tie pushed {push_mm:.0f} mm along
// its length (+y) at {speed} m/s.
// masters.csv: master 0 is the tie; its fy_mean while pushed (from cycle {push_from}, the last
// print at cycle {last}) is the reaction of the bed, the largest being the lateral resistance S:
//   bloks3d campaign response RUN 'lateral_resistance(master=0, axis=+y, from_cycle={push_from})'
// bloks3d-library: ../libraries/tie-ai630.lib
{ncmd}
INIT
4
// E nu gamma: 0 ballast, 1 walls, 2 tie (concrete), 3 floor (the rigid base)
5.0e9 0.25 26000.0
2.0e11 0.3 77000.0
3.0e10 0.2 24000.0
3.0e10 0.2 24000.0
// kn ks tanphi: (0,0) ballast; (1,0) frictionless walls; (1,1); (2,0) tie on ballast; (2,1)
// (2,2); (3,0) ballast on the rough base; (3,1) (3,2) (3,3)
2.0e6 1.0e6 {tan}
2.0e6 1.0e6 0.0
2.0e6 1.0e6 0.0
2.0e6 1.0e6 {tan}
2.0e6 1.0e6 0.0
2.0e6 1.0e6 0.0
2.0e6 1.0e6 {tan}
2.0e6 1.0e6 0.0
2.0e6 1.0e6 0.0
2.0e6 1.0e6 0.0
// gravity
0.0 0.0 -9.81
// ESIZMN ESIZMX BSIZMN BSIZAV
{s0} {s1} {s0} 0.035
// gradation: uniform {mm0:.0f}-{mm1:.0f} mm
2
{s0} 0.0
{s1} 1.0
// CTDGRT GLDGRT FRAC POWER2
0.2 0.0 0.1 1
// IXBOXES IYBOXES IZBOXES BSIZE
16 16 16 0.05
{walls}"""

WALLS = """ABND
5
// the rough base (material 3) and four frictionless walls
3 0.2 0.3 {floor} 0 0 1 0
1 {x0} 0.3 0.3 1 0 0 0
1 {x1} 0.3 0.3 -1 0 0 0
1 0.2 {y0} 0.3 0 1 0 0
1 0.2 {y1} 0.3 0 -1 0 0
"""

ENDLESS_WALLS = """ABND
3
// the rough base (material 3) and the two frictionless walls along the tie (between ties)
3 0.2 0.3 {floor} 0 0 1 0
1 {x0} 0.3 0.3 1 0 0 0
1 {x1} 0.3 0.3 -1 0 0 0
// along the tie (y) the bed and the tie repeat with period {py0} to {py1}: an endless tie
PBND
2 {py0} {py1}
"""


def tie_blocks(textured, endless=False, bottom=TIE_BOTTOM):
    """The tie's GENB FILE blocks (material 2, joining master 0): the body (four pieces along
    the period when endless), and for the textured tie the raised squares of the checkerboard
    beneath it."""
    (lx, ly, lz), y0 = TIE["size"], TIE["y0"]
    if endless:
        y0, ly = ENDLESS_Y[0], ENDLESS_Y[1] - ENDLESS_Y[0]
    cx = 0.5 * (BOX[0] + BOX[1])
    base = bottom + (RAISE if textured else 0.0)
    pieces = 4 if endless else 1
    blocks = [box_block((cx, y0 + (k + 0.5) * ly / pieces, base + 0.5 * lz),
                        (lx, ly / pieces, lz), 0, 2, 0) for k in range(pieces)]
    if textured:
        nx, ny = int(round(lx / SQUARE)), int(round(ly / SQUARE))
        for j in range(ny):
            for i in range(nx):
                if (i + j) % 2 == 0:
                    centre = (cx - 0.5 * lx + (i + 0.5) * SQUARE,
                              y0 + (j + 0.5) * SQUARE, bottom + 0.5 * RAISE)
                    blocks.append(box_block(centre, (SQUARE, SQUARE, RAISE), 0, 2, 0))
    return blocks


def tie(textured, first_block, endless=False, bottom=TIE_BOTTOM):
    blocks = tie_blocks(textured, endless, bottom)
    n = len(blocks)
    what = "body and %d raised squares" % (n - 1) if textured else "body"
    out = "// the tie (master 0, blocks %d-%d: %s), material 2\n" % (
        first_block, first_block + n - 1, what)
    out += "GENB\nFILE\n%d\n" % n + "".join(blocks)
    out += "GENM\nFILE\n1\n%d %d 1 2\n" % (n, 8 * n)
    for k in range(n):
        out += "%d %s\n" % (first_block + k, " ".join(str(8 * k + c) for c in range(8)))
    out += "// x, y locked, z free: it settles onto the bed\n"
    out += "2 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0\n"
    return out


def deck(textured, seed=6300, endless=False, load=None, tamp=False, kind=None,
         compact_s=COMPACT_S, tie_bottom=TIE_BOTTOM, consolidate_s=CONSOLIDATE_S):
    """The deck text; `load` overrides the vertical load, `tamp` inserts TAMPING after the
    load stage; `deck.push` is set to (first, last print) cycle of the push."""
    kind = kind or ("endless-" if endless else "quick-") + ("textured" if textured else "smooth")
    pts = lattice(seed, endless)
    load = load or (ENDLESS_LOAD if endless else TIE["load"])
    body = "GENB\nLIBRARY\n%d\n0\n" % len(pts) + "".join("%.4f %.4f %.4f\n" % p for p in pts)
    body += "// every contact damped at 0.2 of its own critical dashpot\nCDMP\n0.2\n"
    n = cycles(DROP_S)
    body += "// the stones fall under 9.81 m/s2\nRUNN\n%d %d %d %d\n" % (n, NPRINT, n, n)
    n = cycles(compact_s)
    body += ("// thesis 6.3 step 2: frictionless stones (and tie), compacted at 50 m/s2\n"
             "CHNG\nCONTACTPROP 0 0 2.0e6 1.0e6 0.0\nCHNG\nCONTACTPROP 2 0 2.0e6 1.0e6 0.0\n"
             "CHNG\nGRAVITY 0.0 0.0 -50.0\nRUNN\n%d %d %d %d\n" % (n, NPRINT, n, n))
    body += "// thesis 6.3 step 3: the tie placed above the bed, still frictionless at 50 m/s2\n"
    body += tie(textured, len(pts), endless, tie_bottom)
    n = cycles(consolidate_s)
    body += "RUNN\n%d %d %d %d\n" % (n, NPRINT, n, n)
    body += ("// friction back (tan 35 deg), gravity 9.81, the tie pressed by its load\n"
             "CHNG\nCONTACTPROP 0 0 2.0e6 1.0e6 %s\nCHNG\nCONTACTPROP 2 0 2.0e6 1.0e6 %s\n"
             "CHNG\nGRAVITY 0.0 0.0 -9.81\n" % (TAN35, TAN35))
    body += "MBLK\n1\n// x, y locked; %.0f N down on z\n" % load
    body += "1 0 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 2 0 2 0 0 -1 %.0f 0\n" % load
    n = cycles(LOAD_S)
    body += "RUNN\n%d %d %d %d\n" % (n, NPRINT, n, n)
    push_from = cycles(DROP_S) + cycles(compact_s) + cycles(consolidate_s) + n
    if tamp:
        text, spent = tamping(len(pts) + (4 if endless else 1), load)
        body += text
        push_from += spent
    dist, speed = PUSH
    body += "MBLK\n1\n// x locked; pushed %.3f m along +y at %.3f m/s; %.0f N down on z\n" % (
        dist, speed, load)
    body += "1 0 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 %.3f %.3f 2 0 2 0 0 -1 %.0f 0\n" % (dist, speed, load)
    n = cycles(dist / speed) + 2 * NPRINT
    body += "RUNN\n%d %d %d %d\n" % (n, NPRINT, n, n)
    last = push_from + NPRINT * (n // NPRINT)
    deck.push = (push_from, last)
    commands = ("GENM", "CHNG", "GENB", "RUNN", "MBLK", "CDMP")
    ncmd = (3 if endless else 2) + sum(1 for line in body.splitlines() if line in commands)
    x0, x1, y0, y1 = BOX
    walls = (ENDLESS_WALLS if endless else WALLS).format(
        floor=FLOOR, x0=x0, x1=x1, y0=y0, y1=y1, py0=ENDLESS_Y[0], py1=ENDLESS_Y[1])
    what = ("an endless " if endless else "a ") + (
        "checkerboard-textured" if textured else "smooth")
    head = HEAD.format(kind=kind, what=what, walls=walls, stones=len(pts),
                       segment="tie (periodic along its length, PBND)" if endless else "tie segment",
                       load=load, push_mm=dist * 1000, speed=speed, push_from=push_from, last=last,
                       ncmd=ncmd, tan=TAN35, s0=SIZE[0], s1=SIZE[1], mm0=SIZE[0] * 1000,
                       mm1=SIZE[1] * 1000, floor=FLOOR, x0=x0, x1=x1, y0=y0, y1=y1)
    return head + body


# Tamping (thesis 6.3 steps 4-5) of the endless smooth tie's bed: the tie raised, two tines per
# crib (steel plates 0.015 x 0.06 x 0.11 m with a 40 mm wedge tip, material 3: rough, tan 35
# deg on the stones; flat-bottomed plates pushed the stones down instead of aside and went
# into the bed only 0-6 cm at 1500 N) at
# y = 0.2 and 0.4 in the middle of each crib, made above the bed and pushed down at up to
# 0.5 m/s for as long as it takes to sink 0.27 m (to 0.05 m above the base) unresisted, with at
# most 1500 N per crib (a driven tine crushed the stones it trapped against the base: library 4,
# seeds 6300 and 6302, stopped by the overlap guard),
# squeezed 0.03 m toward the tie while vibrating vertically at 35 Hz (2 mm amplitude) for the
# thesis's 2 s, withdrawn, and the tie put back under its load. The tines are masters 1 (the
# crib at x0) and 2 (at x1).
TINE = (0.015, 0.06, 0.11)  # the plate; its wedge tip adds TINE_TIP below
TINE_TIP = 0.04
TINE_Y = (0.2, 0.4)
TINE_BOTTOM = 0.42
# Library 1's frictionless near-cubes still bounce after 0.15 s at 50 m/s^2 (kinetic energy
# 2-7 J, corners up to z = 0.38 m, seed 6300): the tamping decks compact for 0.6 s, place the
# tie higher and let it settle for 0.4 s.
TAMPING_COMPACT_S = 0.6
TAMPING_TIE_BOTTOM = 0.40
TAMPING_CONSOLIDATE_S = 0.4
TAMP = {"lift": (0.15, 0.75), "insert": (0.27, 0.5), "insert_force": 1500.0, "squeeze": (0.03, 2.0),
        "vibration": (0.002, 35.0), "withdraw": (0.35, 1.0), "settle": 0.3}


def wedge_block(centre, width, length, height, master, mat):
    """A GENB FILE rigid wedge joining `master`: a triangular prism along y, its top face
    `width` (x) by `length` (y), tapering over `height` to an edge along y at the bottom;
    corners relative to its centroid (a third of the height below the top)."""
    zt, zb = height / 3.0, -2.0 * height / 3.0
    w, l = 0.5 * width, 0.5 * length
    out = "2 0 6 %d 5 %d\n%.4f %.4f %.4f\n" % ((master, mat) + tuple(centre))
    for c in ((-w, -l, zt), (w, -l, zt), (w, l, zt), (-w, l, zt), (0.0, -l, zb), (0.0, l, zb)):
        out += "%.5f %.5f %.5f\n" % c
    out += "4 0 1 2 3\n3 0 4 1\n3 3 2 5\n4 1 4 5 2\n4 0 3 5 4\n"
    out += "3 1 3 4\n3 0 2 4\n3 1 3 5\n3 0 2 5\n3 0 1 5\n3 2 3 4\n"
    return out


def tamping(first_block, load):
    """The tamping stages after the load stage; returns (text, cycles)."""
    x0, x1 = BOX[0], BOX[1]
    crib = 0.5 * (x1 - x0 - TIE["size"][0])
    xs = (x0 + 0.5 * crib, x1 - 0.5 * crib)
    spent = 0
    out = "// thesis 6.3 step 4: tamping. The tie raised %.2f m (x, y locked)\n" % TAMP["lift"][0]
    d, v = TAMP["lift"]
    out += "MBLK\n1\n1 0 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 %.3f %.3f\n" % (d, v)
    n = cycles(d / v) + NPRINT
    out += "RUNN\n%d %d %d %d\n" % (n, NPRINT, n, n)
    spent += n
    out += ("// the tines: masters 1 and 2, two each, material 3: a plate with a wedge tip "
            "(%.0f mm tall)\n" % (1000 * TINE_TIP))
    out += "GENB\nFILE\n%d\n" % (4 * len(TINE_Y))
    (tx, ty, tz) = TINE
    for m, x in enumerate(xs):
        for y in TINE_Y:
            out += box_block((x, y, TINE_BOTTOM + TINE_TIP + 0.5 * tz), TINE, m + 1, 3, 0)
            # The tip's centroid is a third of its height below its top face.
            out += wedge_block((x, y, TINE_BOTTOM + TINE_TIP * 2.0 / 3.0), tx, ty, TINE_TIP,
                               m + 1, 3)
    out += "GENM\nFILE\n2\n"
    per = 2 * len(TINE_Y)  # blocks per master: plate and tip per tine
    for m in range(2):
        k0 = first_block + per * m
        out += "%d %d 1 3\n" % (per, 14 * len(TINE_Y))
        node = 0
        for k in range(per):
            nc = 8 if k % 2 == 0 else 6
            out += "%d %s\n" % (k0 + k, " ".join(str(node + c) for c in range(nc)))
            node += nc
        out += "3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0\n"
    d, v = TAMP["insert"]
    force = TAMP["insert_force"]
    out += ("// inserted into the cribs: pushed down at up to %.1f m/s until the bed pushes back "
            "with %.0f N\n// (pressure BC 13; a driven tine would crush the stones it traps "
            "against the base)\nMBLK\n2\n" % (v, force))
    for m in (1, 2):
        out += "1 %d 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 13 0 2 0 0 -1 %.0f %.3f\n" % (m, force, v)
    n = cycles(d / v) + NPRINT
    out += "RUNN\n%d %d %d %d\n" % (n, NPRINT, n, n)
    spent += n
    (d, t), (amp, hz) = TAMP["squeeze"], TAMP["vibration"]
    out += ("// squeezed %.3f m toward the tie in %.1f s while vibrating vertically, %.0f Hz, "
            "%.3f m\nMBLK\n2\n" % (d, t, hz, amp))
    for m, sign in ((1, 1), (2, -1)):
        out += "1 %d 3 1 0 0 %d 0 0 %.3f %.4f 1 0 1 0 1 0 0 0 1 1 2 0 0 1 %.4f %.1f %.1f\n" % (
            m, sign, d, d / t, amp, hz, t)
    n = cycles(t) + NPRINT
    out += "RUNN\n%d %d %d %d\n" % (n, NPRINT, n, n)
    spent += n
    d, v = TAMP["withdraw"]
    out += "// withdrawn %.2f m\nMBLK\n2\n" % d
    for m in (1, 2):
        out += "1 %d 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 %.3f %.3f\n" % (m, d, v)
    n = cycles(d / v) + NPRINT
    out += "RUNN\n%d %d %d %d\n" % (n, NPRINT, n, n)
    spent += n
    out += "// thesis 6.3 step 5: the tie put back on the tamped bed under its %.0f N\n" % load
    out += "MBLK\n1\n1 0 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 2 0 2 0 0 -1 %.0f 0\n" % load
    n = cycles(TAMP["settle"])
    out += "RUNN\n%d %d %d %d\n" % (n, NPRINT, n, n)
    spent += n
    return out, spent


RIGID_HEAD = """// tiepush-rigid-bed-{kind}: the {what} tie of decks/tiepush-quick-{kind}.deck pushed over a
// fixed block instead of ballast (written by decks/gen-tiepush.py): a check of the pull-out
// measure. The bed's reaction against the push is Coulomb's mu N (Eq. 2.10's cap, tan 35 deg
// on the tie's weight and its {load:.0f} N) plus the original's slipping shear dashpot (1%):
//   bloks3d campaign response RUN 'lateral_resistance(master=0, axis=+y, from_cycle=2000)'
"""


def rigid_bed(textured):
    """The quick deck's INIT and walls, a fixed block for a bed (top at TIE_BOTTOM), the tie
    on it: 2000 cycles settling, then pushed 10 mm at the quick deck's speed under its load."""
    full = deck(textured)
    init = full[full.index("INIT\n"):full.index("GENB\nLIBRARY")]
    x0, x1, y0, y1 = BOX
    bed = box_block((0.5 * (x0 + x1), 0.5 * (y0 + y1), TIE_BOTTOM - 0.025),
                    (x1 - x0 - 0.02, y1 - y0 - 0.02, 0.05), -1, 0, 0)
    body = "// the bed: a fixed block of ballast material (jflag 1)\nGENB\nFILE\n1\n"
    body += "1" + bed[1:]
    body += tie(textured, 1)
    body += "RUNN\n2000 250 2000 2000\n"
    load, (dist, speed) = TIE["load"], PUSH
    body += "MBLK\n1\n// x locked; pushed 0.010 m along +y at %.3f m/s; %.0f N down on z\n" % (
        speed, load)
    body += "1 0 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0.010 %.3f 2 0 2 0 0 -1 %.0f 0\n" % (speed, load)
    n = cycles(0.010 / speed) + 2 * NPRINT
    body += "RUNN\n%d %d %d %d\n" % (n, NPRINT, n, n)
    ncmd = 1 + sum(1 for line in (init + body).splitlines()
                   if line in ("ABND", "GENM", "GENB", "RUNN", "MBLK"))
    kind = "textured" if textured else "smooth"
    head = RIGID_HEAD.format(kind=kind, load=load,
                             what="checkerboard-textured" if textured else "smooth")
    return head + "%d\n" % ncmd + init + body


# Thesis 6.3 step 6: 3000 N on the half tie's bottom (1.295 x 0.203 m, 11.4 kPa), over the
# endless tie's 0.10 x 0.40 m.
PULLOUT_LOAD = 456.0

TAMPING_TOML = """# Tie lateral pull-out {when} tamping (thesis 6.3, Fig. 6.12), the endless smooth tie of
# decks/gen-tiepush.py on beds of library 1 (AI 670) and library 4 (AI 390), 3 replicates each
# (seeds 6300-6302: replicate r of before.toml and after.toml is the same bed up to tamping).
#   bloks3d campaign examples/tamping/before.toml --jobs 2
#   bloks3d campaign examples/tamping/after.toml --jobs 2
# The push starts at cycle {push_from}; resistance is the largest reaction against it.
deck = "{when}.deck.in"
out = "out-{when}"
replicates = 3
seed = 6300
threads = 1

[grid]
lib = ["lib01", "lib04"]

[responses]
resistance = "lateral_resistance(master=0, axis=+y, from_cycle={push_from})"
settlement = "settlement(master=0, from_cycle={push_from}, cycle={last})"

[slurm]
time = "00:15:00"
mem = "1G"
"""


def tamping_examples(folder):
    """examples/tamping/: the before and after templates (library `${lib}`) and campaigns."""
    for when, tamp in (("before", False), ("after", True)):
        text = deck(False, endless=True, load=PULLOUT_LOAD, tamp=tamp,
                    kind="tamping-%s" % when, compact_s=TAMPING_COMPACT_S,
                    tie_bottom=TAMPING_TIE_BOTTOM, consolidate_s=TAMPING_CONSOLIDATE_S)
        push_from, last = deck.push
        text = text.replace("../libraries/tie-ai630.lib", "../../libraries/${lib}.lib")
        head = ("// examples/tamping/%s.deck.in: a campaign template (the library is ${lib});\n"
                "// the pull-out of the endless smooth tie under %.0f N %s tamping.\n" % (
                    when, PULLOUT_LOAD, when))
        with open(os.path.join(folder, "%s.deck.in" % when), "w") as f:
            f.write(head + text)
        with open(os.path.join(folder, "%s.toml" % when), "w") as f:
            f.write(TAMPING_TOML.format(when=when, push_from=push_from, last=last))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="decks")
    a = ap.parse_args()
    if a.out == "decks":
        os.makedirs("examples/tamping", exist_ok=True)
        tamping_examples("examples/tamping")
    for textured in (False, True):
        for endless in (False, True):
            kind = ("endless-" if endless else "quick-") + ("textured" if textured else "smooth")
            text = deck(textured, endless=endless)
            if a.out != "decks":
                lib = os.path.relpath("libraries/tie-ai630.lib", a.out)
                text = text.replace("../libraries/tie-ai630.lib", lib)
            with open(os.path.join(a.out, "tiepush-%s.deck" % kind), "w") as f:
                f.write(text)
        path = os.path.join(a.out, "tiepush-rigid-bed-%s.deck" % ("textured" if textured else "smooth"))
        with open(path, "w") as f:
            f.write(rigid_bed(textured))


if __name__ == "__main__":
    main()
