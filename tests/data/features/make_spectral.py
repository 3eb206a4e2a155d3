#!/usr/bin/python3
"""Reference values for tests/features/spectral_test.cpp, written to spectral_reference.json.

Independent of phm: numpy.fft.rfft for power spectra, scipy.signal.hilbert for the analytic
signal, the textbook bearing formulas for the fault frequencies. Run from this folder:
    /usr/bin/python3 make_spectral.py
"""
import json

import numpy as np
import scipy.signal

FS = 12000.0
L = 256
EDGES = [0.0, 500.0, 1500.0, 3000.0, 6000.0]
# SKF 6205-2RS JEM (CWRU drive end): 9 balls, d = 7.94 mm, D = 39.04 mm, contact angle 0.
GEOM = dict(balls=9, ball_diameter=7.94, pitch_diameter=39.04, contact_angle_deg=0.0)
SHAFT = 29.95  # Hz (1797 rpm)
HARMONICS = 3


def bearing(shaft):
    r = GEOM["ball_diameter"] / GEOM["pitch_diameter"] * np.cos(np.radians(GEOM["contact_angle_deg"]))
    n = GEOM["balls"]
    return dict(ftf=shaft / 2 * (1 - r), bpfo=n * shaft / 2 * (1 - r), bpfi=n * shaft / 2 * (1 + r),
                bsf=GEOM["pitch_diameter"] / (2 * GEOM["ball_diameter"]) * shaft * (1 - r * r))


def power(x):
    """One-sided power spectrum of x (already mean-free), sum = variance."""
    n = len(x)
    X = np.fft.rfft(x)
    c = np.full(len(X), 2.0)
    c[0] = 1.0
    if n % 2 == 0:
        c[-1] = 1.0
    return c * np.abs(X) ** 2 / n ** 2


def features(w):
    n = len(w)
    f = np.arange(n // 2 + 1) * FS / n
    p = power(w - w.mean())
    s = p.sum()
    c = (f * p).sum() / s
    spread = np.sqrt(((f - c) ** 2 * p).sum() / s)
    kurt = ((f - c) ** 4 * p).sum() / s / spread ** 4
    bands = []
    for j in range(len(EDGES) - 1):
        lo, hi = EDGES[j], EDGES[j + 1]
        m = (f >= lo) & ((f < hi) | ((j == len(EDGES) - 2) & (f == hi)))
        bands.append(p[m].sum())
    env = np.abs(scipy.signal.hilbert(w - w.mean()))
    ep = power(env - env.mean())
    peak = f[1 + np.argmax(ep[1:])]
    half = FS / n
    energies = []
    for name in ("ftf", "bpfo", "bpfi", "bsf"):
        fc = bearing(SHAFT)[name]
        m = np.zeros(len(f), bool)
        for h in range(1, HARMONICS + 1):
            m |= np.abs(f - h * fc) <= half
        energies.append(ep[m].sum())
    return [c, spread, kurt] + bands + [np.sqrt(np.mean(env ** 2)), peak] + energies


def main():
    rng = np.random.default_rng(20261216)
    n = 3 * L + 100
    t = np.arange(n) / FS
    bpfo = bearing(SHAFT)["bpfo"]
    # An outer-race-like signal: a 3 kHz resonance amplitude-modulated at BPFO, a shaft tone, noise.
    x = (1 + 0.8 * np.cos(2 * np.pi * bpfo * t)) * np.sin(2 * np.pi * 3000 * t) \
        + 0.3 * np.sin(2 * np.pi * SHAFT * t) + 0.1 * rng.standard_normal(n) + 0.25
    w0 = x[:L]
    z_even = scipy.signal.hilbert(w0)
    z_odd = scipy.signal.hilbert(x[:L - 1])
    env0 = np.abs(scipy.signal.hilbert(w0 - w0.mean()))
    rows = [features(x[k * L:(k + 1) * L]) for k in range(3)] + [features(x[3 * L:])]
    out = dict(fs=FS, length=L, edges=EDGES, geometry=GEOM, shaft_hz=SHAFT, harmonics=HARMONICS,
               signal=x.tolist(), bearing=bearing(SHAFT),
               hilbert_even_re=z_even.real.tolist(), hilbert_even_im=z_even.imag.tolist(),
               hilbert_odd_re=z_odd.real.tolist(), hilbert_odd_im=z_odd.imag.tolist(),
               power0=power(w0 - w0.mean()).tolist(), envelope_power0=power(env0 - env0.mean()).tolist(),
               names=["spectral_centroid", "spectral_spread", "spectral_kurtosis"]
               + ["band_power_0_500_hz", "band_power_500_1500_hz", "band_power_1500_3000_hz",
                  "band_power_3000_6000_hz"]
               + ["envelope_rms", "envelope_peak_frequency", "ftf_energy", "bpfo_energy", "bpfi_energy",
                  "bsf_energy"],
               features_keep=rows)
    with open("spectral_reference.json", "w") as fh:
        json.dump(out, fh)


if __name__ == "__main__":
    main()
