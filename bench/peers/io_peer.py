#!/usr/bin/python3
"""Peer benchmark for phm::io, side by side in one run (CPU times, best of repeats).

usage: /usr/bin/python3 bench/peers/io_peer.py build/dev/bench/bench_io build/dev/bin/phm [FEMTO_DIR]

1. Numeric CSV parse: 400,000 rows x 8 columns of doubles (shortest round-trip text, as phm
   and numpy.savetxt('%r') write them), ~60 MB: numpy.loadtxt vs io::parse_csv (Table, keeps
   text columns) and io::parse_delimited (numbers only); reported in MB/s.
2. `phm gmm score` end to end, 1,000,000 rows x 4 features, a K = 3 diagonal model:
   CSV in -> CSV out and .npy in -> .npy out (the CLI child's CPU time), rows/s.
3. FEMTO snapshot folder (acc_*.csv, 2,560 rows x 6 columns each): numpy.loadtxt per file vs
   io::read_delimited per file.
"""
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np


def cpu_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def cpu_self():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def best(fn, repeats=3):
    times = []
    for _ in range(repeats):
        t0 = cpu_self()
        fn()
        times.append(cpu_self() - t0)
    return min(times)


def child_cpu(cmd, repeats=3):
    times = []
    for _ in range(repeats):
        t0 = cpu_children()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(cpu_children() - t0)
    return min(times)


def main():
    bench, phm = sys.argv[1], sys.argv[2]
    femto = sys.argv[3] if len(sys.argv) > 3 else ""
    tmp = tempfile.mkdtemp(prefix="phm_io_bench_")
    rng = np.random.default_rng(42)
    table = rng.standard_normal((400_000, 8))
    csv = os.path.join(tmp, "numeric.csv")
    names = ",".join(f"c{j}" for j in range(8))
    with open(csv, "w") as f:
        f.write(names + "\n")
        for row in table:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    npy = os.path.join(tmp, "numeric.npy")
    rec = np.zeros(len(table), dtype=[(f"c{j}", "<f8") for j in range(8)])
    for j in range(8):
        rec[f"c{j}"] = table[:, j]
    np.save(npy, rec)
    size_mb = os.path.getsize(csv) / 1e6

    env = dict(os.environ, PHM_BENCH_CSV=csv, PHM_BENCH_NPY=npy)
    if femto:
        env["PHM_FEMTO_DIR"] = femto
    out = subprocess.run([bench, "--benchmark_format=json", "--benchmark_repetitions=3",
                          "--benchmark_report_aggregates_only=false"], env=env, check=True,
                         capture_output=True, text=True).stdout
    ours = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type") == "iteration" and "error_occurred" not in b:
            name = b["name"].split("/")[0]
            t = b["cpu_time"] / 1e3  # ms -> s
            ours[name] = min(ours.get(name, t), t)

    rows = []
    t_np = best(lambda: np.loadtxt(csv, delimiter=",", skiprows=1), 2)
    for name in ("BM_parse_csv_table", "BM_parse_delimited"):
        rows.append((f"CSV parse {size_mb:.0f} MB: numpy.loadtxt vs {name[3:]}",
                     f"{size_mb / t_np:.1f} MB/s", f"{size_mb / ours[name]:.1f} MB/s", t_np / ours[name]))
    t_npy = best(lambda: np.load(npy), 3)
    rows.append(("read .npy 400k x 8 (structured): numpy.load vs read_table", f"{t_npy*1e3:.1f} ms",
                 f"{ours['BM_read_npy']*1e3:.1f} ms", t_npy / ours["BM_read_npy"]))

    # gmm score end to end.
    n = 1_000_000
    x = rng.standard_normal((n, 4))
    score_csv = os.path.join(tmp, "score.csv")
    np.savetxt(score_csv, x, delimiter=",", header="a,b,c,d", comments="", fmt="%r")
    score_npy = os.path.join(tmp, "score.npy")
    r = np.zeros(n, dtype=[(c, "<f8") for c in "abcd"])
    for j, c in enumerate("abcd"):
        r[c] = x[:, j]
    np.save(score_npy, r)
    model = os.path.join(tmp, "model.json")
    small = os.path.join(tmp, "small.csv")
    np.savetxt(small, x[:5000], delimiter=",", header="a,b,c,d", comments="", fmt="%r")
    subprocess.run([phm, "gmm", "fit", "--in", small, "--components", "3", "--covariance", "diag",
                    "--quiet", "--out", model], check=True)
    for kind, src in (("CSV -> CSV", score_csv), (".npy -> .npy", score_npy)):
        dst = os.path.join(tmp, "nll" + os.path.splitext(src)[1])
        t = child_cpu([phm, "gmm", "score", "--model", model, "--in", src, "--threads", "1", "--quiet",
                       "--out", dst], 3)
        rows.append((f"phm gmm score end to end, 1e6 x 4, {kind}", "-", f"{n / t:.3g} rows/s", float("nan")))

    if femto and "BM_read_femto_folder" in ours:
        files = sorted(f for f in os.listdir(femto) if f.startswith("acc_"))

        def load_all():
            for f in files:
                np.loadtxt(os.path.join(femto, f), delimiter=",")
        t_f = best(load_all, 1)
        rows.append((f"FEMTO folder read, {len(files)} acc files: numpy.loadtxt vs read_delimited",
                     f"{t_f:.2f} s", f"{ours['BM_read_femto_folder']:.2f} s", t_f / ours["BM_read_femto_folder"]))

    print(f"{'case':<78} {'peer':>12} {'phm':>14} {'ratio':>7}")
    for case, peer, mine, ratio in rows:
        print(f"{case:<78} {peer:>12} {mine:>14} {ratio:>7.1f}")


if __name__ == "__main__":
    main()
