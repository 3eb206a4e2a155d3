#!/usr/bin/python3
"""Reference values for tests/cwt/production_path_reference_test.cpp: the production CWT path
(L1 normalisation, reflect padding, analytic Morse and Morlet wavelets, an even FFT length with
its Nyquist bin) written from docs/cwt.md alone -- no phm code -- and evaluated by explicit
O(M^2) DFT sums (matrix products), not by an FFT library:

  p   = ceil(4 * coi_factor * s_max * fs) samples of numpy 'reflect' padding on the left
        (coi_factor: Morlet sqrt(2); Morse sqrt(2) * sqrt(beta*gamma) / u_p)
  M   = smallest m * 2^k >= N + 2p with m in {8, 9, 10, 12, 14, 15}; the reflection on the
        right fills the frame (M - N - p samples)
  X_k = sum_m x_ext[m] exp(-2 pi i k m / M)
  W(s, n) = (1/M) sum_k X_k psi_hat(s omega_k) exp(2 pi i k (n + p) / M),  omega_k = 2 pi k fs / M
  psi_hat, L1 form (max = 2), zero for omega <= 0, half weight at the Nyquist bin:
    Morlet(6):     2 exp(-(u - 6)^2 / 2)
    Morse(3, 20):  2 (u / u_p)^beta exp(-(u^gamma - u_p^gamma)),  u_p = (beta / gamma)^(1 / gamma)
  scales from frequencies: s = u_p / (2 pi f)
N = 256 samples at fs = 1000 Hz: white noise plus a 120 Hz tone of amplitude 2 and a 40 Hz tone.
Output: l1_reflect_reference.csv, columns x and re_/im_<wavelet>_<j> for f_j = 40, 120, 350 Hz.
Run: /usr/bin/python3 tests/data/cwt/make_l1_reflect_reference.py  (numpy 1.24)
"""
import math
import os

import numpy as np

N, FS = 256, 1000.0
FREQS = [40.0, 120.0, 350.0]
rng = np.random.RandomState(2024)
t = np.arange(N) / FS
x = rng.standard_normal(N) + 2.0 * np.cos(2 * np.pi * 120.0 * t + 0.3) + np.sin(2 * np.pi * 40.0 * t)

GAMMA, BETA = 3.0, 20.0
WAVELETS = {
    "morlet": {"u_p": 6.0, "coi": math.sqrt(2.0),
               "psi": lambda u: 2.0 * np.exp(-0.5 * (u - 6.0) ** 2)},
}
UP_MORSE = (BETA / GAMMA) ** (1.0 / GAMMA)
WAVELETS["morse"] = {"u_p": UP_MORSE, "coi": math.sqrt(2.0) * math.sqrt(BETA * GAMMA) / UP_MORSE,
                     "psi": lambda u: 2.0 * np.exp(BETA * np.log(np.maximum(u, 1e-300) / UP_MORSE)
                                                   - (np.maximum(u, 0.0) ** GAMMA - UP_MORSE ** GAMMA))}


def efficient_length(n):
    best = None
    for m in (8, 9, 10, 12, 14, 15):
        k = 0
        while m * 2 ** k < n:
            k += 1
        if best is None or m * 2 ** k < best:
            best = m * 2 ** k
    return best


def transform(name):
    w = WAVELETS[name]
    scales = [w["u_p"] / (2 * math.pi * f) for f in FREQS]
    p = math.ceil(4.0 * w["coi"] * max(scales) * FS)
    M = efficient_length(N + 2 * p)
    # p samples of reflection on the left; on the right the reflection continues to the end of
    # the FFT frame (M - N - p samples). docs/cwt.md does not say how the frame beyond N + 2p is
    # filled; zeros there differ from phm by up to 2e-4 at the 350 Hz Morlet scale.
    xe = np.pad(x, (p, M - N - p), mode="reflect")
    k = np.arange(M)
    m = np.arange(M)
    X = np.exp(-2j * np.pi * np.outer(k, m) / M) @ xe
    kk = np.where(k <= M // 2, k, k - M)           # signed bin index
    omega = 2 * np.pi * kk * FS / M
    out = []
    for s in scales:
        u = s * omega
        psi = np.where(u > 0, w["psi"](u), 0.0)
        if M % 2 == 0:
            psi[M // 2] = 0.5 * w["psi"](np.array([s * 2 * np.pi * (M // 2) * FS / M]))[0]  # (psi(+pi) + psi(-pi)) / 2
        n = np.arange(N)
        E = np.exp(2j * np.pi * np.outer(n + p, k) / M)
        out.append(E @ (X * psi) / M)
    return p, M, out


def main():
    cols = {"x": x}
    for name in ("morlet", "morse"):
        p, M, out = transform(name)
        print(name, "p =", p, "M =", M)
        for j, wj in enumerate(out):
            cols["re_%s_%d" % (name, j)] = wj.real
            cols["im_%s_%d" % (name, j)] = wj.imag
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "l1_reflect_reference.csv")
    names = list(cols)
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for i in range(N):
            f.write(",".join(repr(float(cols[c][i])) for c in names) + "\n")


if __name__ == "__main__":
    main()
