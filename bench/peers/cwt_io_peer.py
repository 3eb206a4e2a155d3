#!/usr/bin/python3
"""End-to-end peer of `phm cwt`: a file in, the CWT, a file out, side by side in one run.

usage: /usr/bin/python3 bench/peers/cwt_io_peer.py build/dev/bin/phm [samples]

The same job both ways (issue 12's goals: >= 3x the NumPy + PyWavelets script with CSV output,
>= 10x with .npy), on a signal of `samples` samples (default 200,000) at 1 kHz, Morlet w0 = 6,
8 voices per octave from 2 to 400 Hz (62 scales):
  frames:     read the column, the transform, mean of log(1 + |W|) over 100-sample windows (hop 100),
              write window_start_s + 62 columns. Peer: numpy.loadtxt / numpy.load, pywt.cwt(method='fft'),
              numpy reshape-mean, numpy.savetxt('%r') / numpy.save. phm: `phm cwt --frames` (streamed).
  scalogram:  19,000 samples, |W| for every sample (the scalogram CSV, 'time' layout), CSV only.
Times are CPU times (getrusage: this process for the peer, the finished child for phm), best of
3; the machine is shared, and CPU time is steadier than wall time under load.
"""
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import pywt

from io_peer import cpu_children, cpu_self  # the same clocks as the io peer (this folder)

FS, W0 = 1000.0, 6.0


def best(fn, clock, repeats=3):
    times = []
    for _ in range(repeats):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return min(times)


def scales_seconds(fmin, fmax, voices=8.0):
    count = int(math.floor(voices * math.log2(fmax / fmin) + 1e-9)) + 1
    return W0 / (2 * np.pi * fmin * 2.0 ** (np.arange(count) / voices))


def pywt_cwt(x, s):
    coef, _ = pywt.cwt(x, s * FS, "cmor2.0-%r" % (W0 / (2 * np.pi)), sampling_period=1.0 / FS, method="fft")
    return coef


def frames_job(src, dst, s):
    if src.endswith(".npy"):
        x = np.load(src)["x"]
    else:
        x = np.loadtxt(src, delimiter=",", skiprows=1)[:, 1]
    g = np.log1p(np.abs(pywt_cwt(x, s)))
    w = (g.shape[1] - 100) // 100 + 1
    frames = g[:, : w * 100].reshape(g.shape[0], w, 100).mean(axis=2).T
    table = np.column_stack([np.arange(w) * 100 / FS, frames])
    if dst.endswith(".npy"):
        np.save(dst, table)
    else:
        np.savetxt(dst, table, delimiter=",", fmt="%r", comments="",
                   header="window_start_s," + ",".join("f%r" % f for f in W0 / (2 * np.pi * s)))


def main():
    phm = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 200_000
    rng = np.random.default_rng(42)
    x = rng.standard_normal(n) + 3.0 * np.sin(2 * np.pi * 40.6 * np.arange(n) / FS)
    s = scales_seconds(2.0, 400.0)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        csv, npy = os.path.join(tmp, "sig.csv"), os.path.join(tmp, "sig.npy")
        np.savetxt(csv, np.column_stack([np.arange(n) / FS, x]), delimiter=",", header="t,x", comments="", fmt="%r")
        rec = np.zeros(n, dtype=[("t", "<f8"), ("x", "<f8")])
        rec["t"], rec["x"] = np.arange(n) / FS, x
        np.save(npy, rec)
        common = ["cwt", "--column", "x", "--fs", "1000", "--voices", "8", "--fmin", "2", "--fmax", "400", "--quiet"]
        for kind, src, ext in (("CSV -> CSV", csv, ".csv"), (".npy -> .npy", npy, ".npy")):
            dst = os.path.join(tmp, "peer" + ext)
            t_peer = best(lambda: frames_job(src, dst, s), cpu_self)
            cmd = [phm] + common + ["--in", src, "--frames", "--out", os.path.join(tmp, "phm" + ext)]
            t_phm = best(lambda: subprocess.run(cmd, check=True), cpu_children)
            rows.append((f"frames {n} samples x {s.size} scales, {kind}", t_peer, t_phm))
        m = 19000
        small = os.path.join(tmp, "small.csv")
        np.savetxt(small, np.column_stack([np.arange(m) / FS, x[:m]]), delimiter=",", header="t,x", comments="",
                   fmt="%r")

        def peer_scalogram():
            d = np.loadtxt(small, delimiter=",", skiprows=1)
            np.savetxt(os.path.join(tmp, "ps.csv"), np.column_stack([d[:, 0], np.abs(pywt_cwt(d[:, 1], s)).T]),
                       delimiter=",", fmt="%r")
        cmd = [phm] + common + ["--in", small, "--layout", "time", "--out", os.path.join(tmp, "s.csv")]
        rows.append((f"scalogram {m} samples x {s.size} scales, CSV -> CSV", best(peer_scalogram, cpu_self),
                     best(lambda: subprocess.run(cmd, check=True), cpu_children)))
    print(f"{'case':<52} {'peer [s]':>9} {'phm [s]':>9} {'ratio':>7}")
    for case, peer, ours in rows:
        print(f"{case:<52} {peer:>9.3f} {ours:>9.3f} {peer / ours:>7.1f}")


if __name__ == "__main__":
    main()
