"""phm.health: the indicators against their definitions (Eq. 3, D^2), the references (Eq. 4-6)."""
import numpy as np
import pytest

import phm


def healthy(seed=0):
    rng = np.random.default_rng(seed)
    return np.vstack([rng.normal(0, 1, size=(150, 3)), rng.normal(4, 0.5, size=(100, 3))])


def test_gmm_nll_is_minus_the_mixture_log_density():
    X = healthy()
    hi = phm.health.GmmNllIndicator.fit(X, k_max=4, n_init=2)
    Z = hi.standardizer.transform(X)
    np.testing.assert_array_equal(hi.evaluate(X), -hi.model.score_samples(Z))
    np.testing.assert_array_equal(hi.evaluate(X, threads=2), hi.evaluate(X))
    assert hi.model.n_components == 2  # two healthy clusters, chosen by BIC
    assert [k for k, _ in hi.bic] == [1, 2, 3, 4]
    back = phm.health.GmmNllIndicator.from_json(hi.to_json())
    np.testing.assert_array_equal(back.evaluate(X), hi.evaluate(X))


def test_mahalanobis_indicator():
    X = healthy(1)
    hi = phm.health.MahalanobisIndicator.fit(X, standardize=False, reg_covar=0.0)
    d = X - X.mean(axis=0)
    expected = np.einsum("ij,jk,ik->i", d, np.linalg.inv(np.cov(X, rowvar=False, bias=True)), d)
    np.testing.assert_allclose(hi.evaluate(X), expected, rtol=1e-10)
    assert hi.chi2_threshold(0.95) == pytest.approx(7.814727903251178, abs=1e-9)


def test_references_and_normalized_rul():
    hi = np.random.default_rng(2).normal(10, 2, size=101)
    ref = phm.health.HealthReference.from_healthy(hi, k=7)
    assert ref.hi_h == np.median(hi) and abs(ref.sigma_h - hi.std()) <= 1e-12
    assert ref.hi_f == ref.hi_h + 7 * ref.sigma_h
    values = np.array([ref.hi_h - 1, ref.hi_h, 0.5 * (ref.hi_h + ref.hi_f), ref.hi_f, ref.hi_f + 5])
    np.testing.assert_allclose(ref.normalized_rul(values), [1, 1, 0.5, 0, 0], rtol=0, atol=1e-15)
    modes = [0] * 50 + [1] * 51
    medians = phm.health.mode_medians(hi, modes)
    assert medians == {0: np.median(hi[:50]), 1: np.median(hi[50:])}
    table = phm.health.mode_table(hi, modes, ref, [0])
    assert [row["mode"] for row in table] == [0, 1] and table[0]["count"] == 50
    assert phm.health.quantile(hi, 0.3) == np.quantile(hi, 0.3)
    up = [np.arange(10.0), np.arange(10.0) * 2]
    assert phm.health.monotonicity(up) == 1.0


def test_bad_input():
    with pytest.raises(ValueError):
        phm.health.HealthReference.from_healthy(np.ones(5))  # sigma_H = 0
    with pytest.raises(ValueError):
        phm.health.mode_medians(np.ones(3), [0, 1])
    hi = phm.health.MahalanobisIndicator.fit(healthy())
    with pytest.raises(ValueError):
        hi.evaluate(np.full((2, 3), np.nan))


def test_scalar_and_array_normalized_rul_agree():
    ref = phm.health.HealthReference(hi_h=1.0, sigma_h=0.5, k=7.0)
    assert ref.hi_f == 4.5
    assert ref.normalized_rul(2.75) == 0.5 and ref.normalized_rul(np.array([2.75]))[0] == 0.5


def test_fitted_objects_pickle_exactly():
    import pickle
    X = healthy(3)
    objects = [phm.health.GmmNllIndicator.fit(X, k_max=2, n_init=1), phm.health.MahalanobisIndicator.fit(X),
               phm.features.Standardizer.fit(X), phm.features.Pca.fit(X), phm.features.MahalanobisModel.fit(X)]
    for obj in objects:
        copy = pickle.loads(pickle.dumps(obj))
        assert copy.to_json() == obj.to_json()
    ref = phm.health.HealthReference.from_healthy(objects[0].evaluate(X))
    copy = pickle.loads(pickle.dumps(ref))
    assert (copy.hi_h, copy.sigma_h, copy.k, copy.hi_f) == (ref.hi_h, ref.sigma_h, ref.k, ref.hi_f)
