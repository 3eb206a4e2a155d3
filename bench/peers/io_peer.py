#!/usr/bin/python3
"""Peer benchmark for phm::io, side by side in one run (CPU times, best of repeats).

usage: /usr/bin/python3 bench/peers/io_peer.py build/dev/bench/bench_io build/dev/bin/phm [FEMTO_DIR]

1. Numeric CSV parse: 400,000 rows x 8 columns of doubles (shortest round-trip text, as phm
   and numpy.savetxt('%r') write them), ~60 MB: numpy.loadtxt vs io::parse_csv (Table, keeps
   text columns) and io::parse_delimited (numbers only); reported in MB/s.
2. `phm gmm score` end to end, 1,000,000 rows x 4 features (PHM_IO_PEER_SCORE_ROWS), a K = 3 diagonal model:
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


def femto_features(folder):
    """The peer of BM_femto_read_and_features: numpy.loadtxt per snapshot, then the same 22
    features per 2,560-sample snapshot and channel, vectorised over snapshots (numpy.fft.rfft,
    scipy.signal.hilbert)."""
    import scipy.signal
    files = sorted(f for f in os.listdir(folder) if f.startswith("acc_"))
    snaps = np.stack([np.loadtxt(os.path.join(folder, f), delimiter=",")[:, 4:6] for f in files])
    fs, n = 25600.0, snaps.shape[1]
    f = np.arange(n // 2 + 1) * fs / n
    c = np.full(len(f), 2.0)
    c[0] = c[-1] = 1.0
    r = 3.5 / 25.6
    centres = [15 * (1 - r), 13 * 15 * (1 - r), 13 * 15 * (1 + r), 25.6 / 7.0 * 30 * (1 - r * r)]
    masks = [np.any([np.abs(f - h * fc) <= fs / n for h in (1, 2, 3)], axis=0) for fc in centres]
    out = []
    for ch in range(2):
        w = snaps[:, :, ch]
        mu = w.mean(1, keepdims=True)
        d = w - mu
        var = (d ** 2).mean(1)
        rms = np.sqrt((w ** 2).mean(1))
        peak = np.abs(w).max(1)
        am = np.abs(w).mean(1)
        p = c * np.abs(np.fft.rfft(d, axis=1)) ** 2 / n ** 2
        tot = p.sum(1)
        cen = (f * p).sum(1) / tot
        dev = f[None, :] - cen[:, None]
        spread = np.sqrt((dev ** 2 * p).sum(1) / tot)
        env = np.abs(scipy.signal.hilbert(d, axis=1))
        ep = c * np.abs(np.fft.rfft(env - env.mean(1, keepdims=True), axis=1)) ** 2 / n ** 2
        cols = [mu[:, 0], rms, np.sqrt(var), var, w.max(1) - w.min(1), w.max(1), w.min(1), peak / rms,
                (d ** 3).mean(1) / var ** 1.5, (d ** 4).mean(1) / var ** 2, rms / am, peak / am,
                peak / np.sqrt(np.abs(w)).mean(1) ** 2, cen, spread,
                (dev ** 4 * p).sum(1) / tot / spread ** 4, np.sqrt((env ** 2).mean(1)),
                f[1 + np.argmax(ep[:, 1:], axis=1)]] + [ep[:, m].sum(1) for m in masks]
        out.append(np.column_stack(cols))
    return np.hstack(out)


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

    # gmm score end to end (PHM_IO_PEER_SCORE_ROWS=10000000 for the steady rate past the fixed costs).
    n = int(os.environ.get("PHM_IO_PEER_SCORE_ROWS", "1000000"))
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
        rows.append((f"phm gmm score end to end, {n:.0e} x 4, {kind}", "-", f"{n / t:.3g} rows/s", float("nan")))

    if femto and "BM_read_femto_folder" in ours:
        files = sorted(f for f in os.listdir(femto) if f.startswith("acc_"))

        def load_all():
            for f in files:
                np.loadtxt(os.path.join(femto, f), delimiter=",")
        t_f = best(load_all, 1)
        rows.append((f"FEMTO folder read, {len(files)} acc files: numpy.loadtxt vs read_delimited",
                     f"{t_f:.2f} s", f"{ours['BM_read_femto_folder']:.2f} s", t_f / ours["BM_read_femto_folder"]))

    if femto and "BM_femto_read_and_features" in ours:
        t_p = best(lambda: femto_features(femto), 1)
        rows.append(("FEMTO Bearing1_1 read + 22 features x 2 channels (spectral, envelope, bearing)",
                     f"{t_p:.2f} s", f"{ours['BM_femto_read_and_features']:.2f} s",
                     t_p / ours["BM_femto_read_and_features"]))

    print(f"{'case':<78} {'peer':>12} {'phm':>14} {'ratio':>7}")
    for case, peer, mine, ratio in rows:
        print(f"{case:<78} {peer:>12} {mine:>14} {ratio:>7.1f}")


if __name__ == "__main__":
    main()
