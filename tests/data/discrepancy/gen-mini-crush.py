#!/usr/bin/env python3
"""Writes mini-crush.deck.in (tests/discrepancy.rs, the hidden breakage case): an 8 x 8 array of
4 cm cube stones on a floor, each under its own 6 x 6 x 1 cm platen (a master block). Every
platen is pushed down by a half-sine displacement pulse of amplitude ${squeeze} m (0.05 s, bctype
11 ftype 1) and lifted back: a single-particle crushing series of 64 stones at one peak load.
Run: python3 gen-mini-crush.py > mini-crush.deck.in"""

N = 8
PITCH = 0.1
A = 0.04  # stone edge, m
P = 0.06  # platen side, m
T = 0.01  # platen thickness, m
FLOOR = 0.1

FACES = ["4 0 3 2 1", "4 4 5 6 7", "4 0 1 5 4", "4 3 7 6 2", "4 0 4 7 3", "4 1 2 6 5"]
NEIGH = ["3 1 3 4", "3 0 2 5", "3 1 3 6", "3 0 2 7", "3 0 5 7", "3 1 4 6", "3 2 5 7", "3 3 4 6"]


def box(hx, hy, hz):
    return [(sx * hx, sy * hy, sz * hz) for sz in (-1, 1)
            for (sx, sy) in ((-1, -1), (1, -1), (1, 1), (-1, 1))]


def block(nind, c, corners):
    out = [f"2 0 8 {nind} 6 0", " ".join(f"{v:.6g}" for v in c)]
    out += [" ".join(f"{v:.6g}" for v in p) for p in corners]
    return out + FACES + NEIGH


def main():
    lines = [
        "// mini-crush: a single-particle crushing series of 64 stones (tests/discrepancy.rs, the",
        "// hidden breakage case; written by gen-mini-crush.py). Each 4 cm cube stands on the floor",
        "// under its own platen (a master block), which a half-sine displacement pulse of",
        "// amplitude ${squeeze} m pushes down and lifts back within 0.05 s. The stones never touch",
        "// one another, so each is loaded alone; history.csv's broken_mass is the mass of those that",
        "// broke (a deck with BRKG).",
        "5",
        "INIT",
        "1",
        "9.79e7 0.25 26000.0",
        "2.0e7 1.0e7 0.6",
        "0.0 0.0 -9.81",
        "0.03 0.045 0.04 0.05",
        "0",
        "0.2 0.0 0.15 1",
        "20 20 20 0.05",
        "ABND",
        "1",
        f"0 0.5 0.5 {FLOOR} 0 0 1 0",
        "GENB",
        "FILE",
        str(2 * N * N),
    ]
    centres = [(0.5 + (i - (N - 1) / 2) * PITCH, 0.5 + (j - (N - 1) / 2) * PITCH)
               for i in range(N) for j in range(N)]
    for (x, y) in centres:
        lines += block(-1, (x, y, FLOOR + A / 2), box(A / 2, A / 2, A / 2))
    for k, (x, y) in enumerate(centres):
        lines += block(k, (x, y, FLOOR + A + T / 2), box(P / 2, P / 2, T / 2))
    lines += ["GENM", "FILE", str(N * N)]
    for k in range(N * N):
        lines += [
            "1 8 1 0",
            f"{N * N + k} 0 1 2 3 4 5 6 7",
            "3",
            "1 0 0 1 0 0 0 0",
            "1 0 1 0 1 0 0 0",
            "11 1 2 0 0 -1 ${squeeze} 10 10 0.05",
        ]
    lines += ["RUNN", "2000 2000 2000 1000000"]
    print("\n".join(lines))


main()
