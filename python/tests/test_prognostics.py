"""phm.prognostics: a RUL estimator fitted on a synthetic run-to-failure fleet, predictions with
intervals, persistence, metrics."""
import pickle

import numpy as np
import pytest

import phm


def fleet(n_units=6, seed=0):
    rng = np.random.default_rng(seed)
    units = []
    for i in range(n_units):
        life = 80.0 + 10.0 * i
        t = np.arange(0.0, life + 1e-9, 1.0)
        wear = np.exp(3.0 * t / life) - 1.0
        features = np.column_stack([wear + 0.02 * rng.normal(size=t.size), 0.5 * wear + 0.02 * rng.normal(size=t.size)])
        units.append({"name": f"u{i}", "time": t, "features": features})
    return units


def test_fit_predict_and_persistence():
    units = fleet()
    est = phm.prognostics.RulEstimator.fit(units[:5], ["a", "b"], model="exponential", samples=300, seed=1)
    assert est.feature_names == ["a", "b"] and est.model == "exponential"
    test = dict(units[5])
    cut = 60
    test = {"name": "u5", "time": test["time"][:cut], "features": test["features"][:cut], "complete": False}
    p = est.predict(test, level=0.8)
    assert p["unit"] == "u5" and p["time"] == 59.0 and p["level"] == 0.8
    assert p["lower"] <= p["rul"] <= p["upper"]
    assert p["status"] in ("ok", "beyond_horizon")
    true_rul = 130.0 - 59.0
    assert abs(p["rul"] - true_rul) < 0.5 * true_rul
    for copy in (phm.prognostics.RulEstimator.from_json(est.to_json()), pickle.loads(pickle.dumps(est))):
        assert copy.predict(test, level=0.8) == p
    history = est.predict_all_times(test, level=0.8)
    assert len(history) == cut and history[-1]["rul"] == p["rul"]
    assert est.indicator(test).shape == (cut,)


def test_metrics():
    predicted, truth = np.array([10.0, 20.0, 30.0]), np.array([12.0, 20.0, 27.0])
    assert phm.prognostics.rmse(predicted, truth) == pytest.approx(np.sqrt((4 + 0 + 9) / 3), abs=1e-14)
    assert phm.prognostics.mae(predicted, truth) == pytest.approx(5 / 3, abs=1e-14)
    assert phm.prognostics.phm2012_accuracy(10.0, 10.0) == pytest.approx(1.0, abs=1e-15)
    assert phm.prognostics.interval_coverage(predicted - 1, predicted + 1, truth) == pytest.approx(1 / 3)


def test_bad_input():
    units = fleet()
    with pytest.raises(ValueError, match="model"):
        phm.prognostics.RulEstimator.fit(units, ["a", "b"], model="crystal_ball")
    bad = [dict(u) for u in units]
    bad[2]["features"] = bad[2]["features"].copy()
    bad[2]["features"][5, 0] = np.nan
    with pytest.raises(ValueError, match="u2"):
        phm.prognostics.RulEstimator.fit(bad, ["a", "b"], model="linear")
    with pytest.raises(ValueError, match="time"):
        phm.prognostics.RulEstimator.fit([{"name": "x"}], ["a"])
