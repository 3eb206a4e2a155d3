#!/usr/bin/python3
"""Reference values for the phm::features tests (run with /usr/bin/python3; numpy 1.24,
scipy 1.10, scikit-learn 1.2.1 on the development machine).

Writes reference.json next to this script:
  chi2      scipy.stats.chi2.ppf / cdf and scipy.special.gammainc / gammaincc values
  pca       an input matrix X and sklearn.decomposition.PCA(svd_solver="full") results,
            with both of sklearn's sign conventions (svd_flip u-based and v-based)
  mahal     sklearn.covariance.EmpiricalCovariance().fit(X).mahalanobis(X) (squared, 1/N)
  features  a random signal and numpy/scipy features of its windows (length 50, hop 50)
"""
import json
import os

import numpy as np
import scipy
import scipy.special
import scipy.stats
import sklearn
from sklearn.covariance import EmpiricalCovariance
from sklearn.decomposition import PCA
from sklearn.utils.extmath import svd_flip

rng = np.random.default_rng(20261212)
out = {"generator": "tests/data/features/make_reference.py",
       "versions": {"numpy": np.__version__, "scipy": scipy.__version__, "sklearn": sklearn.__version__}}

# --- chi-square ------------------------------------------------------------------------
dofs = [1, 2, 3, 5, 8, 13, 30, 100]
ps = [1e-6, 0.01, 0.05, 0.5, 0.9, 0.95, 0.99, 0.9973, 0.999999]
out["chi2"] = {
    "quantile": [[d, p, float(scipy.stats.chi2.ppf(p, d))] for d in dofs for p in ps],
    "cdf": [[d, x, float(scipy.stats.chi2.cdf(x, d))] for d in dofs for x in [0.01, 0.5, 1.0, 4.0, 15.5, 60.0, 150.0]],
    "gammainc": [[a, x, float(scipy.special.gammainc(a, x)), float(scipy.special.gammaincc(a, x))]
                 for a in [0.5, 1.0, 2.5, 4.0, 10.0, 50.0] for x in [0.001, 0.3, 1.0, 3.0, 9.5, 40.0, 80.0]],
}

# Beta / F distributions and the finite-sample (Hotelling) Mahalanobis thresholds, for D² computed
# with the unbiased covariance S (Tracy, Young & Mason 1992).
out["beta"] = {
    "betainc": [[a, b, x, float(scipy.special.betainc(a, b, x))]
                for a in [0.5, 1.0, 4.0, 20.0] for b in [0.5, 3.0, 21.0, 496.0] for x in [1e-4, 0.05, 0.3, 0.7, 0.999]],
    "beta_ppf": [[a, b, p, float(scipy.stats.beta.ppf(p, a, b))]
                 for a in [0.5, 4.0, 20.0] for b in [0.5, 3.0, 20.5, 495.5] for p in [1e-6, 0.05, 0.5, 0.95, 0.999999]],
    "f_ppf": [[d1, d2, p, float(scipy.stats.f.ppf(p, d1, d2))]
              for d1 in [1, 3, 8] for d2 in [2, 5, 42, 992] for p in [0.01, 0.5, 0.95, 0.99]],
}
hot = []
for n, d in [(50, 8), (200, 8), (1000, 8), (30, 3)]:
    for level in [0.95, 0.99]:
        new = d * (n + 1) * (n - 1) / (n * (n - d)) * scipy.stats.f.ppf(level, d, n - d)
        fitted = (n - 1) ** 2 / n * scipy.stats.beta.ppf(level, d / 2, (n - d - 1) / 2)
        hot.append([n, d, level, float(new), float(fitted)])
out["hotelling"] = hot

# --- PCA ---------------------------------------------------------------------------------
n, d = 60, 5
A = rng.normal(size=(d, d))
X = rng.normal(size=(n, d)) @ A + np.array([1.0, -2.0, 3.0, 0.5, 10.0])
pca = PCA(svd_solver="full").fit(X)
Xc = X - X.mean(axis=0)
U, S, Vt = np.linalg.svd(Xc, full_matrices=False)
_, Vt_v = svd_flip(U.copy(), Vt.copy(), u_based_decision=False)
out["pca"] = {
    "X": X.tolist(),
    "mean": pca.mean_.tolist(),
    "components_u_based": pca.components_.tolist(),     # sklearn 1.2.1 default (u-based svd_flip)
    "components_v_based": Vt_v.tolist(),                # svd_flip(u_based_decision=False), sklearn >= 1.5
    "explained_variance": pca.explained_variance_.tolist(),
    "explained_variance_ratio": pca.explained_variance_ratio_.tolist(),
    "singular_values": pca.singular_values_.tolist(),
    "scores_u_based_first5": pca.transform(X[:5]).tolist(),
}

# --- Mahalanobis -------------------------------------------------------------------------
ec = EmpiricalCovariance().fit(X)
out["mahal"] = {"covariance": ec.covariance_.tolist(), "d2": ec.mahalanobis(X).tolist()}

# --- features ----------------------------------------------------------------------------
L = 50
sig = 3.0 + rng.standard_gamma(2.0, size=10 * L) * np.sign(rng.normal(size=10 * L))
W = sig.reshape(-1, L)
mean = W.mean(axis=1)
rms = np.sqrt((W ** 2).mean(axis=1))
std = W.std(axis=1)
peak = np.abs(W).max(axis=1)
abs_mean = np.abs(W).mean(axis=1)
feats = np.column_stack([
    mean, rms, std, W.var(axis=1), np.ptp(W, axis=1), W.max(axis=1), W.min(axis=1), peak / rms,
    scipy.stats.skew(W, axis=1), scipy.stats.kurtosis(W, axis=1, fisher=False),
    rms / abs_mean, peak / abs_mean, peak / np.sqrt(np.abs(W)).mean(axis=1) ** 2,
])
# One-sided power spectrum of the mean-removed windows (numpy rfft), fs = 1 kHz, default bands.
fs, edges = 1000.0, [0.0, 25.0, 50.0, 100.0, 200.0, 500.0]
spec = np.abs(np.fft.rfft(W - mean[:, None], axis=1)) ** 2
c = np.full(spec.shape[1], 2.0)
c[0] = 1.0
if L % 2 == 0:
    c[-1] = 1.0
P = spec * c / L**2
f = np.arange(spec.shape[1]) * fs / L
bands = [P[:, (f >= lo) & ((f < hi) | ((hi == edges[-1]) & (f == hi)))].sum(axis=1) for lo, hi in zip(edges[:-1], edges[1:])]
spectral = np.column_stack([(P * f).sum(axis=1) / P.sum(axis=1)] + bands)
out["features"] = {"length": L, "signal": sig.tolist(), "values": feats.tolist(), "spectral": spectral.tolist(),
                   "names": ["mean", "rms", "std", "var", "peak_to_peak", "max", "min", "crest_factor",
                             "skewness", "kurtosis", "shape_factor", "impulse_factor", "clearance_factor"]}

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference.json")
with open(path, "w") as f:
    json.dump(out, f, indent=1)
print("wrote", path)
