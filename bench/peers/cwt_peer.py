#!/usr/bin/python3
"""Peer benchmark for phm::cwt: PyWavelets 1.1.1 cwt(method='fft') and a NumPy Torrence &
Compo (1998) implementation, on the same signals and scales as bench/cwt.cpp, in one run.

usage: /usr/bin/python3 bench/peers/cwt_peer.py build/bench/bench_cwt [build/bin/phm]

Cases (N samples x S scales, fs = 1 kHz, Morlet w0 = 6, 8 voices per octave from 2 Hz):
  4096x64   and  19000x62 (the reference scenario's kept signal, 2..400 Hz).
PyWavelets gets 'cmor2.0-0.954929...' (= the TC98 Morlet(6) up to a constant) at scales
a = s*fs in samples; the NumPy TC98 code pads with zeros to the next power of two.
'frames' = the transform followed by the mean of log(1+|W|) over 100-sample windows.
With the phm CLI path as argv[2], also times `phm cwt` end to end (CSV in -> CSV out)
against numpy.loadtxt + pywt + numpy.savetxt doing the same job.
Prints: case, peer time, phm time, ratio (peer / phm). Times are CPU times (Google Benchmark's
cpu_time; getrusage for Python and for the CLI child process), best of several repeats: the
machine is shared, and CPU time is much less disturbed by other load than wall time.
"""
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
import pywt

FS = 1000.0
W0 = 6.0


def signal(n):
    rng = np.random.default_rng(42)
    t = np.arange(n) / FS
    return rng.standard_normal(n) + 3.0 * np.sin(2 * np.pi * 40.6 * t)


def scales_seconds(fmin, fmax, voices=8.0):
    count = int(math.floor(voices * math.log2(fmax / fmin) + 1e-9)) + 1
    f = fmin * 2.0 ** (np.arange(count) / voices)
    return W0 / (2 * np.pi * f)


def cpu_seconds():
    """CPU time of this process and its finished children (user + system): on a shared,
    loaded machine CPU time is far steadier than wall time."""
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def best_of(fn, repeats=5, budget=8.0):
    best = float("inf")
    start = time.perf_counter()
    for _ in range(repeats):
        t0 = cpu_seconds()
        fn()
        best = min(best, cpu_seconds() - t0)
        if time.perf_counter() - start > budget:
            break
    return best


def pywt_cwt(x, s):
    wavelet = "cmor2.0-%r" % (W0 / (2 * np.pi))
    coef, _ = pywt.cwt(x, s * FS, wavelet, sampling_period=1.0 / FS, method="fft")
    return coef


def tc98_cwt(x, s):
    """Torrence & Compo 1998 Eq. (4)-(6), Morlet(6), zero padding to 2^ceil(log2 N)."""
    n = x.size
    m = 1 << int(math.ceil(math.log2(n)))
    xf = np.fft.fft(x, m)
    k = np.arange(m)
    omega = 2 * np.pi * FS * np.where(k <= m // 2, k, k - m) / m
    out = np.empty((s.size, n), dtype=complex)
    for j, sj in enumerate(s):
        psi = np.pi ** -0.25 * np.exp(-0.5 * (sj * omega - W0) ** 2) * (omega > 0)
        psi *= np.sqrt(2 * np.pi * sj * FS)
        out[j] = np.fft.ifft(xf * psi)[:n]
    return out


def pool(coef, window=100):
    g = np.log1p(np.abs(coef))
    n_windows = (g.shape[1] - window) // window + 1
    return g[:, : n_windows * window].reshape(g.shape[0], n_windows, window).mean(axis=2)


def run_bench(binary):
    out = subprocess.run([binary, "--benchmark_format=json", "--benchmark_min_time=0.3"],
                         check=True, capture_output=True, text=True).stdout
    return {b["name"]: b["cpu_time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
            for b in json.loads(out)["benchmarks"]}


def cli_case(phm_cli):
    n = 19000
    x = signal(n)
    s = scales_seconds(2.0, 400.0)
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "sim.csv")
        np.savetxt(src, np.column_stack([np.arange(n) / FS, x]), delimiter=",", header="time,alpha",
                   comments="", fmt="%.17g")

        def peer():
            data = np.loadtxt(src, delimiter=",", skiprows=1)
            mag = np.abs(pywt_cwt(data[:, 1], s)).T
            table = np.column_stack([data[:, 0], mag])
            np.savetxt(os.path.join(tmp, "peer.csv"), table, delimiter=",", fmt="%.17g")

        def ours():
            subprocess.run([phm_cli, "cwt", "--in", src, "--column", "alpha", "--fs", "1000", "--wavelet",
                            "morlet", "--norm", "l1", "--voices", "8", "--fmin", "2", "--fmax", "400", "--out",
                            os.path.join(tmp, "phm.csv"), "--quiet"], check=True)
        return best_of(peer, 3), best_of(ours, 3)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    phm = run_bench(sys.argv[1])
    rows = []
    for n, fmax, tag in [(4096, 2.0 * 2 ** (63 / 8), "4096x64"), (19000, 400.0, "19000x62")]:
        x = signal(n)
        s = scales_seconds(2.0, fmax)
        assert s.size == int(tag.split("x")[1])
        t_pywt = best_of(lambda: pywt_cwt(x, s))
        t_tc98 = best_of(lambda: tc98_cwt(x, s))
        t_pool = best_of(lambda: pool(pywt_cwt(x, s)))
        rows += [
            ("pywt fft vs phm transform " + tag, t_pywt, phm["transform/" + tag]),
            ("pywt fft vs phm transform f32 " + tag, t_pywt, phm["transform_f32/" + tag]),
            ("numpy TC98 vs phm transform " + tag, t_tc98, phm["transform/" + tag]),
            ("FFTW floor vs phm transform " + tag, phm["floor/" + tag], phm["transform/" + tag]),
            ("FFTW floor vs phm transform_into " + tag, phm["floor/" + tag], phm["transform_into/" + tag]),
            ("pywt+pool vs phm frames full " + tag, t_pool, phm["frames_full/" + tag]),
            ("pywt+pool vs phm frames multirate " + tag, t_pool, phm["frames_multirate/" + tag]),
        ]
    if len(sys.argv) > 2:
        peer, ours = cli_case(sys.argv[2])
        rows.append(("numpy+pywt CSV job vs phm cwt CLI 19000x62", peer, ours))
    print("%-46s %12s %12s %8s" % ("case", "peer [ms]", "phm [ms]", "ratio"))
    for name, peer, ours in rows:
        print("%-46s %12.3f %12.3f %8.2f" % (name, 1e3 * peer, 1e3 * ours, peer / ours))
    print("(FFTW floor row: 'peer' is the floor; ratio < 1 means phm is slower than the floor by 1/ratio)")


if __name__ == "__main__":
    main()
