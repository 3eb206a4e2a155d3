#!/usr/bin/python3
"""Fixture for tests/prognostics/weibull_test.cpp: Weibull lifetimes and SciPy's maximum-likelihood fit.

Writes weibull_fit.json: {"lifetimes": [...], "shape": c, "scale": s, "scipy": version} where
(c, 0, s) = scipy.stats.weibull_min.fit(lifetimes, floc=0). SciPy's numerical optimum is polished
here with brentq on the profile-likelihood equation (the same stationarity condition SciPy solves
for a fixed location), so the reference is exact to ~1e-12 and the C++ tolerance can be 1e-9.
Run: /usr/bin/python3 tests/data/prognostics/make_weibull.py
"""
import json
import os

import numpy as np
import scipy
from scipy import optimize, stats

rng = np.random.default_rng(20120)
lifetimes = stats.weibull_min.rvs(2.3, scale=15000.0, size=17, random_state=rng)
lifetimes = np.round(lifetimes, 3)
c, loc, scale = stats.weibull_min.fit(lifetimes, floc=0)
logt = np.log(lifetimes)


def profile(k):
    w = lifetimes ** k
    return np.sum(w * logt) / np.sum(w) - 1.0 / k - np.mean(logt)


k = optimize.brentq(profile, 0.5 * c, 2.0 * c, xtol=1e-15, rtol=1e-15)
lam = np.mean(lifetimes ** k) ** (1.0 / k)
assert abs(k - c) / c < 1e-4 and abs(lam - scale) / scale < 1e-4, (k, c, lam, scale)
out = {
    "lifetimes": lifetimes.tolist(),
    "scipy_fit_shape": float(c),
    "scipy_fit_scale": float(scale),
    "shape": float(k),
    "scale": float(lam),
    "scipy": scipy.__version__,
}
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "weibull_fit.json"), "w") as f:
    json.dump(out, f, indent=1)
    f.write("\n")
print(out)
