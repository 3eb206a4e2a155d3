#!/usr/bin/python3
"""NumPy peer of bench/fleet.cpp (BM_femto_read_featurise): read every FEMTO snapshot of the
17 bearings (Learning_set + Test_set) with np.loadtxt, columns 5 and 6 (horizontal and vertical
acceleration), and compute the same 14 features per channel as phm::fleet::snapshot_features
(mean, rms, std, var, peak_to_peak, max, min, crest_factor, skewness, kurtosis, shape_factor,
impulse_factor, clearance_factor, peak). One process, like a NumPy user would write it.

    /usr/bin/python3 bench/peers/femto_peer.py /path/to/femto [phm_features.csv]

If a CSV of phm's features (unit,time,c5_mean,...; e.g. `phm::fleet::to_table` output) is given,
the largest relative difference between the two is printed as a correctness check.
Prints the wall time of the peer; compare with bench_fleet's BM_femto_read_featurise run right
before or after it on the same machine.
"""
import os
import re
import sys
import time

import numpy as np

NAMES = ["mean", "rms", "std", "var", "peak_to_peak", "max", "min", "crest_factor", "skewness", "kurtosis",
         "shape_factor", "impulse_factor", "clearance_factor", "peak"]


def natural_key(name):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]


def features(x):
    n = x.size
    mean = x.mean()
    d = x - mean
    m2 = (d * d).mean()
    rms = np.sqrt((x * x).mean())
    mx, mn = x.max(), x.min()
    peak = max(abs(mx), abs(mn))
    abs_mean = np.abs(x).mean()
    skew = (d ** 3).mean() / m2 ** 1.5
    kurt = (d ** 4).mean() / m2 ** 2
    clearance = peak / np.sqrt(np.abs(x)).mean() ** 2
    return [mean, rms, np.sqrt(m2), m2, mx - mn, mx, mn, peak / rms, skew, kurt, rms / abs_mean, peak / abs_mean,
            clearance, peak]


def main():
    root = sys.argv[1]
    folders = []
    for s in ("Learning_set", "Test_set"):
        folders += [os.path.join(root, s, b) for b in sorted(os.listdir(os.path.join(root, s)))]
    t0 = time.perf_counter()
    rows = {}
    count = 0
    for folder in folders:
        files = sorted((f for f in os.listdir(folder) if re.fullmatch(r"acc_.*\.csv", f)), key=natural_key)
        out = np.empty((len(files), 2 * len(NAMES)))
        for k, f in enumerate(files):
            x = np.loadtxt(os.path.join(folder, f), delimiter=",", usecols=(4, 5))
            out[k, : len(NAMES)] = features(x[:, 0])
            out[k, len(NAMES):] = features(x[:, 1])
        rows[os.path.basename(folder)] = out
        count += len(files)
    elapsed = time.perf_counter() - t0
    print(f"femto_peer: {len(folders)} units, {count} snapshots, read + features {elapsed:.2f} s (NumPy {np.__version__})")
    if len(sys.argv) > 2:
        import csv
        with open(sys.argv[2]) as f:
            reader = csv.reader(f)
            header = next(reader)
            cols = [header.index(f"c{c}_{n}") for c in (5, 6) for n in NAMES]
            worst, seen = 0.0, {}
            for r in reader:
                k = seen.get(r[0], 0)
                seen[r[0]] = k + 1
                ours = np.array([float(r[c]) for c in cols])
                ref = rows[r[0]][k]
                worst = max(worst, float(np.max(np.abs(ours - ref) / np.maximum(1e-300, np.abs(ref) + 1e-12))))
        print(f"femto_peer: largest relative difference phm vs NumPy over all features: {worst:.3g}")


if __name__ == "__main__":
    main()
