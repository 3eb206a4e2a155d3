"""phm.gmm: parity with scikit-learn and with the C++ tool, the estimator API, interop."""
import json
import pickle

import numpy as np
import pytest
import sklearn.mixture
from sklearn.model_selection import GridSearchCV, KFold
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler

import phm
from phm.gmm import GaussianMixture


def reference(data_dir):
    return json.loads((data_dir / "gmm" / "reference.json").read_text())


@pytest.mark.parametrize("covariance_type", ["full", "tied", "diag", "spherical"])
def test_em_iterates_match_sklearn_from_the_same_start(data_dir, gmm_data, covariance_type):
    # The fixture the C++ tests pin: scikit-learn 1.2.1 from one user start, tol=0, 1 and 5 iterations.
    ref = reference(data_dir)
    start = ref["start"][covariance_type]
    for it in ref["iterates"][covariance_type]:
        est = GaussianMixture(3, covariance_type=covariance_type, tol=0.0, max_iter=it["max_iter"],
                              weights_init=start["weights_"], means_init=start["means_"],
                              precisions_init=_inverse(covariance_type, start["covariances_"]))
        with pytest.warns(Warning):  # tol = 0 never converges: scikit-learn's ConvergenceWarning
            est.fit(gmm_data)
        assert est.n_iter_ == it["n_iter_"]
        assert abs(est.lower_bound_ - it["lower_bound_"]) <= 1e-10
        np.testing.assert_allclose(est.weights_, it["weights_"], rtol=0, atol=1e-10)
        np.testing.assert_allclose(est.means_, it["means_"], rtol=0, atol=1e-10)
        np.testing.assert_allclose(est.covariances_, it["covariances_"], rtol=0, atol=1e-10)


def _inverse(covariance_type, c):
    c = np.asarray(c)
    if covariance_type == "full":
        return np.array([np.linalg.inv(x) for x in c])
    if covariance_type == "tied":
        return np.linalg.inv(c)
    return 1.0 / c


@pytest.mark.parametrize("covariance_type", ["full", "tied", "diag", "spherical"])
def test_fitted_reference_scores_match_sklearn(data_dir, gmm_data, covariance_type):
    fitted = reference(data_dir)["fitted"][covariance_type]
    model = phm.gmm.Mixture.from_json(fitted["model"])  # a dict is accepted as well as a JSON text
    np.testing.assert_allclose(model.score_samples(gmm_data), fitted["score_samples"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(model.predict_proba(gmm_data), fitted["predict_proba"], rtol=0, atol=1e-10)
    assert model.n_parameters == fitted["n_parameters"]
    assert abs(model.bic(gmm_data) - fitted["bic"]) <= 1e-8
    assert abs(model.aic(gmm_data) - fitted["aic"]) <= 1e-8


def test_same_numbers_as_the_command_line_tool(tmp_path, data_dir, gmm_data, cli):
    out = tmp_path / "model.json"
    cli("gmm", "fit", "--in", data_dir / "gmm" / "data.csv", "--out", out, "--components", 3, "--seed", 7,
        "--restarts", 3, "--quiet")
    doc = json.loads(out.read_text())
    cli_model = phm.gmm.Mixture.from_json(json.dumps(doc.get("gmm", doc)))
    result = phm.gmm.fit(np.asfortranarray(gmm_data), 3, seed=7, n_init=3)
    assert result["model"] == cli_model  # the same parameters to the last bit
    est = GaussianMixture(3, n_init=3, random_state=7).fit(gmm_data)
    assert est.mixture == cli_model


def test_sklearn_scores_phm_parameters(gmm_data):
    est = GaussianMixture(3, random_state=0, n_init=2).fit(gmm_data)
    for covariance_type in ["full", "tied", "diag", "spherical"]:
        est = GaussianMixture(3, covariance_type=covariance_type, random_state=0).fit(gmm_data)
        sk = sklearn.mixture.GaussianMixture(3, covariance_type=covariance_type)
        sk.weights_, sk.means_, sk.covariances_ = est.weights_, est.means_, est.covariances_
        sk.precisions_cholesky_ = est.precisions_cholesky_
        np.testing.assert_allclose(sk.score_samples(gmm_data), est.score_samples(gmm_data), rtol=0, atol=1e-12)
        np.testing.assert_allclose(sk.predict_proba(gmm_data), est.predict_proba(gmm_data), rtol=0, atol=1e-12)
        assert abs(sk.bic(gmm_data) - est.bic(gmm_data)) <= 1e-9
        np.testing.assert_allclose(est.precisions_, sk.precisions_cholesky_ @ np.swapaxes(sk.precisions_cholesky_, -1, -2)
                                   if covariance_type in ("full", "tied") else sk.precisions_cholesky_ ** 2,
                                   rtol=1e-12, atol=1e-12)


def test_estimator_api(gmm_data):
    est = GaussianMixture(2, covariance_type="diag", random_state=3)
    assert est.get_params()["covariance_type"] == "diag"
    est.set_params(n_components=3)
    assert est.fit(gmm_data) is est
    assert est.converged_ and est.n_iter_ >= 1 and est.n_features_in_ == 3
    assert est.weights_.shape == (3,) and est.means_.shape == (3, 3) and est.covariances_.shape == (3, 3)
    assert est.predict(gmm_data).shape == (200,)
    np.testing.assert_allclose(est.predict_proba(gmm_data).sum(axis=1), 1.0, rtol=0, atol=1e-12)
    assert abs(est.score(gmm_data) - est.score_samples(gmm_data).mean()) <= 1e-12
    X, y = est.sample(50)
    assert X.shape == (50, 3) and np.all(np.diff(y) >= 0)
    clone = pickle.loads(pickle.dumps(est))
    np.testing.assert_array_equal(clone.score_samples(gmm_data), est.score_samples(gmm_data))
    warm = GaussianMixture(3, warm_start=True, max_iter=2, tol=0, random_state=1)
    with pytest.warns(Warning):
        warm.fit(gmm_data)
    first = warm.lower_bound_
    with pytest.warns(Warning):
        warm.fit(gmm_data)
    assert warm.lower_bound_ >= first - 1e-12  # EM never decreases the likelihood


def test_pipeline_and_grid_search(gmm_data):
    grid = {"gmm__n_components": [1, 2, 3], "gmm__covariance_type": ["full", "diag"]}
    cv = KFold(3, shuffle=True, random_state=0)  # the rows of data.csv are grouped by cluster
    chosen = []
    for estimator in (GaussianMixture(random_state=0), sklearn.mixture.GaussianMixture(random_state=0)):
        search = GridSearchCV(Pipeline([("scale", StandardScaler()), ("gmm", estimator)]), grid, cv=cv)
        search.fit(gmm_data)
        chosen.append(search.best_params_)
        assert np.isfinite(search.best_score_)
        assert search.predict(gmm_data).shape == (200,)
    assert chosen[0] == chosen[1]  # the drop-in makes the same choice as scikit-learn's estimator
    assert chosen[0]["gmm__n_components"] in (2, 3)


# scikit-learn's own estimator suite. Every check runs; none is skipped.
def test_check_estimator():
    from sklearn.utils.estimator_checks import check_estimator
    check_estimator(GaussianMixture(n_threads=1))


def test_bad_input(gmm_data):
    with pytest.raises(ValueError, match="n_components"):
        GaussianMixture(0).fit(gmm_data)
    with pytest.raises(ValueError, match="n_samples >= n_components"):
        GaussianMixture(5).fit(gmm_data[:3])
    bad = gmm_data.copy()
    bad[4, 1] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        GaussianMixture(2).fit(bad)
    with pytest.raises(ValueError, match="non-finite"):
        phm.gmm.fit(bad, 2)
    with pytest.raises(ValueError, match="covariance_type"):
        phm.gmm.fit(gmm_data, 2, covariance_type="banana")
    with pytest.raises(TypeError):
        phm.gmm.fit(np.array(["a", "b"]), 1)
    with pytest.raises(ValueError, match="weights"):
        phm.gmm.Mixture("full", [0.5, 0.6], np.zeros((2, 3)), [np.eye(3), np.eye(3)])
    with pytest.raises(ValueError):
        phm.gmm.Mixture.from_json("{not json")
    est = GaussianMixture(2, random_state=0).fit(gmm_data)
    with pytest.raises(ValueError, match="features"):
        est.score_samples(gmm_data[:, :2])


def test_layouts_and_non_contiguous_input(gmm_data):
    wide = np.hstack([gmm_data, gmm_data])[:, ::2]  # a strided view
    a = phm.gmm.fit(wide, 2, seed=1, n_init=1)["model"]
    b = phm.gmm.fit(np.ascontiguousarray(wide), 2, seed=1, n_init=1)["model"]
    c = phm.gmm.fit(np.asfortranarray(wide).astype(np.float32).astype(np.float64), 2, seed=1, n_init=1)["model"]
    assert a == b
    assert a.n_features == 3 and c.n_components == 2
    np.testing.assert_array_equal(a.score_samples(wide), b.score_samples(np.asfortranarray(wide)))


def test_long_calls_release_the_gil():
    # A Python thread keeps counting while EM runs in C++. Its rate is compared with its rate while
    # the main thread sleeps (GIL free): a call holding the GIL lets it run only at bytecode
    # boundaries before the call (measured here: about 4 % of the free rate), a releasing one at
    # about the free rate.
    import threading
    import time
    X = np.asfortranarray(np.random.default_rng(0).normal(size=(40_000, 8)))
    count, running = [0], [True]

    def counter():
        while running[0]:
            count[0] += 1

    def rate(call):
        before, start = count[0], time.perf_counter()
        call()
        return (count[0] - before) / (time.perf_counter() - start)

    thread = threading.Thread(target=counter)
    thread.start()
    try:
        free = rate(lambda: time.sleep(0.3))
        during = rate(lambda: phm.gmm.fit(X, 4, n_init=2, max_iter=30, tol=0.0, threads=1))
    finally:
        running[0] = False
        thread.join()
    assert during > 0.25 * free
