"""phm.features: the paper's eight features against NumPy, Standardizer/PCA against scikit-learn,
the Mahalanobis baseline against SciPy."""
import numpy as np
import pytest
import scipy.stats
from sklearn.decomposition import PCA
from sklearn.preprocessing import StandardScaler

import phm


def numpy_features(signal, length, hop):
    starts = range(0, len(signal) - length + 1, hop)
    rows = []
    for s in starts:
        w = signal[s:s + length]
        rms = np.sqrt(np.mean(w ** 2))
        rows.append([w.mean(), rms, w.std(), w.var(), np.ptp(w), w.max(), w.min(), np.max(np.abs(w)) / rms])
    return np.array(rows), list(starts)


def test_extract_matches_numpy():
    x = np.random.default_rng(1).normal(3.0, 2.0, size=2050)
    fm = phm.features.extract(x, length=100, hop=50)
    expected, starts = numpy_features(x, 100, 50)
    assert fm.names == ["mean", "rms", "std", "var", "peak_to_peak", "max", "min", "crest_factor"]
    assert fm.names == phm.features.paper_feature_names()
    assert fm.starts == starts and set(fm.lengths) == {100}
    np.testing.assert_allclose(fm.values, expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(fm.column("rms"), fm.values[:, 1])
    assert len(phm.features.extract(x, length=100, hop=100, remainder="keep")) == 21


def test_extended_features_have_names():
    x = np.sin(np.linspace(0, 60, 1000))
    fm = phm.features.extract(x, shape_statistics=True, spectral=True)
    assert fm.values.shape == (10, len(fm.names)) and "kurtosis" in fm.names and len(fm.names) > 13


def test_standardizer_and_pca_match_sklearn():
    X = np.random.default_rng(2).normal(size=(300, 5)) @ np.diag([1, 2, 3, 4, 5]) + 1e3
    s = phm.features.Standardizer.fit(X)
    sk = StandardScaler().fit(X)
    np.testing.assert_allclose(s.mean, sk.mean_, rtol=1e-15)
    np.testing.assert_allclose(s.scale, sk.scale_, rtol=1e-13)
    Z = s.transform(X)
    np.testing.assert_allclose(Z, sk.transform(X), rtol=0, atol=1e-11)
    np.testing.assert_allclose(s.inverse_transform(Z), X, rtol=1e-14)
    p = phm.features.Pca.fit(Z, n_components=3, sign_rule="largest_score_positive")
    q = PCA(3, svd_solver="full").fit(Z)  # scikit-learn 1.2: u-based signs
    np.testing.assert_allclose(p.explained_variance, q.explained_variance_, rtol=1e-12)
    np.testing.assert_allclose(p.explained_variance_ratio, q.explained_variance_ratio_, rtol=1e-12)
    np.testing.assert_allclose(p.components, q.components_, rtol=0, atol=1e-12)
    np.testing.assert_allclose(p.transform(Z), q.transform(Z), rtol=0, atol=1e-11)
    back = phm.features.Pca.from_json(p.to_json())
    np.testing.assert_array_equal(back.components, p.components)


def test_mahalanobis_matches_scipy():
    rng = np.random.default_rng(3)
    X = rng.normal(size=(500, 4))
    m = phm.features.MahalanobisModel.fit(X, regularization=0.0)
    cov = np.cov(X, rowvar=False, bias=True)
    d = X - X.mean(axis=0)
    np.testing.assert_allclose(m.squared_distance(X), np.einsum("ij,jk,ik->i", d, np.linalg.inv(cov), d),
                               rtol=1e-10)
    assert abs(m.threshold(0.95) - scipy.stats.chi2.ppf(0.95, 4)) <= 1e-9
    nll = -scipy.stats.multivariate_normal(X.mean(axis=0), cov).logpdf(X)
    np.testing.assert_allclose(m.negative_log_likelihood(X), nll, rtol=1e-11)
    far = phm.features.false_alarm_rate(m, X, 0.95)
    assert far == np.mean(m.squared_distance(X) > m.threshold(0.95))
    ellipse = m.ellipse(0.9, 21)
    assert ellipse.shape == (21, 2)


def test_bad_input():
    with pytest.raises(ValueError, match="finite"):
        phm.features.extract(np.array([1.0, np.nan] * 100))
    with pytest.raises(ValueError):
        phm.features.extract(np.zeros(50), length=100)
    with pytest.raises(ValueError, match="remainder"):
        phm.features.extract(np.zeros(500), remainder="maybe")
    with pytest.raises(TypeError):
        phm.features.extract(np.zeros((10, 10)))
    s = phm.features.Standardizer.fit(np.ones((4, 3)))
    with pytest.raises(ValueError, match="columns"):
        s.transform(np.ones((2, 2)))
    with pytest.raises(ValueError):
        phm.features.MahalanobisModel.fit(np.ones((2, 3)))
    # A non-contiguous float32 view is converted, not misread.
    x = np.random.default_rng(0).normal(size=4000).astype(np.float32)[::2]
    np.testing.assert_array_equal(phm.features.extract(x).values,
                                  phm.features.extract(np.ascontiguousarray(x, dtype=np.float64)).values)


def test_same_numbers_as_the_command_line_tool(tmp_path, cli):
    # `phm simulate` + `phm features` against phm.dynamics + phm.features: identical to the last bit.
    cli("simulate", "--mode", "M7", "--duration", 3, "--fs", 1000, "--seed", 42, "--out", tmp_path / "sim.csv")
    cli("features", "--in", tmp_path / "sim.csv", "--column", "alpha", "--window", 100, "--hop", 100,
        "--out", tmp_path / "features.csv")
    sim = np.genfromtxt(tmp_path / "sim.csv", delimiter=",", names=True)
    table = np.genfromtxt(tmp_path / "features.csv", delimiter=",", names=True)
    config = phm.dynamics.default_config()
    config["scenario"]["duration"] = 3
    record = phm.dynamics.simulate_mode("M7", config, mode_index=7)
    np.testing.assert_array_equal(record["alpha"], sim["alpha"])
    fm = phm.features.extract(record["alpha"], length=100, hop=100)
    np.testing.assert_array_equal(fm.values, np.column_stack([table[name] for name in fm.names]))
    np.testing.assert_array_equal(fm.starts, table["window_start"].astype(int))
