#!/usr/bin/python3
"""Reference values for tests/cwt/reference_test.cpp: a clean-room NumPy implementation of
Torrence & Compo (1998), Eq. (4)-(6) and Table 1, written from the paper (no pycwt code).

W_n(s) = IFFT_k[ X_k * sqrt(2 pi s / dt) * conj(psi0_hat(s omega_k)) ]  (periodic, FFT length N)
Morlet(6):  pi^-1/4 H(w) exp(-(s w - 6)^2 / 2)
Paul(4):    2^m / sqrt(m (2m-1)!) H(w) (s w)^m exp(-s w)
DOG(2):     -(i^m / sqrt(Gamma(m + 1/2))) (s w)^m exp(-(s w)^2 / 2)
N = 127 (odd: no Nyquist bin, so no convention for it enters), dt = 0.25 s, s_j = 0.5 * 2^j,
j = 0..3. Output: tc98_reference.csv with the signal x and re_/im_<wavelet>_<j> columns.
Run: /usr/bin/python3 tests/data/cwt/make_tc98_reference.py  (numpy 1.24.2)
"""
import math
import os

import numpy as np

N, DT, S0, DJ, J = 127, 0.25, 0.5, 1.0, 3
rng = np.random.RandomState(1998)
x = rng.standard_normal(N) + np.sin(2 * np.pi * np.arange(N) * DT / 8.0)
omega = 2 * np.pi * np.fft.fftfreq(N, d=DT)
scales = S0 * 2.0 ** (np.arange(J + 1) * DJ)


def psi_hat(name, u):
    pos = (u > 0).astype(float)
    if name == "morlet":
        return np.pi ** -0.25 * pos * np.exp(-0.5 * (u - 6.0) ** 2)
    if name == "paul":
        m = 4
        return 2 ** m / math.sqrt(m * math.factorial(2 * m - 1)) * pos * np.abs(u) ** m * np.exp(-np.abs(u))
    m = 2
    return -(1j ** m) / math.sqrt(math.gamma(m + 0.5)) * u ** m * np.exp(-0.5 * u ** 2)


columns = {"x": x}
X = np.fft.fft(x)
for name in ("morlet", "paul", "dog"):
    for j, s in enumerate(scales):
        w = np.fft.ifft(X * np.sqrt(2 * np.pi * s / DT) * np.conj(psi_hat(name, s * omega)))
        columns["re_%s_%d" % (name, j)] = w.real
        columns["im_%s_%d" % (name, j)] = w.imag
names = list(columns)
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "tc98_reference.csv")
np.savetxt(out, np.column_stack([columns[k] for k in names]), delimiter=",", header=",".join(names), comments="",
           fmt="%.17g")
print("wrote", out)
