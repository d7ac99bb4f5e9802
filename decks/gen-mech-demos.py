#!/usr/bin/env python3
"""Writes the small demonstration decks of docs/mechanisms.md "Demonstrations": a
mini-oedometer of 27 library stones (libraries/shearbox-poly12.lib, 45-55 mm) in a frictionless
0.21 x 0.21 m box under a loading plate (master 0, libraries/shearbox.lib's plate at scale 0.6:
0.174 x 0.174 x 0.012 m), in three tests, each as a pair of decks that differ only in one
mechanism command:

  oedo-pulses(-brkg).deck      a half-sine pulse train on the plate (bctype 11), with/without BRKG
  oedo-stiffness(-hrtz).deck   unload-reload stiffness at three plate loads, with/without HRTZ
  tie-cycles(-wear).deck       the plate, pressed down, pushed sideways back and forth, with/without WEAR

Every deck makes the same sample (seeded start points, the run's seed for the library draws):
dropped from a grid, settled under gravity with the plate on top. The mechanism is
switched on after that, so the two decks of a pair are the same run up to it. Run from the
repository root; the decks are checked in."""
import random

# Weibull strength of the stones in the breakage demos (the same record as the quick shear box
# decks, decks/gen-shearbox-quick.py BRKG): mat sigma0 d0 m dmin.
from importlib.util import spec_from_file_location, module_from_spec
_spec = spec_from_file_location("gsq", __file__.replace("gen-mech-demos.py", "gen-shearbox-quick.py"))
_gsq = module_from_spec(_spec)
_spec.loader.exec_module(_gsq)
BRKG = _gsq.BRKG
DT_01 = 1.50754e-5  # DT at FRAC 0.1 (kn 2e7, BSIZMN 0.035, 26 kN/m3)

PLATE_AREA = 0.174 * 0.174  # m2

def points(seed=5):
    rng = random.Random(seed)
    jit = lambda: rng.uniform(-0.004, 0.004)
    pts = []
    for z in (0.145, 0.217, 0.289):
        for y in (0.335, 0.4, 0.465):
            for x in (0.335, 0.4, 0.465):
                pts.append((x + jit(), y + jit(), z))
    return pts

INIT = """INIT
3
// E nu gamma: 0 ballast (E only enters HRTZ), 1 box walls and floor, 2 plate (steel)
5.0e9 0.25 26000.0
2.0e11 0.3 77000.0
2.0e11 0.3 77000.0
// kn ks tanphi: (0,0) ballast; (1,0) frictionless walls and floor; (1,1); (2,0) plate on
// ballast; (2,1) (2,2)
2.0e7 1.0e7 0.6
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.6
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
// CTDGRT GLDGRT FRAC POWER2 (no global damping: it would cap the fall speed at g/alpha; DT = 0.1
// of the critical step of the reference mass rho*BSIZMN^3, as in the quick shear box)
0.2 0.0 0.1 1
// IXBOXES IYBOXES IZBOXES BSIZE
16 16 16 0.05
ABND
5
// floor z = 0.1 and four frictionless walls: inside x, y 0.295-0.505
1 0.4 0.4 0.1 0 0 1 0
1 0.295 0.4 0.4 1 0 0 0
1 0.505 0.4 0.4 -1 0 0 0
1 0.4 0.295 0.4 0 1 0 0
1 0.4 0.505 0.4 0 -1 0 0
GENM
LIBRARY
1
// plate (libraries/shearbox.lib prototype 2 at scale 0.6: 0.174 x 0.174 x 0.012 m), above the
// stones: x, y locked, z free (it settles onto the sample under its weight)
2 1 2 0.6 0 0 0
0.4 0.4 0.36
2 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0
"""

def genb():
    pts = points()
    return "GENB\nLIBRARY\n%d\n0\n" % len(pts) + "".join("%.4f %.4f %.4f\n" % p for p in pts)

SETTLE = """RUNN
40000 1000 40000 40000
"""

LOCKS = "1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0"  # x and y locked (MBLK reads speed)

# Measured (docs/mechanisms.md "Demonstrations"; seed 20100, one thread): written into each deck.
MEASURED = {
    "oedo-pulses": "plate settlement after the 8th pulse 0.001 mm (at most 0.027 mm at a rest): elastic.",
    "oedo-pulses-brkg": "the first pulse crushes all 27 stones (35 splits, 62 fines, 3.57 kg); the plate\n"
                        "// settles 90.8 mm onto the floor (0.001 mm without BRKG).",
    "oedo-pulses-brkg20": "over seeds 20100-20109, mean settlement after the 8th pulse (from cycle 55,000)\n"
                          "// 2.15 mm against 0.90 mm without BRKG; stones broke in 2 of the 10 samples (seed\n"
                          "// 20101: 2 fines, 18.8 mm against 6.2 mm; 20102: one split, halves kept, no change).",
    "oedo-pulses-dt06": "plate settlement after the 8th pulse 0.000 mm: elastic.",
    "oedo-pulses-brkg-halves": "all 27 stones crushed within 0.036 s of the first pulse (93 splits, 120\n"
                               "// fines); the plate settles 90.8 mm onto the floor (0.000 mm without BRKG).",
    "tie-cycles": "peak |fx_mean| in cycles 1-5: 60.5, 63.6, 54.5, 41.8, 26.5 N.",
    "tie-cycles-wear": "peak |fx_mean| in cycles 1-5: 8.7, 38.7, 18.1, 4.7, 6.5 N (60.5 ... 26.5 N\n"
                       "// without WEAR); most worn surface W = 0.022 J. Over seeds 20100-20104 (--seed):\n"
                       "// means 39, 19, 17, 11, 16 N against 80, 35, 122, 109, 54 N without WEAR, lower in\n"
                       "// cycles 2-5 for every seed; the seeds scatter as much (docs/mechanisms.md).",
    "oedo-stiffness": "reload stiffness 2.93e7, 2.93e7, 3.08e7 N/m at F = 300, 1200, 4800 N (F^0.018).",
    "oedo-stiffness-hrtz": "reload stiffness 5.09e6, 7.37e6, 9.86e6 N/m at F = 300, 1200, 4800 N\n"
                           "// (F^0.238, x1.94; linear: F^0.018, x1.05).",
}

def deck(name, head, body, ncmd):
    head = head.rstrip("\n") + "\n// Measured: " + MEASURED[name] + "\n"
    text = head.rstrip("\n") + "\n// bloks3d-library: ../libraries/shearbox-poly12.lib\n"
    text += "%d\n" % ncmd + INIT + genb() + SETTLE + body
    open("decks/%s.deck" % name, "w").write(text)

# WEAR's w0: the frictional work booked to the most worn surface per load cycle in
# tie-cycles.deck (0.040 J in 5 cycles: 0.008 J), rounded; a first choice of 10 J (from an
# estimate of the lateral force) wore nothing (docs/mechanisms.md "Demonstrations").
W0 = 0.01

# BRKG variant "halves": dmin 31 mm keeps the halves of most stones, at DT 0.06 of the critical
# step (a 31 mm fragment's mass is 0.36 of rho*BSIZMN^3; sqrt(0.36) = 0.6).
HALVES = (0, 1.0e6, 0.05, 3, 0.031)

# BRKG variant "strong": sigma0 20 MPa, the order of the crushing loads of 40-50 mm ballast
# stones (tens of kN) over d^2; m and dmin as BRKG.
STRONG = (0, 2.0e7, 0.05, 3, 0.044)

def pulses(with_brkg, halves=False, strong=False):
    f0, amp, hz, rest, n = 600.0, 9000.0, 5.0, 0.1, 8
    name = "oedo-pulses-brkg" if with_brkg else "oedo-pulses"
    if halves:
        name += "-halves" if with_brkg else "-dt06"
    if strong:
        name += "20"
    brkg = HALVES if halves else (STRONG if strong else BRKG)
    dt = DT_01 * (0.6 if halves else 1.0)
    head = f"""// {name}: breakage raising settlement under repeated load (docs/mechanisms.md
// "Demonstrations"). A mini-oedometer: 27 stones (45-55 mm) in a frictionless 0.21 x 0.21 m box
// under a 0.174 x 0.174 m plate (master 0), settled, then pressed by {f0:g} N and a half-sine
// pulse train of {amp:g} N more (bctype 11: {hz:g} Hz, {rest:g} s rest, {n} pulses; peak
// {(f0 + amp) / PLATE_AREA / 1e3:.0f} kPa, thesis Fig. 6.3's pulse at a shorter period).
// masters.csv: the plate's z (master 0); its settlement from the first pulse on.
"""
    if halves:
        head += ("// DT 0.06 of the critical step from the settled sample on (CHNG TIMESTEP), and BRKG's dmin\n"
                 "// 31 mm, so the halves of most stones are kept. %s\n"
                 % ("BRKG from the first pulse on; without it: decks/oedo-pulses-dt06.deck." if with_brkg
                    else "The same deck with BRKG: decks/oedo-pulses-brkg-halves.deck."))
    elif strong:
        head += ("// BRKG from the first pulse on with sigma0 20 MPa (decks/oedo-pulses-brkg.deck: 1 MPa);\n"
                 "// history.csv: broken_mass, fines_mass, breaks. Without it: decks/oedo-pulses.deck.\n"
                 "// One sample says little: run seeds 20100-20109 (--seed) of both decks.\n")
    elif with_brkg:
        head += ("// BRKG from the first pulse on (the same record as decks/shearbox-quick-brkg.deck);\n"
                 "// history.csv: broken_mass, fines_mass, breaks. Without it: decks/oedo-pulses.deck.\n")
    else:
        head += "// The same deck with BRKG (from the first pulse on): decks/oedo-pulses-brkg.deck.\n"
    body = "CHNG\nTIMESTEP 0.06\n" if halves else ""
    body += f"""MBLK
1
// plate: x, y locked; a constant {f0:g} N down on z (its weight adds)
1 0 3 {LOCKS} 2 0 2 0 0 -1 {f0:g} 0
RUNN
15000 1000 15000 15000
"""
    if with_brkg:
        body += "BRKG\n1\n// mat sigma0 d0 m dmin\n%d %.6g %.6g %.6g %.6g\n" % brkg
    dur = n / hz
    ncyc = int(round(dur / dt)) + 2000
    nplot = int(round(0.25 / hz / dt))
    body += f"""MBLK
1
// plate: x, y locked; {f0:g} N down, plus the pulse train 11 0 2 0 0 -1 amplitude f rest duration
1 0 4 {LOCKS} 2 0 2 0 0 -1 {f0:g} 0 11 0 2 0 0 -1 {amp:g} {hz:g} {rest:g} {dur:g}
// VTK plots every {0.25 / hz:g} s: every fourth at a pulse's peak
RUNN
{ncyc} 1000 {nplot} {ncyc}
"""
    deck(name, head, body, 9 + (1 if with_brkg else 0) + (1 if halves else 0))

def stiffness(with_hrtz):
    loads = (300.0, 1200.0, 4800.0)
    name = "oedo-stiffness-hrtz" if with_hrtz else "oedo-stiffness"
    head = f"""// {name}: Hertz contacts changing the sample's stiffness with confinement (docs/
// mechanisms.md "Demonstrations"). The mini-oedometer of decks/oedo-pulses.deck (27 stones
// under a 0.174 x 0.174 m plate, master 0), damped (GLDGRT 0.3), loaded by a constant plate force
// (bctype 2) in steps: at each of F = {", ".join("%g" % f for f in loads)} N it is loaded to 1.1 F,
// unloaded to F and reloaded to 1.1 F (12000 cycles each); the small-strain stiffness is
// 0.1 F / (z(F) - z(1.1 F)) of the reload, from masters.csv's plate z at the end of each step.
"""
    if with_hrtz:
        head += ("// HRTZ (ballast-ballast and ballast-plate, R* = 0: half the smaller stone's equivalent\n"
                 "// diameter; E = 5 GPa, nu = 0.25) from the first load step on. Without it:\n"
                 "// decks/oedo-stiffness.deck (the pair table's linear kn).\n")
    else:
        head += "// The same deck with HRTZ: decks/oedo-stiffness-hrtz.deck.\n"
    body = "CHNG\nGLDGRT 0.3\n"
    n = 1
    if with_hrtz:
        body += "HRTZ\n2\n// mat1 mat2 radius (0: half the smaller block's equivalent diameter)\n0 0 0\n0 2 0\n"
        n += 1
    for f in loads:
        for g, what in ((1.1 * f, "load to 1.1 F"), (f, "unload to F"), (1.1 * f, "reload to 1.1 F")):
            body += f"""MBLK
1
// F = {f:g} N: {what}, {g:g} N
1 0 3 {LOCKS} 2 0 2 0 0 -1 {g:g} 0
RUNN
12000 1000 12000 12000
"""
            n += 2
    deck(name, head, body, 5 + n)

def tie(with_wear):
    load, amp, hz, n = 1000.0, 0.005, 4.0, 5
    name = "tie-cycles-wear" if with_wear else "tie-cycles"
    head = f"""// {name}: wear lowering lateral resistance with load cycles (docs/mechanisms.md
// "Demonstrations"). The mini-oedometer of decks/oedo-pulses.deck: the 0.174 x 0.174 m plate
// (master 0, a tie's footing, tan phi = 0.6 on the ballast) is pressed down by {load:g} N
// and pushed sideways back and forth in x (a sine displacement, {amp * 1e3:g} mm at {hz:g} Hz,
// {n} cycles) while y stays locked. masters.csv: the plate's fx_mean (the lateral resistance);
// its peak |fx_mean| in each cycle. mechanisms.csv: friction_work, max_surface_wear.
"""
    if with_wear:
        head += (f"// WEAR (ballast-ballast and ballast-plate: tan phi_r 0.3, w0 {W0:g} J) from the first push\n"
                 "// on. Without it: decks/tie-cycles.deck.\n")
    else:
        head += "// The same deck with WEAR: decks/tie-cycles-wear.deck.\n"
    body = f"""MBLK
1
// plate: x, y locked; {load:g} N down on z
1 0 3 {LOCKS} 2 0 2 0 0 -1 {load:g} 0
RUNN
10000 1000 10000 10000
"""
    k = 2
    if with_wear:
        body += "WEAR\n2\n// mat1 mat2 tanphi_r w0 (J)\n0 0 0.3 %g\n0 2 0.3 %g\n" % (W0, W0)
        k += 1
    dur = n / hz
    ncyc = int(round(dur / 1.50754e-5)) + 1000
    body += f"""MBLK
1
// plate: y locked; {load:g} N down; x displaced by {amp:g} m sin(2 pi {hz:g} t) for {dur:g} s
1 0 3 1 0 1 0 1 0 0 0 2 0 2 0 0 -1 {load:g} 0 1 1 0 1 0 0 {amp:g} {hz:g} {dur:g}
RUNN
{ncyc} 500 {ncyc} {ncyc}
"""
    k += 2
    deck(name, head, body, 5 + k)

def main():
    for b in (False, True):
        pulses(b)
        pulses(b, halves=True)
        if b:
            pulses(b, strong=True)
        stiffness(b)
        tie(b)

if __name__ == "__main__":
    main()
