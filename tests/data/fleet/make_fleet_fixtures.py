#!/usr/bin/env python3
"""Fixtures of tests/fleet and tests/cli/rul.cmake (run once; the outputs are committed).

Real snapshots: FEMTO / PRONOSTIA bearings of the IEEE PHM 2012 challenge (Learning_set of the
public dataset, e.g. github.com/Lucky-Loek/ieee-phm-2012-data-challenge-dataset). Each fixture unit
keeps 16, 12 or 10 of its snapshots (Bearing1_1, 2_1, 3_1: the longer the real life, the more)
spread evenly over the whole life (the last file included) and the first
ROWS samples of each, renumbered acc_1 .. acc_N without zero padding so that natural ordering
(acc_2 < acc_10) is exercised. header_semicolon/ is Bearing3_1's fixture rewritten with ';' and a
header row (names hour;minute;second;microsecond;horiz;vert). fleet_table.csv is a synthetic long
table (seeded): 4 units whose wear w = exp(b t) grows to 1 at their failure cycle.

usage: make_fleet_fixtures.py /path/to/femto
"""
import math
import os
import random
import sys

ROWS = 128
KEEP = {"Bearing1_1": 16, "Bearing2_1": 12, "Bearing3_1": 10}  # longer real life, more snapshots
UNITS = list(KEEP)
here = os.path.dirname(os.path.abspath(__file__))


def natural_key(name):
    import re
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]


def trimmed(path):
    with open(path) as f:
        return [next(f) for _ in range(ROWS)]


def write_units(femto):
    for unit in UNITS:
        src = os.path.join(femto, "Learning_set", unit)
        files = sorted((f for f in os.listdir(src) if f.startswith("acc_")), key=natural_key)
        picks = [round(i * (len(files) - 1) / (KEEP[unit] - 1)) for i in range(KEEP[unit])]
        out = os.path.join(here, "femto", unit)
        os.makedirs(out, exist_ok=True)
        for k, p in enumerate(picks, start=1):
            with open(os.path.join(out, f"acc_{k}.csv"), "w") as f:
                f.writelines(trimmed(os.path.join(src, files[p])))
        if unit == "Bearing3_1":
            hdr = os.path.join(here, "header_semicolon", unit)
            os.makedirs(hdr, exist_ok=True)
            for k in range(1, KEEP[unit] + 1):
                with open(os.path.join(out, f"acc_{k}.csv")) as f:
                    lines = f.readlines()
                with open(os.path.join(hdr, f"acc_{k}.csv"), "w") as f:
                    f.write("hour;minute;second;microsecond;horiz;vert\n")
                    f.writelines(line.replace(",", ";") for line in lines)


def write_table():
    rng = random.Random(13)
    lives = [40, 55, 70, 48]
    rows = []
    for u, life in enumerate(lives, start=1):
        b = math.log(1.0 / 0.05) / life  # w(0) = 0.05, w(life) = 1
        for cycle in range(1, life + 1):
            w = 0.05 * math.exp(b * cycle)
            rows.append((f"u{u}", cycle, w + rng.gauss(0, 0.01), 20 + 5 * w + rng.gauss(0, 0.1),
                         rng.gauss(0, 1)))
    with open(os.path.join(here, "fleet_table.csv"), "w") as f:
        f.write("unit,cycle,wear,temperature,noise\n")
        for r in rows:
            f.write(f"{r[0]},{r[1]},{r[2]:.6g},{r[3]:.6g},{r[4]:.6g}\n")


if __name__ == "__main__":
    write_units(sys.argv[1])
    write_table()
