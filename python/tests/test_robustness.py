"""Hostile arguments to every submodule: each call raises a Python exception (ValueError for bad
values, TypeError for arguments that are not arrays of the right rank) and never crashes the
interpreter (a crash would end this process and fail the ctest)."""
import numpy as np
import pytest

import phm

E0 = np.zeros(0)
E2 = np.zeros((0, 3))
NAN2 = np.full((4, 2), np.nan)
X = np.random.default_rng(0).normal(size=(30, 2))


def mixture():
    return phm.gmm.fit(X, 2, n_init=1)["model"]


def sequences():
    return phm.lstm.SequenceSet.from_array(np.zeros((3, 4, 2)), np.zeros(3))


CALLS = {
    "gmm.fit empty": lambda: phm.gmm.fit(E2, 1),
    "gmm.fit K > N": lambda: phm.gmm.fit(X[:2], 3),
    "gmm.fit negative tol": lambda: phm.gmm.fit(X, 1, tol=-1.0),
    "gmm.fit 3-D": lambda: phm.gmm.fit(np.zeros((2, 2, 2)), 1),
    "gmm.fit None": lambda: phm.gmm.fit(None, 1),
    "gmm.fit bad weights": lambda: phm.gmm.fit(X, 1, sample_weight=-np.ones(30)),
    "gmm.fit short weights": lambda: phm.gmm.fit(X, 1, sample_weight=np.ones(3)),
    "Mixture.score_samples columns": lambda: mixture().score_samples(np.zeros((3, 5))),
    "Mixture.score_samples NaN": lambda: mixture().score_samples(NAN2),
    "Mixture.sample 0": lambda: mixture().sample(0),
    "Mixture covariances count": lambda: phm.gmm.Mixture("full", np.ones(2) / 2, np.zeros((2, 2)), [np.eye(2)]),
    "Mixture not SPD": lambda: phm.gmm.Mixture("full", np.ones(1), np.zeros((1, 2)), [-np.eye(2)]),
    "gmm.select empty grid": lambda: phm.gmm.select(X, k_min=3, k_max=1),
    "estimate_parameters shapes": lambda: phm.gmm.estimate_parameters(X, np.ones((2, 2))),
    "features.extract empty": lambda: phm.features.extract(E0),
    "features.extract hop 0": lambda: phm.features.extract(np.zeros(500), hop=0),
    "features.extract bands": lambda: phm.features.extract(np.zeros(500), spectral=True, band_edges=[5.0, 1.0]),
    "Standardizer.fit empty": lambda: phm.features.Standardizer.fit(E2),
    "Standardizer scale 0": lambda: phm.features.Standardizer(np.zeros(2), np.zeros(2)),
    "Pca.fit empty": lambda: phm.features.Pca.fit(E2),
    "Pca.fit too many": lambda: phm.features.Pca.fit(X, n_components=9),
    "Pca.transform unfitted columns": lambda: phm.features.Pca.fit(X).transform(np.zeros((2, 7))),
    "Mahalanobis NaN": lambda: phm.features.MahalanobisModel.fit(NAN2),
    "Mahalanobis level": lambda: phm.features.MahalanobisModel.fit(X).threshold(1.5),
    "Mahalanobis ellipse": lambda: phm.features.MahalanobisModel.fit(X).ellipse(0.9, 2),
    "GmmNll empty": lambda: phm.health.GmmNllIndicator.fit(E2),
    "GmmNll columns": lambda: phm.health.GmmNllIndicator.fit(X, k_max=2, n_init=1).evaluate(np.zeros((2, 5))),
    "Mahalanobis indicator few rows": lambda: phm.health.MahalanobisIndicator.fit(X[:1]),
    "median empty": lambda: phm.health.median(E0),
    "quantile p": lambda: phm.health.quantile(np.ones(3), 2.0),
    "reference empty": lambda: phm.health.HealthReference.from_healthy(E0),
    "mode_table sizes": lambda: phm.health.mode_table(np.ones(3), [0], phm.health.HealthReference(0, 1), [0]),
    "metrics empty": lambda: phm.health.monotonicity([]),
    "Cwt scales empty": lambda: phm.cwt.Cwt(100, E0),
    "Cwt fs": lambda: phm.cwt.Cwt(100, np.array([0.01]), sampling_rate=-1.0),
    "Cwt32 NaN": lambda: phm.cwt.Cwt32(4, np.array([0.01])).transform(np.full(4, np.nan, dtype=np.float32)),
    "Cwt frames window": lambda: phm.cwt.Cwt(100, np.array([0.01])).frames(np.zeros(100), window_length=200),
    "Cwt range": lambda: phm.cwt.Cwt.from_frequency_range(100, 10, 5, 4),
    "octave_frequencies": lambda: phm.cwt.octave_frequencies(0, 1, 1),
    "SequenceSet empty frames": lambda: phm.lstm.SequenceSet(2).add(np.zeros((0, 2)), 0.0),
    "SequenceSet feature count": lambda: phm.lstm.SequenceSet(0),
    "SequenceSet index": lambda: sequences().frames(10),
    "SequenceSet subset": lambda: sequences().subset([5]),
    "train empty": lambda: phm.lstm.train(phm.lstm.Model(2), phm.lstm.SequenceSet(2)),
    "train batch 0": lambda: phm.lstm.train(phm.lstm.Model(2), sequences(), batch_size=0),
    "predict features": lambda: phm.lstm.Model(3).predict(sequences()),
    "Model.from_json": lambda: phm.lstm.Model.from_json("{}"),
    "make_sequences short": lambda: phm.lstm.make_sequences(np.zeros((3, 2)), np.zeros(3), length=10),
    "split fractions": lambda: phm.lstm.chronological_split(sequences(), train_fraction=2.0),
    "simulate unknown mode": lambda: phm.dynamics.simulate_mode("nope"),
    "simulate bad mode": lambda: phm.dynamics.simulate_mode({"name": "X", "bearing_tau": -1.0}),
    "scenario list": lambda: phm.dynamics.run_scenario([1, 2]),
    "model file empty": lambda: phm.dynamics.simulate_model({}),
    "pipeline unknown key": lambda: phm.pipeline.run({"nonsense": True}),
    "pipeline wrong format": lambda: phm.pipeline.run({"format": "phm.gmm"}),
    "rul no units": lambda: phm.prognostics.RulEstimator.fit([], ["a"]),
    "rul unit type": lambda: phm.prognostics.RulEstimator.fit([1, 2], ["a"]),
    "rul from_json": lambda: phm.prognostics.RulEstimator.from_json("[]"),
    "rmse sizes": lambda: phm.prognostics.rmse(np.ones(2), np.ones(3)),
    "phm2012 actual 0": lambda: phm.prognostics.phm2012_accuracy(1.0, 0.0),
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_hostile_call_raises(name):
    with pytest.raises((ValueError, TypeError)):
        CALLS[name]()
