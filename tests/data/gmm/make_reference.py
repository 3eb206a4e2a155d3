#!/usr/bin/python3
"""Reference values for tests/gmm from scikit-learn's GaussianMixture (Debian python3-sklearn 1.2.1).

Run with the system Python:  /usr/bin/python3 tests/data/gmm/make_reference.py
Writes, next to this script:
  data.csv        200 x 3 samples from three overlapping Gaussians (columns x0,x1,x2)
  reference.json  for every covariance type:
    "iterates": the same user start (weights, means, precisions = inv(covariances)) given to
                scikit-learn with tol=0 and max_iter = 1 and 5 -> weights_, means_, covariances_,
                lower_bound_ (the C++ test feeds the same start and compares);
    "fitted":   a model fitted by scikit-learn (kmeans init, random_state=0) in phm's JSON layout
                (covariance_type, weights_, means_, covariances_) with its score_samples,
                predict_proba, bic and aic on data.csv.
"""
import json
import os

import numpy as np
import sklearn
from sklearn.mixture import GaussianMixture

here = os.path.dirname(os.path.abspath(__file__))
rng = np.random.default_rng(20261212)
centres = np.array([[0.0, 0.0, 0.0], [2.5, 1.0, -1.0], [-1.5, 2.5, 1.0]])
A = [np.array([[1.0, 0.3, 0.0], [0.0, 0.7, 0.2], [0.0, 0.0, 0.5]]),
     np.array([[0.6, 0.0, 0.0], [0.4, 0.9, 0.0], [0.1, 0.0, 0.8]]),
     np.array([[0.8, -0.2, 0.1], [0.0, 0.5, 0.0], [0.0, 0.3, 1.1]])]
X = np.vstack([rng.standard_normal((n, 3)) @ A[k] + centres[k] for k, n in enumerate([90, 70, 40])])
np.savetxt(os.path.join(here, "data.csv"), X, delimiter=",", header="x0,x1,x2", comments="", fmt="%.17g")

K, d = 3, 3
w0 = np.array([0.3, 0.3, 0.4])
m0 = np.array([[0.5, 0.2, 0.1], [2.0, 0.5, -0.5], [-1.0, 2.0, 0.5]])
full0 = np.array([np.eye(d) * s + 0.1 for s in (1.0, 1.5, 2.0)])


def start(cov_type):
    if cov_type == "full":
        return full0
    if cov_type == "tied":
        return full0[1]
    if cov_type == "diag":
        return np.array([np.diag(c) for c in full0])
    return np.array([np.trace(c) / d for c in full0])


def inverse(cov_type, c):
    if cov_type == "full":
        return np.array([np.linalg.inv(x) for x in c])
    if cov_type == "tied":
        return np.linalg.inv(c)
    return 1.0 / c


def tolist(a):
    return np.asarray(a).tolist()


out = {"sklearn_version": sklearn.__version__, "start": {}, "iterates": {}, "fitted": {}}
for cov_type in ["full", "tied", "diag", "spherical"]:
    c0 = start(cov_type)
    out["start"][cov_type] = {"covariance_type": cov_type, "weights_": tolist(w0), "means_": tolist(m0),
                              "covariances_": tolist(c0)}
    its = []
    for max_iter in (1, 5):
        g = GaussianMixture(K, covariance_type=cov_type, tol=0.0, max_iter=max_iter, reg_covar=1e-6,
                            weights_init=w0, means_init=m0, precisions_init=inverse(cov_type, c0))
        g.fit(X)
        its.append({"max_iter": max_iter, "n_iter_": int(g.n_iter_), "lower_bound_": float(g.lower_bound_),
                    "weights_": tolist(g.weights_), "means_": tolist(g.means_),
                    "covariances_": tolist(g.covariances_)})
    out["iterates"][cov_type] = its
    g = GaussianMixture(K, covariance_type=cov_type, random_state=0).fit(X)
    out["fitted"][cov_type] = {
        "model": {"covariance_type": cov_type, "weights_": tolist(g.weights_), "means_": tolist(g.means_),
                  "covariances_": tolist(g.covariances_), "precisions_cholesky_": tolist(g.precisions_cholesky_)},
        "score_samples": tolist(g.score_samples(X)), "predict_proba": tolist(g.predict_proba(X)),
        "bic": float(g.bic(X)), "aic": float(g.aic(X)), "n_parameters": int(g._n_parameters())}

with open(os.path.join(here, "reference.json"), "w") as f:
    json.dump(out, f)
print("wrote data.csv and reference.json with scikit-learn", sklearn.__version__)
