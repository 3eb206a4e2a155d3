"""phm.pipeline.run: the reduced reference scenario end to end, its results as NumPy arrays, dicts
and model objects that reproduce the pipeline's own numbers."""
import json

import numpy as np
import pytest

import phm


@pytest.fixture(scope="module")
def results():
    import os
    import pathlib
    data = pathlib.Path(os.environ.get("PHM_TEST_DATA_DIR", pathlib.Path(__file__).resolve().parents[2] / "tests" / "data"))
    config = json.loads((data / "pipeline" / "small.json").read_text())
    stages = []
    r = phm.pipeline.run(config, progress=lambda stage, done, total: stages.append(stage))
    r["_stages"] = stages
    return r


def test_every_stage_ran(results):
    assert {"simulate", "features", "gmm", "cwt", "lstm"} <= set(results["_stages"])
    assert [m["name"] for m in results["modes"]] == ["M0", "M1", "M2", "M4", "M8", "M9"]
    assert results["feature_names"] == phm.features.paper_feature_names()
    m0 = results["modes"][0]
    assert m0["features"].shape == (50, 8) and m0["alpha"].shape == (5000,)
    assert m0["frames"].shape[0] == 50 and m0["frames"].shape[1] == len(results["frequencies"])
    assert [c["n_components"] for c in results["selection"]] == [1, 2, 3, 4]
    assert results["lstm"]["trained"] and len(results["lstm"]["history"]) >= 1
    assert np.isfinite(results["lstm"]["test_rmse"])


def test_returned_models_reproduce_the_pipeline_numbers(results):
    scaler, gmm = results["scaler"], results["gmm"]
    primary = results["indicators"][0]
    assert primary["tag"] == "gmm" and primary["name"] == "gmm_nll"
    indicator = phm.health.GmmNllIndicator.from_json(primary["model_json"])
    ref = primary["reference"]
    for m in results["modes"]:
        track = m["indicators"]["gmm"]
        np.testing.assert_array_equal(track["hi"], indicator.evaluate(m["features"]))
        np.testing.assert_array_equal(track["hi"], -gmm.score_samples(scaler.transform(m["features"])))
        np.testing.assert_array_equal(track["rul"], ref.normalized_rul(track["hi"]))
        assert track["median_hi"] == np.median(track["hi"])
    healthy = np.vstack([m["features"] for m in results["modes"] if m["healthy"]])
    np.testing.assert_allclose(results["scaler"].mean, healthy.mean(axis=0), rtol=1e-13)
    model = results["lstm"]["model"]
    assert isinstance(model, phm.lstm.Model32) and "lstm.weight_hh_l0" in model.state_dict()


def test_simulation_stage_equals_phm_dynamics(results):
    config = results["config"]
    record = phm.dynamics.simulate_mode("M4", {"drivetrain": config["drivetrain"], "modes": config["modes"],
                                              "scenario": config["scenario"]}, mode_index=3)
    np.testing.assert_array_equal(record["alpha"], results["modes"][3]["alpha"])


def test_configuration_errors_name_the_key():
    with pytest.raises(ValueError, match="lstm.batch"):
        phm.pipeline.run({"lstm": {"batch": 0}})
    with pytest.raises(ValueError, match="bogus"):
        phm.pipeline.normalize_config({"bogus": 1})
    full = phm.pipeline.paper_config()
    assert phm.pipeline.normalize_config(full) == full
