#!/usr/bin/python3
"""phm::gmm against scikit-learn's GaussianMixture on identical inputs.

Usage:  /usr/bin/python3 bench/peers/gmm_peer.py build/bench/bench_gmm

Draws 100,000 x 8 samples from a 4-component mixture, writes them and one shared start
(weights, means, covariances) to a temporary directory, then times, single-threaded:
  * one EM iteration (full covariances, K = 4, tol = 0, reg_covar = 1e-6) as
    (t(max_iter = 11) - t(max_iter = 1)) / 10, which cancels fixed set-up costs on both sides;
  * score_samples on the 100,000 rows.
and prints the two lower bounds after 11 iterations side by side (they must agree to 1e-9).
Times are CPU times (process_time here, Google Benchmark's cpu_time there), best of several runs,
because the machine is shared; both sides run on one thread.
scikit-learn runs with init_params="random" so that its (discarded) k-means does not count.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from sklearn.mixture import GaussianMixture  # noqa: E402


def best_of(fn, repeat):
    """Best CPU time of `repeat` calls: on a shared machine, CPU time (single-threaded on both
    sides) measures per-core speed; wall time would mostly measure the other users' load."""
    best = float("inf")
    for _ in range(repeat):
        t = time.process_time()
        fn()
        best = min(best, time.process_time() - t)
    return best


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: gmm_peer.py path/to/bench_gmm")
    bench = sys.argv[1]
    rng = np.random.default_rng(42)
    N, d, K = 100_000, 8, 4
    means = 3.0 * rng.standard_normal((K, d))
    covs = []
    for _ in range(K):
        A = 0.3 * rng.standard_normal((d, d))
        covs.append(A @ A.T + 0.1 * np.eye(d))
    labels = rng.integers(0, K, N)
    X = np.empty((N, d))
    for k in range(K):
        idx = labels == k
        X[idx] = rng.multivariate_normal(means[k], covs[k], idx.sum())
    w0 = np.full(K, 0.25)
    m0 = means + 0.5
    c0 = np.array([np.eye(d)] * K)

    with tempfile.TemporaryDirectory() as tmp:
        np.savetxt(os.path.join(tmp, "X.csv"), X, delimiter=",", fmt="%.17g",
                   header=",".join(f"x{j}" for j in range(d)), comments="")
        with open(os.path.join(tmp, "init.json"), "w") as f:
            json.dump({"format": "phm.gmm", "version": 1, "covariance_type": "full",
                       "weights_": w0.tolist(), "means_": m0.tolist(), "covariances_": c0.tolist()}, f)
        out_json = os.path.join(tmp, "bounds.json")
        env = dict(os.environ, PHM_GMM_BENCH_DIR=tmp, PHM_GMM_BENCH_OUT=out_json)
        run = subprocess.run([bench, "--benchmark_format=json", "--benchmark_min_time=0.3"],
                             env=env, check=True, capture_output=True, text=True)
        phm = {b["name"]: b for b in json.loads(run.stdout)["benchmarks"]}
        with open(out_json) as f:
            phm_bounds = json.load(f)

    def sk_fit(max_iter):
        g = GaussianMixture(K, covariance_type="full", tol=0.0, max_iter=max_iter, reg_covar=1e-6,
                            init_params="random", weights_init=w0, means_init=m0,
                            precisions_init=np.array([np.linalg.inv(c) for c in c0]), random_state=0)
        g.fit(X)
        return g

    import warnings
    warnings.simplefilter("ignore")
    t1 = best_of(lambda: sk_fit(1), 3)
    t11 = best_of(lambda: sk_fit(11), 3)
    sk_iter = (t11 - t1) / 10
    g = sk_fit(11)
    sk_bound = g.lower_bound_
    sk_score = best_of(lambda: g.score_samples(X), 5)

    def ms(name):
        b = phm[name]
        scale = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}[b["time_unit"]]
        return b["cpu_time"] * scale

    phm_iter = (ms("BM_EmIterations/11/1") - ms("BM_EmIterations/1/1")) / 10
    phm_score = ms("BM_ScoreSamples/1")
    phm_bound = phm_bounds["em/11/1"]
    rel = abs(phm_bound - sk_bound) / abs(sk_bound)

    print(f"{'case (100000 x 8, K=4, full)':42s} {'sklearn':>12s} {'phm':>12s} {'ratio':>8s}")
    print(f"{'EM iteration, 1 thread [ms]':42s} {sk_iter*1e3:12.2f} {phm_iter*1e3:12.2f} {sk_iter/phm_iter:8.1f}")
    print(f"{'score_samples, 1 thread [Msamples/s]':42s} {N/sk_score/1e6:12.2f} {N/phm_score/1e6:12.2f} "
          f"{sk_score/phm_score:8.1f}")
    print(f"{'lower bound after 11 iterations':42s} {sk_bound:12.9f} {phm_bound:12.9f}   rel diff {rel:.2e}")
    print(f"(phm threads=2 bound {phm_bounds['em/11/2']:.15g}; sklearn {sk_bound:.15g}; phm {phm_bound:.15g})")


if __name__ == "__main__":
    main()
