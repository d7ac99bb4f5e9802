#!/usr/bin/env python3
"""Writes decks/shearbox-quick.deck (158 kPa), decks/shearbox-quick-248.deck and
decks/shearbox-quick-317.deck: the quick direct shear test of thesis 3.2.3 at its three normal
stresses. Same particles, same box, same stages; only the pressure BC's target differs. Run from
the repository root; the decks are checked in, so the generation points are seeded (3).

It also writes decks/shearbox-lab.deck, -lab-248 and -lab-317: the same sample in the apparatus
of docs/shearbox.md, with the apparatus parameters below (APPARATUS) as documented deck
parameters: the gap between the halves, the steel-stone friction, how the ring is held in z
while shearing, a plate that may tilt (bctype 14) and the shearing speed. The shearbox-quick
decks keep the original apparatus (their goldens)."""
import random

NORMAL_STRESSES = ((158, "shearbox-quick"), (248, "shearbox-quick-248"), (317, "shearbox-quick-317"))

def points(seed=3):
    rng = random.Random(seed)
    pts = []
    jit = lambda: rng.uniform(-0.004, 0.004)
    # Lower box (inside x 0.22-0.58, y 0.25-0.55, floor top z 0.1005): 2 layers of 5 x 4.
    for z in (0.137, 0.209):
        for y in (0.3025, 0.3675, 0.4325, 0.4975):
            for x in (0.26, 0.33, 0.40, 0.47, 0.54):
                pts.append((x + jit(), y + jit(), z))
    # Ring footprint (x, y 0.25-0.55) and above: 13 layers of 4 x 4.
    for k in range(13):
        z = 0.281 + 0.072 * k
        for y in (0.3025, 0.3675, 0.4325, 0.4975):
            for x in (0.3025, 0.3675, 0.4325, 0.4975):
                pts.append((x + jit(), y + jit(), z))
    return pts

HEAD = """// {name}: the large direct shear box of thesis 3.2 at a quick scale, {kpa} kPa (bloks3d deck).
// Box (libraries/shearbox.lib, thesis 3.2.1): lower box 0.36 x 0.30 x 0.16 m deep (master 0),
// upper ring 0.30 x 0.30 x 0.08 m (master 1) on top of it, loading plate 0.29 x 0.29 x 0.02 m
// (master 2, made after trimming). {n} library particles (libraries/shearbox-poly12.lib, sizes
// 45-55 mm) are dropped in and compacted with friction 0 and gravity 50 m/s2 between temporary
// side walls (thesis 6.1); then gravity goes back to 9.81, the walls go, particles with a corner
// above z = 0.33 are deleted (EHBK), the ballast friction becomes tan 31 deg = 0.6009 (3.2.3) and
// DT is cut to 0.1/0.15 of INIT's for the stiff loaded sample (CHNG TIMESTEP). The plate is made
// 2 mm above the trimmed sample and pressed down by the bloks3d pressure BC (bctype 13,
// docs/loading.md): down at 0.5 m/s until the sample pushes back with {kpa} kPa x 0.09 m2, then
// that force is held (the laboratory's air bladder). The lower box is then sheared by 25 mm in
// +x at 0.1 m/s while the ring is held. OUT/shear.csv: shear and normal stress (print-interval
// means) against shear displacement. Written by decks/gen-shearbox-quick.py.
// Run with: bloks3d run decks/{name}.deck
// bloks3d-library: ../libraries/shearbox-poly12.lib
// bloks3d-shear: 0:1:0.09:2
16
"""

INIT = """INIT
4
// E nu gamma: 0 ballast (26 kN/m3), 1 lower box, 2 upper ring, 3 loading plate (steel, 77 kN/m3)
9.79e7 0.25 26000.0
2.0e11 0.3 77000.0
2.0e11 0.3 77000.0
2.0e11 0.3 77000.0
// kn ks tanphi, lower triangle by rows: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3)
// compaction: ballast friction 0 (thesis 3.2.3); walls frictionless
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
2.0e7 1.0e7 0.0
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
// CTDGRT GLDGRT FRAC POWER2 (no global damping: it would cap the fall speed at g/alpha)
0.2 0.0 0.15 1
// IXBOXES IYBOXES IZBOXES BSIZE
16 16 28 0.05
"""

MASTERS = """GENM
LIBRARY
2
// proto mtype mattype scale r1 r2 r3 / centroid / BCs
// lower box: x, y, z locked (translation BCs of value 0)
0 1 1 1.0 0 0 0
0.4 0.4 0.15
3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0
// upper ring on the lower box (1 mm gap), held: x, y, z locked
1 1 2 1.0 0 0 0
0.4 0.4 0.2943
3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0
ABND
4
// temporary side walls (material 1, frictionless) over the box's inner faces, so the dropped
// particles cannot bounce out: x = 0.22 and 0.58 (lower box ends), y = 0.25 and 0.55
1 0.22 0.4 0.6 1 0 0 0
1 0.58 0.4 0.6 -1 0 0 0
1 0.4 0.25 0.6 0 1 0 0
1 0.4 0.55 0.6 0 -1 0 0
// no contacts among the steel parts: lower box (1), ring (2), plate (3)
SKCT
3
1 2
1 3
2 3
"""

TAIL = """CHNG
GRAVITY 0.0 0.0 -50.0
RUNN
20000 1000 20000 20000
CHNG
GRAVITY 0.0 0.0 -9.81
EBND
4
0 1 2 3
EHBK
0.33
CHNG
CONTACTPROP 0 0 2.0e7 1.0e7 0.6009
CHNG
TIMESTEP 0.1
GENM
LIBRARY
1
// loading plate 2 mm above z = 0.33: x, y locked; z pressed down by the pressure BC
// (13 ftype 1 = stress, DOF z, direction -z, {pa} Pa, approach 0.5 m/s, area 0.09 m2)
2 1 3 1.0 0 0 0
0.4 0.4 0.342
3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 13 1 2 0 0 -1 {pa} 0.5 0.09
RUNN
7000 500 7000 7000
MBLK
1
// master 0 (lower box): y, z locked; x moved by 25 mm at 0.1 m/s
1 0 3 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0 1 0 0 1 0 0 0.025 0.1
RUNN
17000 500 17000 17000
"""

# The apparatus of the lab decks (docs/shearbox.md says why each value).
APPARATUS = {
    # gap between the lower box's rim and the ring's bottom (m); the quick decks have 1 mm
    "gap": 0.002,
    # steel-stone friction coefficient (tan of the interface angle) of the lower box's and the
    # ring's walls, set after compaction (compaction stays frictionless)
    "steel_friction": 0.40,
    # the loading plate's friction on the stones (a bladder membrane: 0)
    "plate_friction": 0.0,
    # "locked": the ring is held in x, y, z (the frame holds it); "free": held in x and y only
    # while shearing, so it rides on the sample under its own weight and the wall friction
    "ring_z": "locked",
    # the loading plate may tilt about x and y (bctype 14)
    "tilt_plate": True,
    # lower box speed (m/s) and travel (m)
    "shear_speed": 0.025,
    "travel": 0.025,
    # rest under the normal load before shearing: REST with these limits (unbalanced-force
    # ratio, kinetic energy J) within at most this many cycles, with this global damping ratio
    # while it runs (switched off again for shearing); None: the quick decks' fixed 7000 cycles
    "rest": None,
    # the seed of the particles' start points (a replicate is another seed; 3 = the quick decks)
    "seed": 3,
    # the time step after compaction: None, the quick decks' CHNG TIMESTEP 0.1 (DT 1.50754e-5 s,
    # K1 raised with it); or (SAFETY, NPOINTS, DT): DTBK sizes DT from the stones
    # (docs/deck-format.md), DT being what it gives on this sample (from a run's log), which
    # sets the shearing cycles
    "dtbk": None,
}

# Top of the lower box's rim and the ring's bottom below its centroid (libraries/shearbox.lib).
BOX_RIM_Z = 0.15 + 0.11047169811320753
RING_BOTTOM = 0.03282051282051283

def lab_deck(kpa, name, genb, pts, a):
    ring_z = BOX_RIM_Z + a["gap"] + RING_BOTTOM
    text = HEAD.format(name=name, kpa=kpa, n=len(pts)) + INIT + MASTERS + genb + TAIL.format(pa=kpa * 1000)
    head_note = (
        "// Apparatus (docs/shearbox.md): gap %.4g m, steel-stone friction %.4g on the walls and %.4g\n"
        "// on the plate (after compaction), ring %s in z while shearing, loading plate %s,\n"
        "// shearing at %.4g m/s over %.4g m; start points seeded %d.\n"
        % (a["gap"], a["steel_friction"], a["plate_friction"], "held" if a["ring_z"] == "locked" else "free",
           "free to tilt (bctype 14)" if a["tilt_plate"] else "level", a["shear_speed"], a["travel"], a["seed"]))
    text = text.replace("// Run with: bloks3d run decks/%s.deck\n" % name,
                        head_note + "// Run with: bloks3d run decks/%s.deck\n" % name)
    text = text.replace("0.4 0.4 0.2943\n", "0.4 0.4 %.6f\n" % ring_z)
    text = text.replace("// upper ring on the lower box (1 mm gap), held: x, y, z locked",
                        "// upper ring over the lower box (%.4g mm gap), held: x, y, z locked" % (a["gap"] * 1e3))
    mus = (a["steel_friction"], a["steel_friction"], a["plate_friction"])
    chng = "".join("CHNG\nCONTACTPROP %d 0 2.0e7 1.0e7 %.6g\n" % (m, mu) for m, mu in zip((1, 2, 3), mus))
    if a["dtbk"] is None:
        step = "CHNG\nTIMESTEP 0.1\n"
        dt = 1.50754e-5
    else:
        safety, npoints, dt = a["dtbk"]
        step = ("// DT from the stones (DTBK SAFETY NPOINTS), not a 45 mm cube; the log gives the DT\n"
                "DTBK\n%g %g\n" % (safety, npoints))
    text = text.replace("CHNG\nTIMESTEP 0.1\n", chng + step)
    plate_bcs = "3 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 13 1 2 0 0 -1 %d 0.5 0.09" % (kpa * 1000)
    if a["tilt_plate"]:
        text = text.replace(plate_bcs, "4 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0 13 1 2 0 0 -1 %d 0.5 0.09 14 0 -1 0 0 1" % (kpa * 1000))
        text = text.replace("// loading plate 2 mm above z = 0.33: x, y locked; z pressed down by the pressure BC",
                            "// loading plate 2 mm above z = 0.33: x, y locked; z pressed down by the pressure BC;\n// free to tilt about x and y (14 0 -1 0 0 1)")
    ncmd = 16 + 3
    if a["rest"] is not None:
        r = a["rest"]
        old_load = "RUNN\n7000 500 7000 7000\nMBLK\n"
        assert old_load in text
        if r.get("local_damping") is not None:
            # local damping (LDMP) while at rest is reached, off again for shearing
            text = text.replace(old_load,
                "RUNN\n2000 500 2000 2000\n"
                "// the plate has reached the load; rest under it with the stones' local damping\n"
                "// (LDMP ALPHA %g), switched off again for shearing\n"
                "// REST NCYCLE_MAX NPRINT NPLOT NRESTART UFR_MAX KE_MAX\n"
                "LDMP\n%g\nREST\n%d 500 %d %d %g %g\nLDMP\n0\nMBLK\n"
                % (r["local_damping"], r["local_damping"], r["cycles"], r["cycles"], r["cycles"], r["ufr"], r["ke"]))
        else:
            text = text.replace(old_load,
                "RUNN\n2000 500 2000 2000\n"
                "// the plate has reached the load; rest under it, damped (GLDGRT %g), then undamped\n"
                "// REST NCYCLE_MAX NPRINT NPLOT NRESTART UFR_MAX KE_MAX\n"
                "CHNG\nGLDGRT %g\nREST\n%d 500 %d %d %g %g\nCHNG\nGLDGRT 0.0\nMBLK\n"
                % (r["gldgrt"], r["gldgrt"], r["cycles"], r["cycles"], r["cycles"], r["ufr"], r["ke"]))
        ncmd += 3
    v, d = a["shear_speed"], a["travel"]
    # DT after CHNG TIMESTEP 0.1 (from a run: 1.50754e-5 s) or DTBK; 400 cycles of rest at the end
    steps = int(d / v / dt) + 400
    old_mblk = "MBLK\n1\n// master 0 (lower box): y, z locked; x moved by 25 mm at 0.1 m/s\n1 0 3 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0 1 0 0 1 0 0 0.025 0.1\nRUNN\n17000 500 17000 17000\n"
    assert old_mblk in text
    mblk = "MBLK\n%d\n// master 0 (lower box): y, z locked; x moved by %.4g mm at %.4g m/s\n1 0 3 1 0 1 0 1 0 0 0 1 0 2 0 0 1 0 0 1 0 0 1 0 0 %.6g %.6g\n" % (
        2 if a["ring_z"] == "free" else 1, d * 1e3, v, d, v)
    if a["ring_z"] == "free":
        mblk += "// master 1 (ring): x, y locked; z free (it rides on the sample)\n1 1 2 1 0 0 1 0 0 0 0 1 0 1 0 1 0 0 0\n"
    nprint = max(500, (steps // 34) // 500 * 500)
    mblk += "RUNN\n%d %d %d %d\n" % (steps, nprint, steps, steps)
    text = text.replace(old_mblk, mblk)
    text = text.replace("// bloks3d-shear: 0:1:0.09:2\n16\n", "// bloks3d-shear: 0:1:0.09:2\n%d\n" % ncmd)
    return text

def write_lab(path, kpa, a):
    """Writes one lab deck at `kpa` with apparatus `a` (a copy of APPARATUS, changed) to `path`:
    the replicates and rate variants of docs/shearbox.md."""
    pts = points(a["seed"])
    genb = "GENB\nLIBRARY\n%d\n0\n" % len(pts) + "".join("%.4f %.4f %.4f\n" % p for p in pts)
    name = path.rsplit("/", 1)[-1].removesuffix(".deck")
    open(path, "w").write(lab_deck(kpa, name, genb, pts, a))

# Breakable stones for the breakage demonstration (docs/mechanisms.md "Demonstrations"): the
# quick deck at 158 and 317 kPa with BRKG switched on just before the plate is made (the same
# sample as the deck without it). Record: mat sigma0 d0 m dmin. sigma0 = 1 MPa at d0 = 5 cm,
# m = 3: chosen before running as a strength of the order of the characteristic stress F/d^2
# that strong chains reach at these normal stresses (a few times sigma_n); dmin = 44 mm >=
# (6/pi)^(1/3) * BSIZMN = 43.4 mm, the lightest fragment the deck's DT resolves. The stones'
# equivalent diameters are 37-50 mm (median 44 mm), so most fragments leave as fines: a stone
# that breaks is crushed. (Halves kept, dmin 31 mm at DT 0.06, stopped on the overlap guard:
# docs/mechanisms.md "Demonstrations".)
BRKG = (0, 1.0e6, 0.05, 3, 0.044)
# A third sigma0, 10 MPa, chosen before running between the two tried (1 MPa: the sample is
# crushed; 20 MPa: one stone breaks, during the plate's approach); m and dmin as BRKG.
BRKG10 = (0, 1.0e7, 0.05, 3, 0.044)
MEASURED10 = {
    158: "// Measured (seeds 20100-20102, max shear stress while shearing): 116.5, 227.7, 110.3 kPa\n"
         "// against 213.1, 395.8, 157.7 kPa without BRKG (mean -41%, secant friction angle 58.3 ->\n"
         "// 43.8 deg); 1, 6 and 3 stones broken (0.13, 1.28, 0.59 kg).\n",
    317: "// Measured (seeds 20100-20102, max shear stress while shearing): 255.5, 250.8, 113.6 kPa\n"
         "// against 369.4, 583.4, 300.6 kPa without BRKG (mean -51%, secant friction angle 52.8 ->\n"
         "// 33.1 deg); 9, 16 and 5 stones broken (1.14, 2.36, 0.47 kg).\n",
}

def brkg_deck(text, name, kpa, rec=BRKG, measured=None):
    """The quick deck `text` with BRKG switched on for the ballast after compaction and
    trimming, just before the plate is made: the same sample as the deck without it, breakable
    from the normal loading on."""
    base = name.removesuffix("-brkg").removesuffix("-brkg10").replace("-brkg-", "-").replace("-brkg10-", "-")
    text = text.replace("// {0}: the large direct shear box".format(base),
        "// {0}: the large direct shear box".format(name), 1)
    note = ("// Breakable stones (BRKG, docs/mechanisms.md): from the normal loading on, the ballast (material 0)\n"
            "// splits when F/d^2 exceeds its Weibull strength: sigma0 %.4g Pa at d0 %.4g m, m %.4g; fragments\n"
            "// below dmin %.4g m leave as fines. history.csv: broken_mass, fines_mass, breaks. The same deck\n"
            "// without the BRKG command is decks/%s.deck; docs/mechanisms.md \"Demonstrations\" gives both.\n"
            % (rec[1], rec[2], rec[3], rec[4], base))
    measured = measured[kpa] if measured else {
        158: "// Measured (seed 20100): the plate's pressure BC never reaches 158 kPa (reaction at most\n"
             "// 4.8 kN of 14.2 kN): it stays a piston at 0.5 m/s and crushes the sample (280 splits,\n"
             "// 30.3 kg broken and to fines); peak shear stress 0.1 kPa against 213 kPa without BRKG.\n",
        317: "// Measured (seed 20100): the plate's pressure BC never reaches 317 kPa (at most 53 kPa):\n"
             "// it stays a piston at 0.5 m/s and crushes the sample (172 splits, 20.1 kg broken, 17.9 kg\n"
             "// fines); peak shear stress 0.1 kPa against 369.4 kPa without BRKG. Not the intended demo.\n",
    }[kpa]
    run_with = "// Run with: bloks3d run decks/%s.deck\n" % base
    assert run_with in text
    text = text.replace(run_with, note + measured + "// Run with: bloks3d run decks/%s.deck\n" % name)
    old = "CHNG\nTIMESTEP 0.1\n"
    assert old in text
    text = text.replace(old, old + "BRKG\n1\n// mat sigma0 d0 m dmin\n%d %.6g %.6g %.6g %.6g\n" % rec)
    text = text.replace("// bloks3d-shear: 0:1:0.09:2\n16\n", "// bloks3d-shear: 0:1:0.09:2\n17\n")
    return text

def main():
    pts = points()
    genb = "GENB\nLIBRARY\n%d\n0\n" % len(pts) + "".join("%.4f %.4f %.4f\n" % p for p in pts)
    for kpa, name in NORMAL_STRESSES:
        text = HEAD.format(name=name, kpa=kpa, n=len(pts)) + INIT + MASTERS + genb + TAIL.format(pa=kpa * 1000)
        open("decks/%s.deck" % name, "w").write(text)
        if kpa in (158, 317):
            bname = name + "-brkg" if kpa == 158 else name.replace("-%d" % kpa, "-brkg-%d" % kpa)
            open("decks/%s.deck" % bname, "w").write(brkg_deck(text, bname, kpa))
            bname = bname.replace("-brkg", "-brkg10")
            open("decks/%s.deck" % bname, "w").write(
                brkg_deck(text, bname, kpa, BRKG10, MEASURED10))
        lab = name.replace("shearbox-quick", "shearbox-lab")
        write_lab("decks/%s.deck" % lab, kpa, APPARATUS)

if __name__ == "__main__":
    main()
