#!/usr/bin/python3
"""A small CWRU-style MAT-file (cwru_small.mat) and its features computed with scipy.io.loadmat +
NumPy/SciPy only (cwru_reference.json), for tests/features/cwru_test.cpp and tests/cli/features_io.cmake.

CWRU files hold `X105_DE_time` and `X105_FE_time` (N x 1 doubles, 12 kHz) and a scalar `X105RPM`.
Run from this folder:  /usr/bin/python3 make_cwru.py
"""
import json

import numpy as np
import scipy.io
import scipy.signal

FS = 12000.0
L = 1024
SHAFT = 1797.0 / 60.0
GEOM = dict(balls=9, ball_diameter=7.94, pitch_diameter=39.04, contact_angle_deg=0.0)
NAMES = ["mean", "rms", "std", "var", "peak_to_peak", "max", "min", "crest_factor", "skewness", "kurtosis",
         "shape_factor", "impulse_factor", "clearance_factor", "spectral_centroid", "spectral_spread",
         "spectral_kurtosis", "envelope_rms", "envelope_peak_frequency", "ftf_energy", "bpfo_energy",
         "bpfi_energy", "bsf_energy"]


def bearing():
    r = GEOM["ball_diameter"] / GEOM["pitch_diameter"]
    n = GEOM["balls"]
    return [SHAFT / 2 * (1 - r), n * SHAFT / 2 * (1 - r), n * SHAFT / 2 * (1 + r),
            GEOM["pitch_diameter"] / (2 * GEOM["ball_diameter"]) * SHAFT * (1 - r * r)]


def power(x):
    n = len(x)
    c = np.full(n // 2 + 1, 2.0)
    c[0] = 1.0
    if n % 2 == 0:
        c[-1] = 1.0
    return c * np.abs(np.fft.rfft(x)) ** 2 / n ** 2


def features(w):
    mu = w.mean()
    d = w - mu
    var = np.mean(d ** 2)
    rms = np.sqrt(np.mean(w ** 2))
    peak = np.abs(w).max()
    am = np.abs(w).mean()
    out = [mu, rms, np.sqrt(var), var, w.max() - w.min(), w.max(), w.min(), peak / rms,
           np.mean(d ** 3) / var ** 1.5, np.mean(d ** 4) / var ** 2, rms / am, peak / am,
           peak / np.mean(np.sqrt(np.abs(w))) ** 2]
    f = np.arange(L // 2 + 1) * FS / L
    p = power(d)
    c = (f * p).sum() / p.sum()
    s = np.sqrt(((f - c) ** 2 * p).sum() / p.sum())
    out += [c, s, ((f - c) ** 4 * p).sum() / p.sum() / s ** 4]
    env = np.abs(scipy.signal.hilbert(d))
    ep = power(env - env.mean())
    out += [np.sqrt(np.mean(env ** 2)), f[1 + np.argmax(ep[1:])]]
    for fc in bearing():
        m = np.zeros(len(f), bool)
        for h in (1, 2, 3):
            m |= np.abs(f - h * fc) <= FS / L
        out.append(ep[m].sum())
    return out


def main():
    rng = np.random.default_rng(105)
    n = 4 * L + 300  # the 300-sample tail is dropped
    t = np.arange(n) / FS
    bpfi = bearing()[2]
    de = (1 + 0.9 * np.cos(2 * np.pi * bpfi * t)) * np.sin(2 * np.pi * 2800 * t) + 0.2 * rng.standard_normal(n)
    fe = 0.5 * np.sin(2 * np.pi * SHAFT * t) + 0.05 * rng.standard_normal(n)
    scipy.io.savemat("cwru_small.mat", {"X105_DE_time": de[:, None], "X105_FE_time": fe[:, None],
                                        "X105RPM": np.array([[1797.0]])})
    back = scipy.io.loadmat("cwru_small.mat")["X105_DE_time"][:, 0]
    rows = [features(back[k * L:(k + 1) * L]) for k in range(4)]
    with open("cwru_reference.json", "w") as fh:
        json.dump(dict(fs=FS, window=L, shaft_hz=SHAFT, geometry=GEOM, names=NAMES, features=rows), fh)


if __name__ == "__main__":
    main()
