#!/usr/bin/python3
"""`import phm` against the Python stack it replaces, side by side in one process (docs/python.md).

    PYTHONPATH=build/dev/python /usr/bin/python3 bench/peers/python_bindings.py [--quick]

Rows (best of several repeats; ratio = peer time / phm time, > 1 means phm is faster):
  gmm EM iteration   sklearn.mixture.GaussianMixture vs phm.gmm.GaussianMixture, 100,000 x 8,
                     K = 4 full, the same user start (weights/means/precisions), tol = 0. The time
                     per iteration is (t(12 iterations) - t(2 iterations)) / 10 for both, so the
                     initialisation (scikit-learn runs k-means even with a full user start) cancels.
  gmm score_samples  the same fitted parameters, 100,000 x 8.
  cwt                pywt.cwt(cmor2.0-0.955, method='fft') vs phm.cwt.Cwt.transform (complex,
                     analytic Morlet w0 = 6), 19,000 samples x 62 scales (2-400 Hz, 8 voices). The
                     row also gives how far pywt's |W| is from phm's (relative L2 distance to the
                     best multiple, per scale, away from the edges): pywt convolves with a sampled
                     integrated wavelet, which is coarse at the large scales; phm's transform is
                     checked exactly against Eq. 4 in python/tests/test_cwt.py.
  features           the paper's eight window features, NumPy (reshape, vectorised) vs
                     phm.features.extract, 1,000,000 samples, windows of 100.
  call overhead      phm.prognostics.rmse on two 4-element arrays (a binding call that does
                     almost nothing), per call.
"""
import sys
import time

import numpy as np
import pywt
import sklearn
from sklearn.mixture import GaussianMixture as SkGaussianMixture

import phm
from phm.gmm import GaussianMixture

QUICK = "--quick" in sys.argv
REPEATS = 2 if QUICK else 5


def best_of(fn, repeats=REPEATS):
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def gmm_rows():
    rng = np.random.default_rng(0)
    n, d, k = (20_000 if QUICK else 100_000), 8, 4
    centres = rng.normal(scale=3.0, size=(k, d))
    X = np.vstack([rng.normal(size=(n // k, d)) @ rng.normal(scale=0.5, size=(d, d)) + c for c in centres])
    start = dict(weights_init=np.full(k, 1.0 / k), means_init=centres + 0.5,
                 precisions_init=np.array([np.eye(d)] * k))
    Xf = np.asfortranarray(X)

    def sk(iters):
        return SkGaussianMixture(k, tol=0.0, max_iter=iters, **start).fit(X)

    def ours(iters):
        return GaussianMixture(k, tol=0.0, max_iter=iters, **start).fit(Xf)

    import warnings
    warnings.simplefilter("ignore")
    t_sk = (best_of(lambda: sk(12)) - best_of(lambda: sk(2))) / 10
    t_ph = (best_of(lambda: ours(12)) - best_of(lambda: ours(2))) / 10
    a, b = sk(12), ours(12)
    agree = np.max(np.abs(a.means_ - b.means_))
    s_sk = best_of(lambda: a.score_samples(X))
    s_ph = best_of(lambda: b.score_samples(Xf))
    same = np.max(np.abs(sklearn_with_parameters_of(b).score_samples(X) - b.score_samples(X)))
    return [(f"gmm EM iteration {n}x{d} K={k} full (max |means diff| after 12 it: {agree:.1e})", t_sk, t_ph),
            (f"gmm score_samples {n}x{d} (sklearn on phm's parameters vs phm: {same:.1e})", s_sk, s_ph)]


def sklearn_with_parameters_of(est):
    sk = SkGaussianMixture(est.n_components, covariance_type=est.covariance_type)
    sk.weights_, sk.means_, sk.covariances_ = est.weights_, est.means_, est.covariances_
    sk.precisions_cholesky_ = est.precisions_cholesky_
    return sk


def cwt_rows():
    fs, n = 1000.0, 19_000
    x = np.random.default_rng(1).normal(size=n)
    transform = phm.cwt.Cwt.from_frequency_range(n, 2.0, 400.0, 8.0, fs)
    transform32 = phm.cwt.Cwt32.from_frequency_range(n, 2.0, 400.0, 8.0, fs)
    scales = np.asarray(transform.scales)
    wavelet = "cmor2.0-%r" % (6.0 / (2 * np.pi))

    def peer():
        return pywt.cwt(x, scales * fs, wavelet, sampling_period=1.0 / fs, method="fft")[0]

    x32 = x.astype(np.float32)
    t_pywt = best_of(peer)
    t_phm = best_of(lambda: transform.transform(x))
    t_phm32 = best_of(lambda: transform32.transform(x32))
    ours = np.abs(transform.transform(x).coefficients).T
    theirs = np.abs(peer())
    # Equal output up to the normalisation (phm L1: peak 2; pywt: 1/sqrt(scale) of its cmor): per
    # scale, the relative L2 distance of |W| to the best multiple of pywt's |W|, away from the edges
    # (pywt zero-pads; it also samples an integrated wavelet, which is where the rest comes from).
    mid = slice(n // 4, 3 * n // 4)
    a, b = ours[:, mid], theirs[:, mid]
    c = np.sum(a * b, axis=1, keepdims=True) / np.sum(b * b, axis=1, keepdims=True)
    diff = np.linalg.norm(a - c * b, axis=1) / np.linalg.norm(a, axis=1)
    s = len(scales)
    return [(f"cwt {n}x{s} complex (|W| vs pywt's, shape distance median {np.median(diff):.0e}, worst {diff.max():.0e})",
             t_pywt, t_phm),
            (f"cwt {n}x{s} float32 input", t_pywt, t_phm32)]


def numpy_features(x, length):
    w = x[: len(x) // length * length].reshape(-1, length)
    mean = w.mean(axis=1)
    rms = np.sqrt(np.mean(w * w, axis=1))
    var = w.var(axis=1)
    mx, mn = w.max(axis=1), w.min(axis=1)
    peak = np.maximum(np.abs(mx), np.abs(mn))
    return np.column_stack([mean, rms, np.sqrt(var), var, mx - mn, mx, mn, peak / rms])


def feature_rows():
    x = np.random.default_rng(2).normal(size=1_000_000)
    t_np = best_of(lambda: numpy_features(x, 100))
    t_ph = best_of(lambda: phm.features.extract(x, length=100, hop=100))
    diff = np.max(np.abs(numpy_features(x, 100) - phm.features.extract(x).values))
    return [(f"features 1e6 samples / 100 (max |diff| {diff:.1e})", t_np, t_ph)]


def overhead_rows():
    a, b = np.array([1.0, 2.0, 3.0, 4.0]), np.array([1.5, 2.0, 2.5, 4.0])
    calls = 20_000 if QUICK else 200_000

    def loop(fn):
        def run():
            for _ in range(calls):
                fn(a, b)
        return run

    t_ph = best_of(loop(phm.prognostics.rmse), 3) / calls
    t_np = best_of(loop(lambda p, q: np.sqrt(np.mean((p - q) ** 2))), 3) / calls
    return [("call overhead: rmse of 4 values (NumPy expression vs phm binding), per call", t_np, t_ph)]


def main():
    print(f"phm {phm.__version__}, numpy {np.__version__}, scikit-learn {sklearn.__version__}, "
          f"pywt {pywt.__version__}{' (quick)' if QUICK else ''}")
    print(f"{'benchmark':<96} {'peer':>10} {'phm':>10} {'ratio':>7}")
    for rows in (gmm_rows, cwt_rows, feature_rows, overhead_rows):
        for name, peer, ours in rows():
            unit, f = ("us", 1e6) if ours < 1e-3 else ("ms", 1e3)
            print(f"{name:<96} {peer * f:>8.2f}{unit} {ours * f:>8.2f}{unit} {peer / ours:>7.2f}")


if __name__ == "__main__":
    main()
