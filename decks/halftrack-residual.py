#!/usr/bin/env python3
"""Per load pulse of a halftrack-slice run (decks/gen-halftrack.py): the tie's settlement and the
residual horizontal force on the transverse boundary, both read in the last quarter of the rest
after each pulse (the pulse train starts after 190,000 cycles: 5 Hz half-sines of 0.1 s, each
followed by 0.1 s rest).

    python3 decks/halftrack-residual.py RUN_FOLDER [RUN_FOLDER ...]

The tie is the last master, the compaction plate the one before it. The force is the mean x
reaction of the two locked walls (the masters before the plate, |fx_mean|, N) where the run has
them, else periodic.csv's force_x (what the stones
carry across the periodic boundary, N). Settlement is the tie's drop since the end of the 600 N
stage (mm)."""
import csv
import os
import sys

PULSE_START_CYCLE = 190000
PERIOD = 0.2
PULSES = 8


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def report(run):
    masters = rows(os.path.join(run, "masters.csv"))
    tie_id = max(int(r["master"]) for r in masters)
    tie = [r for r in masters if int(r["master"]) == tie_id]
    dt = float(tie[0]["time"]) / float(tie[0]["cycle"])
    t0 = PULSE_START_CYCLE * dt
    z0 = [float(r["z"]) for r in tie if float(r["time"]) <= t0 + 1e-12][-1]
    walls = [r for r in masters if int(r["master"]) < tie_id - 1]
    per_path = os.path.join(run, "periodic.csv")
    periodic = rows(per_path) if os.path.exists(per_path) else []
    print("%s (%s)" % (run, "periodic boundary" if periodic else "rigid walls"))
    print("pulse  settlement_mm  residual_force_N")

    def window(t, k):
        a = t0 + PERIOD * k + 0.75 * PERIOD
        return a <= t < t0 + PERIOD * (k + 1)

    for k in range(-1, PULSES):
        if k < 0:
            sel = lambda t: t0 - 0.05 <= t <= t0
        else:
            sel = lambda t, k=k: window(t, k)
        zs = [float(r["z"]) for r in tie if sel(float(r["time"]))]
        if periodic:
            fs = [float(r["force_x"]) for r in periodic if sel(float(r["time"]))]
        else:
            fs = [abs(float(r["fx_mean"])) for r in walls if sel(float(r["time"]))]
        if not zs or not fs:
            continue
        settle = 1000 * (z0 - sum(zs) / len(zs))
        print("%5s  %13.3f  %16.2f" % (k + 1 if k >= 0 else "0", settle, sum(fs) / len(fs)))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for run in sys.argv[1:]:
        report(run)


if __name__ == "__main__":
    main()
