"""phm.dynamics: one mode, the mode table and a component model file, into NumPy arrays."""
import json

import numpy as np
import pytest

import phm


def short_config(n_modes=2):
    config = phm.dynamics.default_config()
    config["scenario"]["duration"] = 2.0
    config["scenario"]["transient"] = 1.0
    config["modes"] = config["modes"][:n_modes]
    return config


def test_paper_modes_are_table_2():
    modes = phm.dynamics.paper_modes()
    assert [m["name"] for m in modes] == [f"M{i}" for i in range(10)]
    assert [m["healthy"] for m in modes][:4] == [True, True, True, False]
    assert [m["bearing_tau"] for m in modes][:3] == [0.030, 0.033, 0.036]


def test_simulate_mode_and_scenario_agree():
    config = short_config()
    records = phm.dynamics.run_scenario(config)
    assert [r["name"] for r in records] == ["M0", "M1"]
    one = phm.dynamics.simulate_mode("M1", config, mode_index=1)
    np.testing.assert_array_equal(one["alpha"], records[1]["alpha"])  # the same seed stream, bit for bit
    np.testing.assert_array_equal(one["t"], records[1]["t"])
    assert one["stats"]["status"] == "ok" and one["t"].shape == (1000,)
    np.testing.assert_allclose(one["t"], 1.0 + np.arange(1000) / 1000.0, rtol=0, atol=1e-12)
    assert 0.5 < np.std(one["alpha"] - one["alpha_clean"]) < 1.5  # the scenario's noise, sigma = 1
    mode = dict(phm.dynamics.paper_modes()[1])
    again = phm.dynamics.simulate_mode(mode, json.dumps(config), mode_index=1)
    np.testing.assert_array_equal(again["alpha"], one["alpha"])


def test_component_model_file(data_dir):
    doc = {
        "format": "phm.dynamics.model", "version": 1,
        "components": [
            {"type": "Fixed", "name": "ground"},
            {"type": "Inertia", "name": "J", "J": 2.0},
            {"type": "Torque", "name": "drive", "tau": {"type": "Constant", "value": 1.0}},
        ],
        "connections": [["drive.flange", "J.flange_a"], ["drive.support", "ground.flange"]],
        "experiment": {"duration": 1.0, "sample_rate": 100},
    }
    r = phm.dynamics.simulate_model(doc)
    w = r["columns"]["J.w"]
    np.testing.assert_allclose(w, r["t"] * 0.5, rtol=0, atol=1e-9)  # J dw/dt = tau
    assert r["status"] == "ok"


def test_bad_input():
    with pytest.raises(ValueError, match="M42"):
        phm.dynamics.simulate_mode("M42")
    config = short_config()
    config["scenario"]["duration"] = -1
    with pytest.raises(ValueError, match="duration"):
        phm.dynamics.run_scenario(config)
    with pytest.raises(ValueError):
        phm.dynamics.run_scenario("{not json")
    with pytest.raises(ValueError):
        phm.dynamics.simulate_model({"format": "phm.dynamics.model", "components": [{"type": "Nope"}]})
