#!/usr/bin/env python3
"""Writes the half-track decks of thesis 4.3, 5.5 and 6.2.

Settlement of gradations and shapes (5.5, 6.2): decks/halftrack-lib02-<c>.deck (full: 32 cm of
ballast, Kn 20 MN/m, 20 pulses) and decks/halftrack-quick-lib02-<c>.deck (CI: the same depth,
Kn 2 MN/m, 6 pulses) for the characteristic curves a-f with library 2, and the shape campaign
examples/halftrack-shape/ (libraries 1 and 3, curve f, quick size); the frequency campaigns
examples/halftrack-frequency/ (1, 5 and 10 Hz, libraries 1 and 3, curve f, full size, 100
cycles); decks/halftrack-track-lib02-d.deck (the dynamic track model's tie load, Fig. 4.4, one
car a cycle, from decks/halftrack-track-load.csv; `--track-load tie_load.csv` rewrites that
table from a `bloks3d track` output); and decks/halftrack-wide-lib02-<c>.deck (curves d-f over
the thesis's 0.61 m ballast width). `settle_deck` below says what each value is and why. `python3 decks/halftrack-settlement.py DECK RUN` prints a run's
settlement per pulse.

Rigid transverse planes against a periodic boundary (6.2, Fig. 6.9):
decks/halftrack-slice-rigid.deck and decks/halftrack-slice-periodic.deck: one tie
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
import math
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


# --- The settlement decks: gradation curves and shape libraries (thesis 5.5, 6.2) ----------
#
# The same slice (one tie spacing along the track, periodic; 0.207 m across between
# frictionless walls; the rough base), now with the thesis's stones: a shape library and a
# characteristic gradation curve of the 0.45-power chart (decks/gen-airvoids.py's count curve,
# top size 76 mm). Every stage is a span of simulated time (RUNT), because DTBK sets the time
# step from the stones generated, which differ from curve to curve.

def _airvoids():
    """decks/gen-airvoids.py as a module: its gradation curves and count distribution."""
    import importlib.util
    import os
    here = os.path.dirname(os.path.abspath(__file__))
    spec = importlib.util.spec_from_file_location("gen_airvoids", os.path.join(here, "gen-airvoids.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


SETTLE = {
    # name: (bed depth aimed at (m), contact stiffness Kn (N/m; Ks = Kn/2), pulses, compaction
    #        time (s))
    # the thesis's 32 cm of ballast (4.3) and Kn 20 MN/m (the validated granite of 3.2)
    "full": (0.32, 2.0e7, 20, 0.45),
    # CI: the same depth (at 12 cm, 1.6 top sizes, the compacted bed did not settle at all
    # after the first pulse: the tie stands on stone columns on the base), contacts ten times
    # softer (a time step sqrt(10) times longer), 6 pulses
    "quick": (0.32, 2.0e6, 6, 0.3),
}
SETTLE_PITCH = (L1 - L0) / 3  # 3 generation points along the tie spacing, 0.169 m apart
SETTLE_FAR = 0.90 * 0.076     # the farthest corner of a 76 mm stone of libraries 1-11 (< 0.9 d)
SETTLE_DZ = 0.112             # layer spacing: alternate layers shifted half a pitch, so
                              # neighbours are sqrt(0.0847^2 + 0.112^2) = 0.140 m apart
SETTLE_LOOSE = 0.20           # a batch is made above the earlier stones at this solid fraction,
                              # a top size and 0.2 m, 0.8 s after the earlier batch's top layer
                              # reached the base (the stones heap under the three drop points,
                              # and a stone landing at 6 m/s with CDMP 0.2 bounces up to 0.5 m
                              # and lands again 0.7 s later: at 0.30, 0.05 m and 0.15 s, at 0.20,
                              # 0.10 m and 0.15 s, and at 0.3 s for the plate, a block of curve a
                              # was made inside a stone)
SETTLE_LAYERS = 16            # layers per batch (48 stones, 1.7 m from the lowest to the top)
SETTLE_G = 9.81               # the stones are dropped at 9.81 m/s2 (5.4 step 1): a stone
                              # landing from the top of a batch meets the pile at about 6 m/s
                              # (at 2 MN/m the lightest sinks 0.2 of its size into the next)
SETTLE_HZ = 5.0               # the load frequency of the gradation decks (Hz)


def pulse_times(hz):
    """(half-sine duration, rest) in s of one load cycle at `hz` (thesis 6.2, Fig. 6.3: the
    1 Hz cycle is a 0.5 s half-sine and 0.5 s of rest; at f Hz each half lasts 1/(2f) s, so
    at 5 Hz 0.1 s of pulse and 0.1 s of rest)."""
    return 0.5 / hz, 0.5 / hz


TRACK_CSV = "halftrack-track-load.csv"  # in decks/: one car's tie load (Fig. 4.4), see track_load
TRACK_SHARE = 0.203 / (2.591 / 2)       # the slice's share of the half tie's load (0.203 m of 1.2955)
TRACK_READ = 0.05                       # s: each track cycle is read this long before its end


def track_load(source=None):
    """(cycle duration s, peak N) of the committed one-car tie load `decks/TRACK_CSV`; with
    `source` (the tie_load.csv that `bloks3d track` writes with its defaults: the TTCI car of
    thesis Table 4.1 at 64 km/h, Fig. 4.4) it first rewrites that file: the rows from 0.15 s
    before the load first reaches 5% of its peak to 0.3 s after it last does (the uplift
    ahead of and behind the trucks and a rest included), times from 0."""
    import os
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), TRACK_CSV)
    if source:
        rows = [tuple(map(float, l.split(",")[:2])) for l in open(source).read().split("\n")[1:]
                if l.strip()]
        peak = max(f for _, f in rows)
        hot = [t for t, f in rows if abs(f) >= 0.05 * peak]
        t0, t1 = hot[0] - 0.15, hot[-1] + 0.3
        keep = [(t, f) for t, f in rows if t0 <= t <= t1]
        with open(here, "w") as f:
            f.write("# one TTCI car over the tie (thesis Table 4.1, Fig. 4.4): `bloks3d track` with its\n"
                    "# defaults, tie_load.csv from %.4f to %.4f s, times shifted to 0; written by\n"
                    "# decks/gen-halftrack.py --track-load\ntime_s,force_n\n" % (t0, t1))
            for t, v in keep:
                f.write("%.9f,%.6f\n" % (t - keep[0][0], v))
    rows = [tuple(map(float, l.split(","))) for l in open(here).read().split("\n")
            if l and l[0] not in "#t"]
    return rows[-1][0], max(f for _, f in rows)


SETTLE_WIDE = 0.61  # m across the track: the thesis's ballast width for the half track (4.3,
                    # Fig. 4.6: 0.61 m "instead of 0.3 m used in the ballast box test")


def settle_deck(curve, lib, size, rigid=False, hz=SETTLE_HZ, pulses=None, track=False,
                wide=False):
    """One settlement deck: stones of `lib` (a library file name without .lib, or a campaign
    placeholder such as ${lib}) graded by characteristic curve `curve` (a-f); closed along the
    track by a periodic boundary, or (`rigid`) by two locked frictionless transverse walls (the
    thesis's rigid transverse planes: masters 0 and 1, blocks 0 and 1, their x reactions in
    masters.csv). Load cycles at `hz` (`pulse_times`); `pulses` replaces the size's count.
    `track`: instead of the half-sines, `pulses` cycles of the track model's tie load (Fig. 4.4,
    `track_load`) times TRACK_SHARE, one BC 12 table and one RUNT of its length per cycle.
    `wide`: the bed SETTLE_WIDE across instead of 0.207 m (three stones across each layer), the
    plate and the tie as wide (2 mm from each wall), and the loads (static, pulses, track)
    scaled by the tie's length across against the slice's 0.203 m: the same bearing pressure."""
    av = _airvoids()
    dmin, D = av.CURVES[curve], av.D
    depth, kn, size_pulses, compact = SETTLE[size]
    # Across the track (y): the side walls, the stones per layer, the tie's and the plate's
    # length across, and the factor on the loads.
    y0, y1 = (0.4 - 0.5 * SETTLE_WIDE, 0.4 + 0.5 * SETTLE_WIDE) if wide else (Y0, Y1)
    across = 3 if wide else 1
    tie_y = (y1 - y0) - 0.004 if wide else 0.203
    load_k = tie_y / 0.203
    static = 600.0 * load_k
    pulse_n = PULSE * load_k
    pulses = size_pulses if pulses is None else pulses
    pulse_s, rest = pulse_times(hz)
    if track:
        cycle_s, track_peak = track_load()
        hz = 1.0 / cycle_s
    ks = 0.5 * kn
    vs = av.mean_stone_volume(dmin)
    area = (L1 - L0) * (y1 - y0)
    # Stones for the bed at 40% air voids before compaction.
    nstones = math.ceil(area * depth * 0.60 / vs)
    assert 2 * SETTLE_FAR + 0.002 < min(SETTLE_PITCH, math.hypot(0.5 * SETTLE_PITCH, SETTLE_DZ))
    assert 0.5 * (y1 - y0) / across > SETTLE_FAR
    cmds = []
    cmds.append("""INIT
4
// E nu gamma: 0 ballast, 1 plate (steel), 2 tie (concrete), 3 the rigid base (concrete)
5.0e9 0.25 26000.0
2.0e11 0.3 77000.0
3.0e10 0.2 24000.0
3.0e10 0.2 24000.0
// kn ks tanphi: (0,0) ballast (tan 31 deg, 3.2's granite); (1,0) frictionless walls and plate;
// (1,1); (2,0) tie on ballast (tan 31 deg); (2,1) (2,2); (3,0) ballast on the rough base
// (tan phi 0.6); (3,1) (3,2) (3,3)
{kn:.1e} {ks:.1e} 0.6009
{kn:.1e} {ks:.1e} 0.0
{kn:.1e} {ks:.1e} 0.0
{kn:.1e} {ks:.1e} 0.6009
{kn:.1e} {ks:.1e} 0.0
{kn:.1e} {ks:.1e} 0.0
{kn:.1e} {ks:.1e} 0.6
{kn:.1e} {ks:.1e} 0.0
{kn:.1e} {ks:.1e} 0.0
{kn:.1e} {ks:.1e} 0.0
// gravity
0.0 0.0 -9.81
{sizes}// CTDGRT GLDGRT FRAC POWER2 (no global damping; CDMP below damps every contact)
0.2 0.0 0.15 1
// IXBOXES IYBOXES IZBOXES BSIZE
8 8 {iz} 0.1
""".format(kn=kn, ks=ks, sizes=av.init_sizes(curve), iz=0))
    cmds.append("""ABND
3
// the rough base z = 0.1 (material 3: the concrete of the TTCI bridge approach) and the
// frictionless side walls y = {y0} and {y1}
3 0.4 0.4 0.1 0 0 1 0
1 0.4 {y0} 0.4 0 1 0 0
1 0.4 {y1} 0.4 0 -1 0 0
""".format(y0=y0, y1=y1))
    first = 2 if rigid else 0   # the first stone's block number
    plate_m, tie_m = (2, 3) if rigid else (0, 1)
    if rigid:
        walls_at = len(cmds)
        cmds.append(None)  # the walls' GENB, once the height they need is known (below)
        cmds.append("GENM\nFILE\n2\n" + "".join(
            "1 8 1 1\n%d 0 1 2 3 4 5 6 7\n// x, y, z locked\n"
            "3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0\n" % b for b in (0, 1)))
        cmds.append("// no contacts among the steel parts (material 1), of the tie with them, or "
                    "of the base\n// (material 3) with either\nSKCT\n4\n1 1\n1 2\n3 1\n3 2\n")
    else:
        cmds.append("// the slice repeats along the track (x) with the tie spacing\nPBND\n1 %g %g\n"
                    % (L0, L1))
        cmds.append("// no contacts of the tie with the plate (material 1) or of the base "
                    "(material 3)\n// with either\nSKCT\n3\n1 2\n3 1\n3 2\n")
    cmds.append("// every contact damped at 0.2 of its own critical dashpot\nCDMP\n0.2\n")
    cmds.append("CHNG\nGRAVITY 0.0 0.0 %.1f\n" % -SETTLE_G)
    run = lambda seconds, prints: "RUNT\n%g %g %g %g\n" % (seconds, seconds / prints, seconds, seconds)
    left, made = nstones, 0
    top = FLOOR
    while left > 0:
        n = min(left, 3 * across * SETTLE_LAYERS)
        z0 = FLOOR + made * vs / (area * SETTLE_LOOSE) + D + 0.20
        pts = []
        for k in range(math.ceil(n / (3 * across))):
            # Between rigid walls a shifted layer would put a stone on a wall: no shift, and the
            # layers 0.14 m apart instead.
            shift = 0.0 if rigid else 0.5 * SETTLE_PITCH * (k % 2)
            for j in range(across):
                for i in range(3):
                    if len(pts) < n:
                        x = L0 + (i + 0.5) * SETTLE_PITCH + shift
                        if x >= L1:
                            x -= L1 - L0
                        y = y0 + (j + 0.5) * (y1 - y0) / across
                        pts.append((x, y, z0 + (0.14 if rigid else SETTLE_DZ) * k))
        cmds.append(genb(pts))
        cmds.append("DTBK\n1 4\n")
        top = max(top, pts[-1][2])
        fall = math.sqrt(2 * (pts[-1][2] - FLOOR) / SETTLE_G) + 0.8
        cmds.append(run(round(fall, 2), 5))
        left -= n
        made += n
    cmds.append("CHNG\nGRAVITY 0.0 0.0 -9.81\n")
    cmds.append(run(0.2, 4))
    # The plate over the whole slice, made above the loose bed (its depth at the solid
    # fraction SETTLE_LOOSE), pressed down to COMPACTION, then lifted 0.3 m.
    plate_z = FLOOR + nstones * vs / (area * SETTLE_LOOSE) + 0.05
    # It approaches at 1 m/s: the way down to a bed at 40% air voids, then `compact` s at
    # the target stress.
    travel = plate_z - (FLOOR + nstones * vs / (area * 0.60))
    n = 4
    piece = (PLATE_PIECE[0], tie_y if wide else PLATE_PIECE[1], PLATE_PIECE[2])
    blocks = "".join(box_block((L0 + (k + 0.5) * PLATE_PIECE[0], 0.4, plate_z), piece,
                               plate_m, 1, 0) for k in range(n))
    pb = first + nstones   # the plate's first block
    cmds.append("// compaction plate (master %d, blocks %d-%d): pieces along x, material 1\n"
                "GENB\nFILE\n%d\n%s" % (plate_m, pb, pb + n - 1, n, blocks))
    parea = (L1 - L0) * piece[1]
    cmds.append("GENM\nFILE\n1\n%d %d 1 1\n" % (n, 8 * n)
                + "".join("%d %s\n" % (pb + k, " ".join(str(8 * k + c) for c in range(8)))
                          for k in range(n))
                + "// x, y locked; z pressed down to %.0f Pa over %.4f m2 (13 1 = pressure BC,\n"
                  "// target stress; approach 1 m/s)\n" % (COMPACTION, parea)
                + "3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 13 1 2 0 0 -1 %.0f 1.0 %.4f\n" % (COMPACTION, parea))
    cmds.append(run(round(travel + compact, 2), 5))
    cmds.append("MBLK\n1\n// the plate lifted 0.3 m at 1 m/s, x and y locked\n"
                "1 %d 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0.3 1.0\n" % plate_m)
    cmds.append(run(0.35, 5))
    # The tie slice (0.203 x 0.203 x 0.05 m, master 1) where the plate was made, above the
    # loose bed and so above the compacted one (the tie and the lifted plate do not touch:
    # SKCT); it falls onto the bed under its weight.
    tie_z = plate_z
    tie_block = box_block((0.4, 0.4, tie_z), (0.203, tie_y, 0.05), tie_m, 2, 0)
    cmds.append("// the tie slice (master %d, block %d), material 2\nGENB\nFILE\n1\n%s"
                % (tie_m, pb + n, tie_block))
    cmds.append("GENM\nFILE\n1\n1 8 1 2\n%d 0 1 2 3 4 5 6 7\n"
                "// x, y locked, z free: it settles onto the bed\n"
                "2 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0\n" % (pb + n))
    cmds.append(run(0.4, 8))
    cmds.append("MBLK\n1\n// tie: x, y locked; a constant %.0f N down on z (its weight adds)\n"
                "1 %d 3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 2 0 2 0 0 -1 %.0f 0\n"
                % (static, tie_m, static))
    cmds.append(run(0.2, 20))
    # The simulated time when the pulses start: the sum of the RUNT spans before them. The
    # settlement is read from REF_LEAD s before it (a print of the 600 N stage, every 0.01 s,
    # not one interpolated across the first pulse's rise).
    t_pulses = sum(float(c.split("\n")[1].split()[0]) for c in cmds
                   if c is not None and c.startswith("RUNT"))
    if track:
        # One car a cycle: the table restarts with each MBLK (its times count from the BC's
        # start), so every cycle is the same Fig. 4.4 history.
        for k in range(pulses):
            cmds.append("MBLK\n1\n// car %d: tie x, y locked; %.0f N down, plus the track model's tie "
                        "load times %.5f\n// (12 0 2 0 0 -1 scale FILE)\n"
                        "1 %d 4 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 2 0 2 0 0 -1 %.0f 0 12 0 2 0 0 -1 "
                        "%.5f %s\n" % (k + 1, static, TRACK_SHARE * load_k, tie_m, static,
                                       TRACK_SHARE * load_k, TRACK_CSV))
            cmds.append("RUNT\n%.10g 0.01 %.10g %.10g\n" % (cycle_s, cycle_s, cycle_s))
    else:
        period = pulse_s + rest
        cmds.append("MBLK\n1\n// tie: x, y locked; %.0f N down, plus the pulse train 11 0 2 0 0 -1 "
                    "amplitude f rest duration\n"
                    "1 %d 4 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 2 0 2 0 0 -1 %.0f 0 11 0 2 0 0 -1 "
                    "%.0f %g %g %g\n" % (static, tie_m, static, pulse_n, hz, rest, pulses * period))
        cmds.append("RUNT\n%g %g %g %g\n" % (pulses * period, 0.01, pulses * period,
                                               pulses * period))
    if rigid:
        # Walls 0.1 m thick from the base to 0.15 m above the highest generation point.
        h = top + 0.15 - FLOOR
        walls = "".join(box_block((x, 0.5 * (y0 + y1), FLOOR + 0.5 * h), (0.1, y1 - y0, h), m, 1, 0)
                        for m, x in enumerate((L0 - 0.05, L1 + 0.05)))
        cmds[walls_at] = ("// the transverse walls (blocks 0, 1; masters 0, 1), inner faces at "
                          "x = %g and %g, material 1\nGENB\nFILE\n2\n%s" % (L0, L1, walls))
    # The IZBOXES: the domain up to the highest generation point and 0.15 m more.
    iz = math.ceil((top + 0.15) / 0.1)
    cmds[0] = cmds[0].replace("8 8 0 0.1", "8 8 %d 0.1" % iz)
    name = "halftrack-%s%s%s%s%s-%s%s" % ("quick-" if size == "quick" else "", "rigid-" if rigid else "",
                                          "wide-" if wide else "", "track-" if track else "", lib, curve,
                                        "" if track or hz == SETTLE_HZ else "-%ghz" % hz)
    load = ("{pulses}\n// half-sine pulses of {pulse:.0f} N at {hz:g} Hz with {rest:g} s rest (120 kN over the "
            "whole tie).".format(pulses=pulses, pulse=pulse_n, hz=hz, rest=rest))
    read = "the last half of the rest after the last"
    if track:
        load = ("{pulses} cycles\n// of the dynamic track model's tie load (Fig. 4.4: one TTCI car at 64 km/h, "
                "{peak:.0f} N at its peak,\n// `bloks3d track` defaults; decks/{csv}) times "
                "{share:.4f}, the slice's share of the half tie:\n// {cyc:.4f} s a cycle, "
                "{speak:.0f} N at the peak.".format(pulses=pulses, peak=track_peak, csv=TRACK_CSV,
                                                    share=TRACK_SHARE * load_k, cyc=cycle_s,
                                                    speak=TRACK_SHARE * load_k * track_peak))
        read = "%g s before the end of the last cycle" % TRACK_READ
    head = """// {name}: ballast settlement under repeated tie loads (thesis 5.5, 6.2), bloks3d deck.
// One tie spacing (0.508 m, {closure}) of ballast {width:g} m across under a
// 0.203 x {tie_y:g} m slice of a tie at its rail seat, on a rough rigid base. Library {lib}, the
// characteristic gradation curve {curve} ({dmin_mm:.0f}-76 mm, decks/gen-airvoids.py's count curve); Kn
// {kn:.0e} N/m, Ks {ks:.0e} N/m, tan 31 deg. {nstones} stones dropped at -{g:g} m/s2 in batches
// ({size} size: {depth_cm:.0f} cm of ballast aimed at), rest at -9.81, a plate over the slice
// pressed down to {comp:.0f} kPa and lifted, the tie placed and pressed by {static:.0f} N, then {load}
// Written by decks/gen-halftrack.py; docs/experiments.md.
// masters.csv: master {tie_m} is the tie, and the pulses start at t = {t0:.4f} s. Its settlement
// over them, from {lead:g} s before the first to {read}:
//   settlement(master={tie_m}, from_time={tref:.4f}, loads={nread:.9g}, hz={hz:.9g}){force}
// The air voids of the bed's inside (0.08 m from the ends of the tie spacing, below its top; the
// thesis's samples had 38%, 6.2), from the VTK series (a run without --no-vtk):
//   air_voids(x0={ax0:.3f}, y0={y0}, z0={floor}, x1={ax1:.3f}, y1={y1}, z1={az1:.2f})
// bloks3d-library: {libpath}
""".format(closure="closed along the track by two locked frictionless walls" if rigid else
           "periodic along the track: PBND", tie_m=tie_m,
           force=("\n// The residual horizontal force: the walls' x reactions (masters 0, 1, fx_mean)."
                  if rigid else "\n// The residual horizontal force: periodic.csv force_x."),
           name=name, lib=lib, curve=curve, dmin_mm=1000 * dmin, kn=kn, ks=ks, nstones=nstones,
           g=SETTLE_G, size=size, depth_cm=100 * depth, comp=COMPACTION / 1000, pulses=pulses,
           load=load, read=read, hz=hz, t0=t_pulses, lead=REF_LEAD,
           tref=t_pulses - REF_LEAD,
           nread=reading(pulses, hz, TRACK_READ if track else None), ax0=L0 + 0.08, ax1=L1 - 0.08,
           y0=round(y0, 4), y1=round(y1, 4), floor=FLOOR, az1=FLOOR + 0.6 * depth,
           width=round(y1 - y0, 4), tie_y=round(tie_y, 4), static=static,
           libpath="../libraries/%s.lib" % lib)
    return name, head + "%d\n" % len(cmds) + "".join(cmds), t_pulses


REF_LEAD = 0.02


def reading(n, hz=SETTLE_HZ, before=None):
    """The `loads` of the settlement response after cycle n: from REF_LEAD s before the
    cycles to `before` s before the end of cycle n (default: the middle of pulse n's rest, a
    quarter cycle before its end), in load cycles of 1/hz s."""
    before = 0.25 / hz if before is None else before
    return round(n + (REF_LEAD - before) * hz, 6)


SHAPE_TOML = """# Ballast settlement of angular against rounded stones (thesis 6.2, Fig. 6.5): the settlement
# slice of decks/gen-halftrack.py (quick size, characteristic curve {curve}) with the stones of
# library 1 (AI 670, cubical and angular) and library 3 (AI 448, cubical, sub-angular to
# rounded), {reps} replicates each (seeds {seed}-{last}: replicate r of both libraries starts from
# the same generation points and seed).
#   bloks3d campaign examples/halftrack-shape/settle.toml --jobs 2
# The pulses start at t = {t0:.4f} s; settlement_1 and settlement are read in the rest after
# the first and the last pulse.
"""
# The body both campaign files share: the template, the replicates over libraries 1 and 3,
# the settlement responses and the Slurm limits.
CAMPAIGN_BODY = """deck = "{deck}"
out = "{out}"
replicates = {reps}
seed = {seed}
threads = 1

[grid]
lib = ["lib01", "lib03"]

[responses]
{responses}
[slurm]
time = "{time}"
mem = "1G"
"""


def settlement_responses(tref, hz, reads):
    """The `[responses]` lines: `name = settlement(...)` read after each (name, loads)."""
    return "".join('%s = "settlement(master=1, from_time=%.4f, loads=%g, hz=%g)"\n'
                   % (name, tref, loads, hz) for name, loads in reads)
SHAPE_CURVE, SHAPE_SEED, SHAPE_REPS = "f", 19, 3


def shape_example(folder):
    """examples/halftrack-shape/: the settlement template (library `${lib}`) and its campaign."""
    import os
    name, text, t0 = settle_deck(SHAPE_CURVE, "${lib}", "quick")
    text = text.replace("../libraries/${lib}.lib", "../../libraries/${lib}.lib")
    head = ("// examples/halftrack-shape/settle.deck.in: a campaign template (the library is ${lib});\n"
            "// the quick settlement slice of curve %s.\n" % SHAPE_CURVE)
    with open(os.path.join(folder, "settle.deck.in"), "w") as f:
        f.write(head + text)
    with open(os.path.join(folder, "settle.toml"), "w") as f:
        f.write(SHAPE_TOML.format(curve=SHAPE_CURVE, reps=SHAPE_REPS, seed=SHAPE_SEED,
                                  last=SHAPE_SEED + SHAPE_REPS - 1, t0=t0)
                + CAMPAIGN_BODY.format(
                    deck="settle.deck.in", out="out-settle", reps=SHAPE_REPS, seed=SHAPE_SEED,
                    time="00:10:00",
                    responses=settlement_responses(t0 - REF_LEAD, 5, [
                        ("settlement_1", reading(1)),
                        ("settlement", reading(SETTLE["quick"][2]))])))


FREQ_TOML = """# Ballast settlement at three load frequencies (thesis 6.2, Figs. 6.4-6.6): the full-size
# settlement slice of decks/gen-halftrack.py (characteristic curve {curve}, Kn 20 MN/m) loaded by
# {pulses} half-sine pulses of {pulse:.0f} N at {hz:g} Hz ({pulse_s:g} s of pulse and {rest:g} s of rest a
# cycle, Fig. 6.3's definition), with the stones of library 1 (AI 670) and library 3 (AI 448),
# {reps} replicates each (seeds {seed}-{last}: replicate r is the same bed at every frequency).
#   bloks3d campaign examples/halftrack-frequency/settle-{hz:g}hz.toml --jobs 2
# The pulses start at t = {t0:.4f} s; settlement_1, settlement_10 and settlement are read in the
# rest after pulses 1, 10 and {pulses}.
"""
FREQ_CURVE, FREQ_PULSES, FREQ_HZ = "f", 100, (1.0, 5.0, 10.0)
TRACK_CARS = 20  # cycles (cars) of the track-load deck


def frequency_example(folder):
    """examples/halftrack-frequency/: one settlement template (library `${lib}`) and campaign
    per load frequency."""
    import os
    for hz in FREQ_HZ:
        name, text, t0 = settle_deck(FREQ_CURVE, "${lib}", "full", hz=hz, pulses=FREQ_PULSES)
        text = text.replace("../libraries/${lib}.lib", "../../libraries/${lib}.lib")
        head = ("// examples/halftrack-frequency/settle-%ghz.deck.in: a campaign template (the "
                "library is ${lib});\n// the full-size settlement slice of curve %s at %g Hz.\n"
                % (hz, FREQ_CURVE, hz))
        with open(os.path.join(folder, "settle-%ghz.deck.in" % hz), "w") as f:
            f.write(head + text)
        pulse_s, rest = pulse_times(hz)
        with open(os.path.join(folder, "settle-%ghz.toml" % hz), "w") as f:
            f.write(FREQ_TOML.format(curve=FREQ_CURVE, pulses=FREQ_PULSES, pulse=PULSE, hz=hz,
                                     pulse_s=pulse_s, rest=rest, reps=SHAPE_REPS,
                                     seed=SHAPE_SEED, last=SHAPE_SEED + SHAPE_REPS - 1, t0=t0)
                    + CAMPAIGN_BODY.format(
                        deck="settle-%ghz.deck.in" % hz, out="out-%ghz" % hz, reps=SHAPE_REPS,
                        seed=SHAPE_SEED, time="01:00:00",
                        responses=settlement_responses(t0 - REF_LEAD, hz, [
                            ("settlement_1", reading(1, hz)),
                            ("settlement_10", reading(10, hz)),
                            ("settlement", reading(FREQ_PULSES, hz))])))


def main():
    import argparse
    import os

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=19)
    ap.add_argument("--out", default="decks")
    ap.add_argument("--track-load", help="tie_load.csv of `bloks3d track` (defaults) to rewrite "
                    "decks/" + TRACK_CSV + " from")
    a = ap.parse_args()
    if a.track_load:
        track_load(a.track_load)
    if a.out == "decks":
        for size in ("quick", "full"):
            for curve in "abcdef":
                name, text, _ = settle_deck(curve, "lib02", size)
                with open(os.path.join("decks", name + ".deck"), "w") as f:
                    f.write(text)
            # Curve d closed by rigid transverse walls, against the periodic deck (Fig. 6.9).
            name, text, _ = settle_deck("d", "lib02", size, rigid=True)
            with open(os.path.join("decks", name + ".deck"), "w") as f:
                f.write(text)
        os.makedirs("examples/halftrack-shape", exist_ok=True)
        shape_example("examples/halftrack-shape")
        # Section 4.3: curve d under the track model's load, one car a cycle.
        name, text, _ = settle_deck("d", "lib02", "full", pulses=TRACK_CARS, track=True)
        with open(os.path.join("decks", name + ".deck"), "w") as f:
            f.write(text)
        # The thesis's ballast width (4.3, Fig. 4.6), curves d-f: three times the slice's
        # stones under a tie three times as long across.
        for curve in "def":
            name, text, _ = settle_deck(curve, "lib02", "full", wide=True)
            with open(os.path.join("decks", name + ".deck"), "w") as f:
                f.write(text)
        os.makedirs("examples/halftrack-frequency", exist_ok=True)
        frequency_example("examples/halftrack-frequency")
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
