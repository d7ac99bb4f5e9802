#!/usr/bin/env python3
"""The tie's settlement after each load cycle of a settlement run (decks/gen-halftrack.py:
decks/halftrack-[quick-|wide-|track-]lib02-<c>.deck, examples/halftrack-shape,
examples/halftrack-frequency), read in the middle of the rest after each half-sine pulse (a
quarter cycle before the cycle's end, at the header's `hz`), or as long before each cycle's
end as the header says ("0.05 s before the end of the last cycle": the track-load deck), from
the reference its header names (its `settlement(master=1, from_time=T, ...)` line, a print of
the static load just before the cycles, which start where the header says, "the pulses start
at t = T0 s").

    python3 decks/halftrack-settlement.py DECK RUN_FOLDER [--csv OUT.csv]

prints the settlement (mm) after pulses 1, 2, ... and the residual horizontal force (Fig.
6.9's measure: what the stones carry across the periodic boundary, `periodic.csv` force_x, or
the rigid deck's transverse walls' mean |fx_mean|, N) in the same part of the rest, and before
the first pulse; --csv writes `cycles,settlement` (load
cycles, m) for `bloks3d stats settle --csv OUT.csv --law power` (Eq. 2.3, extrapolated to the
678,528 load cycles of the TTCI section, thesis 4.3)."""
import argparse
import csv
import os
import re



def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("deck")
    ap.add_argument("run")
    ap.add_argument("--csv")
    a = ap.parse_args()
    head = open(a.deck).read()
    m = re.search(r"settlement\(master=(\d+), from_time=([0-9.]+), loads=[0-9.]+, hz=([0-9.]+)",
                  head)
    p = re.search(r"the pulses start at t = ([0-9.]+) s", head)
    if not (m and p):
        raise SystemExit("%s: the header names no `settlement(master=M, from_time=T)` or no "
                         "pulse start" % a.deck)
    master, tref, t0 = m.group(1), float(m.group(2)), float(p.group(1))
    # One load cycle (s), and when in it the settlement is read: a quarter cycle before its end
    # (the middle of a half-sine's rest), or as the header says (the track-load deck).
    period = 1.0 / float(m.group(3))
    r = re.search(r"([0-9.]+) s before the end of the last cycle", head)
    before = float(r.group(1)) if r else 0.25 * period
    with open(os.path.join(a.run, "masters.csv")) as f:
        tie = [(float(r["time"]), float(r["z"])) for r in csv.DictReader(f) if r["master"] == master]
    if not tie:
        raise SystemExit("%s: no rows of master %s" % (a.run, master))

    def z_at(t):
        return min(tie, key=lambda r: abs(r[0] - t))[1]

    z0 = z_at(tref)
    out = []
    n = 1
    while t0 + n * period - before <= tie[-1][0]:
        out.append((n, z0 - z_at(t0 + n * period - before)))
        n += 1
    print("%s: settlement after pulses 1-%d (mm): %s" % (
        a.run, len(out), " ".join("%.1f" % (1000 * s) for _, s in out)))
    def mean_force(lo, hi):
        v = [fx for t, fx in force if lo <= t <= hi]
        return sum(v) / len(v) if v else float("nan")

    per = os.path.join(a.run, "periodic.csv")
    if os.path.exists(per):
        with open(per) as f:
            force = [(float(r["time"]), float(r["force_x"])) for r in csv.DictReader(f)]

    else:
        # The rigid deck: the transverse walls' x reactions (masters 0 and 1), their mean |fx|.
        with open(os.path.join(a.run, "masters.csv")) as f:
            force = [(float(r["time"]), abs(float(r["fx_mean"]))) for r in csv.DictReader(f)
                     if r["master"] in ("0", "1")]
    before = mean_force(t0 - 0.05, t0)
    after = [mean_force(t0 + n * period - 2 * before, t0 + n * period) for n, _ in out]
    print("%s: residual horizontal force before the pulses and after pulses 1-%d (N): %.0f | %s"
          % (a.run, len(out), before, " ".join("%.0f" % f for f in after)))
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("cycles,settlement\n")
            for n, s in out:
                f.write("%d,%.6e\n" % (n, s))


if __name__ == "__main__":
    main()
