#!/usr/bin/env python3
"""Writes decks/halftrack-slice-rigid.deck and decks/halftrack-slice-periodic.deck: one tie
spacing (0.508 m along the track, x) of the ballast under a 0.203 m slice of a tie at its rail
seat (thesis 4.3, Fig. 4.7; a strip 0.207 m wide across the track, y, between frictionless
walls, on a rough rigid base), loaded by half-sine pulses (Fig. 6.3). The two decks are the same sample and load; they
differ only in how the slice is closed along the track:

- rigid: two locked vertical walls (masters 0 and 1) at x = 0.146 and 0.654, as the thesis's
  transverse planes; their x reactions (masters.csv fx_mean) are the residual horizontal force
  of Fig. 6.9;
- periodic: PBND along x over [0.146, 0.654), no walls; the force the stones carry across the
  periodic boundary (periodic.csv force_x) is the same measure.

Run from the repository root; the decks are checked in, so the generation points are seeded
(seed 19). `python3 decks/gen-halftrack.py --seed N --out DIR` writes a replicate pair (other
jitters of the generation lattice) into DIR instead.
`python3 decks/halftrack-residual.py RUN_FOLDER` prints settlement and residual force per pulse.

Choices made before running (none tuned to a result): the quick shear box's stones (45-55 mm:
12 rounded polyhedra and a cube), dropped in BATCHES batches of 100 under gravity at -50 m/s^2
(each batch settles before the next falls), rest at -9.81, a plate over the whole slice pressed
down to 152 kPa and lifted away (COMPACTION), the tie (a 0.203 x 0.203 x 0.014 m slice,
2446 kg/m3) placed on the surface and pressed by a constant 600 N, then 8 half-sine pulses
of 9402 N at 5 Hz with 0.1 s rest: 120 kN on the whole tie's bearing area (2.591 x 0.203 m,
228 kPa) taken over the slice's 0.203 x 0.203 m."""
import random

L0, L1 = 0.146, 0.654  # the slice along the track (x)
Y0, Y1 = 0.2965, 0.5035  # between the side walls (y)
FLOOR = 0.1
PULSE = 9402.0  # N: 120 kN x 0.203 / 2.591
BATCHES = 3
DROP_Z = 0.35  # lowest generation layer of every batch after the first
BATCH_CYCLES = 30000


def batch(seed, z0):
    """10 layers of 2 rows across the track of 5 stones along it, from z0 up: pitch 0.1016 m
    along x (5 fill the tie spacing, so the lattice is periodic too, the end ones half a pitch
    from the transverse walls of the rigid deck), 0.11 m between the rows and 0.097 m between
    layers, more than twice the farthest corner of a 55 mm stone of this library from its
    centroid (0.0476 m, its cube), and 0.0485 m from the side walls to the nearest centroids:
    no two bodies start in contact. Jitter along x only, ±1 mm."""
    rng = random.Random(seed)
    jit = lambda: rng.uniform(-0.001, 0.001)
    pitch = (L1 - L0) / 5
    pts = []
    for k in range(10):
        z = z0 + 0.097 * k
        for y in (Y0 + 0.0485, Y1 - 0.0485):
            for i in range(5):
                pts.append((L0 + (i + 0.5) * pitch + jit(), y, z))
    return pts


HEAD = """// halftrack-slice-{kind}: one tie spacing of ballast under a slice of a tie at its rail seat,
// closed along the track by {closure} (thesis 4.3 and 6.2; written by decks/gen-halftrack.py,
// which says what each value is and why). Stages: {batches} batches of 100 stones dropped at
// -50 m/s2, rest at -9.81, compaction by a plate at 152 kPa (then lifted away), the tie placed
// on the surface and pressed by 600 N, then 8 half-sine pulses of {pulse:.0f} N at 5 Hz with
// 0.1 s rest.
// masters.csv: the tie's z (master {tie}; its settlement){walls}; the plate is master {plate}.
// {measure}
// python3 decks/halftrack-residual.py RUN_FOLDER: settlement and residual force per pulse.
// bloks3d-library: ../libraries/shearbox-poly12.lib
{ncmd}
INIT
4
// E nu gamma: 0 ballast, 1 walls and plate (steel), 2 tie, 3 the rigid base (concrete)
5.0e9 0.25 26000.0
2.0e11 0.3 77000.0
3.0e10 0.2 24000.0
3.0e10 0.2 24000.0
// kn ks tanphi: (0,0) ballast; (1,0) frictionless walls and plate; (1,1); (2,0) tie on
// ballast; (2,1) (2,2); (3,0) ballast on the rough base; (3,1) (3,2) (3,3)
2.0e7 1.0e7 0.6
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.6
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.6
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
// gravity
0.0 0.0 -9.81
// ESIZMN ESIZMX BSIZMN BSIZAV
0.03 0.055 0.035 0.05
// gradation: uniform 45-55 mm
2
0.045 0.0
0.055 1.0
// CTDGRT GLDGRT FRAC POWER2
0.2 0.0 0.1 1
// IXBOXES IYBOXES IZBOXES BSIZE
16 16 32 0.05
ABND
3
// the rough base z = 0.1 (material 3, tan phi 0.6 on the stones: the concrete of the TTCI
// bridge approach; on a frictionless floor the bed slides as a whole) and the frictionless side
// walls y = {y0} and {y1}
3 0.4 0.4 0.1 0 0 1 0
1 0.4 {y0} 0.4 0 1 0 0
1 0.4 {y1} 0.4 0 -1 0 0
"""

WALLS = """GENM
LIBRARY
2
// proto mtype mattype scale r1 r2 r3 / centroid / BCs
// transverse walls (libraries/shearbox.lib master 2 at scale 5 turned upright: 0.1 thick,
// 1.45 x 1.45 m, up to z = 1.55 above the dropped stones), inner faces at x = {l0} and {l1}:
// x, y, z locked
2 1 1 5.0 0 1.5707963267948966 0
{w0} 0.4 0.8275
3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0
2 1 1 5.0 0 1.5707963267948966 0
{w1} 0.4 0.8275
3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0
// no contacts among the steel parts (material 1), between the tie and them, or of the base
// (material 3) with either
SKCT
4
1 1
1 2
3 1
3 2
"""

PERIODIC = """// the slice repeats along the track (x) with the tie spacing; no contacts of the tie with the
// plate (material 1) or of the base (material 3) with either
PBND
1 {l0} {l1}
SKCT
3
1 2
3 1
3 2
"""

REST = """CHNG
GRAVITY 0.0 0.0 -9.81
RUNN
20000 1000 20000 20000
"""

# The compaction plate: 4 pieces of 0.127 x 0.203 x 0.02 m side by side along the track, one
# rigid master covering the whole slice. Each piece is narrower than half the period, so the
# plate may lie across a periodic boundary: the stones there meet the nearest image of the
# piece on the other side, and the plate acts as an endless one (docs/engine.md 4.9).
PLATE_PIECE = (0.127, 0.203, 0.02)
COMPACTION = 152000.0  # Pa: the thesis's 100 kN over the tie spacing x half a tie (0.508 x 1.2955 m)
PLATE_Z = FLOOR + 0.1 * BATCHES + 0.13


def box_block(centre, size, master, mat, label=12):
    """A GENB FILE rigid brick joining `master`: 8 corners, 6 faces, `size` across; `label` is
    its nbtype, which for a given shape only names it in the outputs (12: the unit cube of
    shearbox-poly12.lib)."""
    hx, hy, hz = (0.5 * v for v in size)
    out = "2 %d 8 %d 6 %d\n%.4f %.4f %.4f\n" % ((label, master, mat) + tuple(centre))
    for sx, sy, sz in ((-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1),
                       (-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)):
        out += "%.4f %.4f %.4f\n" % (sx * hx, sy * hy, sz * hz)
    out += "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 3 7 6 2\n4 0 4 7 3\n4 1 2 6 5\n"
    out += "3 1 3 4\n3 0 2 5\n3 1 3 6\n3 0 2 7\n3 0 5 7\n3 1 4 6\n3 2 5 7\n3 3 4 6\n"
    return out


def plate(master, first_block):
    """GENB FILE of the plate's pieces, the GENM FILE master of them pressed down by the
    pressure BC to COMPACTION, the compaction run, then the plate lifted 0.3 m and locked."""
    n = 4
    out = "// compaction plate (master %d, blocks %d-%d): pieces along x, material 1\n" % (
        master, first_block, first_block + n - 1)
    out += "GENB\nFILE\n%d\n" % n
    for k in range(n):
        x = L0 + (k + 0.5) * PLATE_PIECE[0]
        out += box_block((x, 0.4, PLATE_Z), PLATE_PIECE, master, 1)
    area = (L1 - L0) * PLATE_PIECE[1]
    out += "GENM\nFILE\n1\n%d %d 1 1\n" % (n, 8 * n)
    for k in range(n):
        out += "%d %s\n" % (first_block + k, " ".join(str(8 * k + c) for c in range(8)))
    out += ("// x, y locked; z pressed down to %.0f Pa over %.4f m2 (13 1 = pressure BC,\n"
            "// target stress; approach 0.5 m/s)\n" % (COMPACTION, area))
    out += "3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 13 1 2 0 0 -1 %.0f 0.5 %.4f\n" % (COMPACTION, area)
    out += "RUNN\n30000 1000 30000 30000\n"
    out += "MBLK\n1\n// the plate lifted 0.3 m at 1 m/s, x and y locked\n"
    out += "1 %d 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0.3 1.0\n" % master
    out += "RUNN\n20000 1000 20000 20000\n"
    return out


TIE = """GENM
LIBRARY
1
// proto mtype mattype scale r1 r2 r3 / centroid / BCs
// tie slice (libraries/shearbox.lib master 2 at scale 0.7: 0.203 x 0.203 x 0.014 m) above the
// compacted surface, below the lifted plate: x, y locked, z free (it settles onto the sample)
2 1 2 0.7 0 0 0
0.4 0.4 {tie_z}
2 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0
RUNN
15000 1000 15000 15000
MBLK
1
// tie: x, y locked; a constant 600 N down on z (its weight adds)
1 {tie} 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 2 0 2 0 0 -1 600 0
RUNN
15000 1000 15000 15000
MBLK
1
// tie: x, y locked; 600 N down, plus the pulse train 11 0 2 0 0 -1 amplitude f rest duration
1 {tie} 4 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 2 0 2 0 0 -1 600 0 11 0 2 0 0 -1 {pulse:.0f} 5 0.1 1.6
RUNN
108133 1000 108133 108133
"""

# Where the tie is placed: above the settled surface of BATCHES batches (0.1 + about 0.1 m per
# batch of 100 stones in this slice) with room to spare, below the lifted plate; it falls onto
# the surface under its weight in the 15000 cycles that follow.
TIE_Z = FLOOR + 0.1 * BATCHES + 0.12


def genb(pts):
    return "GENB\nLIBRARY\n%d\n0\n" % len(pts) + "".join("%.4f %.4f %.4f\n" % p for p in pts)


def deck(kind, seed=19):
    rigid = kind == "rigid"
    body = WALLS.format(
        l0=L0, l1=L1, w0=round(L0 - 0.05, 4), w1=round(L1 + 0.05, 4)
    ) if rigid else PERIODIC.format(l0=L0, l1=L1)
    body += "CHNG\nGRAVITY 0.0 0.0 -50.0\n"
    for b in range(BATCHES):
        z0 = FLOOR + 0.0485 if b == 0 else DROP_Z + 0.1 * b
        body += genb(batch(seed + b, z0))
        body += "RUNN\n%d 1000 %d %d\n" % (BATCH_CYCLES, BATCH_CYCLES, BATCH_CYCLES)
    body += REST
    # Masters: the rigid deck's walls (0, 1; one block each), the plate, the tie.
    plate_master = 2 if rigid else 0
    first_block = (2 if rigid else 0) + 100 * BATCHES
    body += plate(plate_master, first_block)
    tie = plate_master + 1
    body += TIE.format(tie=tie, tie_z=round(TIE_Z, 4), pulse=PULSE)
    commands = ("GENM", "SKCT", "PBND", "CHNG", "GENB", "RUNN", "MBLK")
    # INIT and ABND, then the commands of the body.
    ncmd = 2 + sum(1 for line in body.splitlines() if line in commands)
    head = HEAD.format(
        kind=kind,
        closure="two locked transverse walls" if rigid else "a periodic boundary (PBND)",
        walls="; the walls' fx_mean (masters 0, 1)" if rigid else "",
        measure=(
            "The residual horizontal force: the walls' x reactions between pulses."
            if rigid
            else "The residual horizontal force: periodic.csv force_x between pulses."
        ),
        batches=BATCHES,
        pulse=PULSE,
        tie=tie,
        plate=plate_master,
        y0=Y0,
        y1=Y1,
        ncmd=ncmd,
    )
    return head + body


def main():
    import argparse
    import os

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=19)
    ap.add_argument("--out", default="decks")
    a = ap.parse_args()
    for kind in ("rigid", "periodic"):
        path = os.path.join(a.out, "halftrack-slice-%s.deck" % kind)
        text = deck(kind, a.seed)
        if a.out != "decks":
            # A replicate outside decks/ finds the library from its own folder.
            lib = os.path.relpath("libraries/shearbox-poly12.lib", a.out)
            text = text.replace("../libraries/shearbox-poly12.lib", lib)
        with open(path, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
