#!/usr/bin/python3
"""Reference values for tests/health (numpy, scipy, scikit-learn of Debian's system Python).

Run:  /usr/bin/python3 tests/data/health/make_reference.py   -> reference.json next to this file.
  "X", "Xtest":       healthy training rows and test rows (d = 3)
  "mahalanobis":      EmpiricalCovariance().fit(Z).mahalanobis(Ztest) on standardised data
                      (StandardScaler fitted on X), plus chi2.ppf(0.95, 3)
  "sequences":        4 HI trajectories of length 12 and their monotonicity (sign method),
                      trendability (min |Pearson|) and prognosability (ddof = 1), in numpy
  "auc":              roc_auc_score of two samples with ties
  "reference":        HI_H = median, sigma_H = np.std (ddof 0), HI_F = HI_H + 7 sigma_H and
                      Normalized-RUL (Eq. 5) of test values
"""
import json
import os

import numpy as np
from scipy.stats import chi2
from sklearn.covariance import EmpiricalCovariance
from sklearn.metrics import roc_auc_score
from sklearn.preprocessing import StandardScaler

here = os.path.dirname(os.path.abspath(__file__))
rng = np.random.default_rng(7)
X = rng.standard_normal((120, 3)) @ np.array([[2.0, 0.5, 0.0], [0.0, 1.0, 0.3], [0.0, 0.0, 0.2]]) + [5.0, -1.0, 100.0]
Xtest = rng.standard_normal((15, 3)) * 3.0 + [5.0, -1.0, 100.0]
sc = StandardScaler().fit(X)
emp = EmpiricalCovariance().fit(sc.transform(X))
d2 = emp.mahalanobis(sc.transform(Xtest))

t = np.arange(12.0)
seqs = [t ** 1.2 + rng.standard_normal(12) * s for s in (0.5, 1.0, 2.0, 3.0)]


def mon(xs):
    return float(np.mean([abs(np.sum(np.sign(np.diff(x)))) / (len(x) - 1) for x in xs]))


def tr(xs):
    return float(min(abs(np.corrcoef(a, b)[0, 1]) for i, a in enumerate(xs) for b in xs[i + 1:]))


def pr(xs):
    last = np.array([x[-1] for x in xs])
    rngs = np.array([abs(x[0] - x[-1]) for x in xs])
    return float(np.exp(-np.std(last, ddof=1) / np.mean(rngs)))


neg = np.round(rng.standard_normal(40), 1)
pos = np.round(rng.standard_normal(30) + 0.8, 1)
auc = roc_auc_score(np.r_[np.zeros(40), np.ones(30)], np.r_[neg, pos])

hi_h_values = rng.gamma(3.0, 1.0, 101)
hi_h = float(np.median(hi_h_values))
sig = float(np.std(hi_h_values))
hi_f = hi_h + 7 * sig
test_hi = np.array([hi_h - 1.0, hi_h, hi_h + sig, hi_h + 3.5 * sig, hi_f, hi_f + 10.0])
nrul = np.clip(1 - (test_hi - hi_h) / (hi_f - hi_h), 0, 1)

out = {
    "X": X.tolist(), "Xtest": Xtest.tolist(), "mahalanobis": d2.tolist(), "chi2_95_d3": float(chi2.ppf(0.95, 3)),
    "sequences": [s.tolist() for s in seqs], "monotonicity": mon(seqs), "trendability": tr(seqs),
    "prognosability": pr(seqs),
    "auc_negatives": neg.tolist(), "auc_positives": pos.tolist(), "auc": float(auc),
    "healthy_hi": hi_h_values.tolist(), "hi_h": hi_h, "sigma_h": sig, "hi_f": hi_f,
    "test_hi": test_hi.tolist(), "normalized_rul": nrul.tolist(),
}
with open(os.path.join(here, "reference.json"), "w") as f:
    json.dump(out, f)
print("wrote reference.json")
