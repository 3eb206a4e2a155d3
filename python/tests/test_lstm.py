"""phm.lstm: PyTorch interop (state_dict both ways, forward to 1e-12 in float64), training with a
per-epoch callback that stops it, bad input."""
import pickle

import numpy as np
import pytest
import torch

import phm


class TorchNet(torch.nn.Module):
    """What phm.lstm.Model computes: nn.LSTM (batch_first) -> last hidden state -> Linear -> act."""

    def __init__(self, features, hidden, layers, sigmoid=True):
        super().__init__()
        self.lstm = torch.nn.LSTM(features, hidden, layers, batch_first=True)
        self.head = torch.nn.Linear(hidden, 1)
        self.sigmoid = sigmoid

    def forward(self, x):
        out, _ = self.lstm(x)
        y = self.head(out[:, -1, :]).squeeze(-1)
        return torch.sigmoid(y) if self.sigmoid else y


def sequences(n=12, t=7, f=3, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n, t, f))
    y = rng.uniform(size=n)
    return X, y


@pytest.mark.parametrize("layers,activation", [(1, "sigmoid"), (2, "identity")])
def test_torch_loads_phm_state_dict_and_computes_the_same(layers, activation):
    X, y = sequences()
    model = phm.lstm.Model(3, hidden_size=5, num_layers=layers, output_activation=activation, seed=11)
    state = model.state_dict()
    assert state["lstm.weight_ih_l0"].shape == (20, 3) and state["head.bias"].shape == (1,)
    net = TorchNet(3, 5, layers, sigmoid=activation == "sigmoid").double()
    net.load_state_dict({k: torch.from_numpy(v) for k, v in state.items()})
    with torch.no_grad():
        expected = net(torch.from_numpy(X)).numpy()
    got = model.predict(phm.lstm.SequenceSet.from_array(X, y))
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


def test_phm_loads_torch_state_dict():
    torch.manual_seed(0)
    net = TorchNet(3, 4, 1).double()
    model = phm.lstm.load_torch_state_dict(phm.lstm.Model(3, hidden_size=4), net.state_dict())
    X, y = sequences(seed=1)
    with torch.no_grad():
        expected = net(torch.from_numpy(X)).numpy()
    np.testing.assert_allclose(model.predict(phm.lstm.SequenceSet.from_array(X, y)), expected, rtol=0, atol=1e-12)
    for name, value in net.state_dict().items():
        np.testing.assert_array_equal(model.state_dict()[name], value.numpy())


def test_training_callback_stops_the_run_and_sees_every_epoch():
    X, y = sequences(n=40)
    train = phm.lstm.SequenceSet.from_array(X[:30], y[:30])
    validation = phm.lstm.SequenceSet.from_array(X[30:], y[30:])
    seen = []

    def callback(epoch):
        seen.append(epoch)
        return epoch["epoch"] == 3

    model = phm.lstm.Model32(3, hidden_size=4, seed=2)
    result = phm.lstm.train(model, train, validation, max_epochs=50, batch_size=8, patience=0, callback=callback)
    assert result["reason"] == "callback"
    assert [e["epoch"] for e in seen] == [1, 2, 3] and len(result["history"]) == 3
    assert all(np.isfinite(e["validation_loss"]) for e in seen)
    # The same seeds give the same run, and a callback that returns None never stops it.
    again = phm.lstm.Model32(3, hidden_size=4, seed=2)
    full = phm.lstm.train(again, train, validation, max_epochs=3, batch_size=8, patience=0, callback=lambda e: None)
    assert full["reason"] == "max_epochs"
    assert [e["train_loss"] for e in full["history"]] == [e["train_loss"] for e in result["history"]]


def test_callback_exception_propagates():
    X, y = sequences()
    train = phm.lstm.SequenceSet.from_array(X, y)

    def boom(epoch):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        phm.lstm.train(phm.lstm.Model(3, hidden_size=2), train, max_epochs=5, callback=boom)


def test_float64_training_lowers_the_loss_and_round_trips():
    X, y = sequences(n=32)
    train = phm.lstm.SequenceSet.from_array(X, y)
    model = phm.lstm.Model(3, hidden_size=6, seed=5)
    before = model.evaluate(train)
    phm.lstm.train(model, train, max_epochs=20, batch_size=8, learning_rate=1e-2)
    assert model.evaluate(train) < before
    for copy in (phm.lstm.Model.from_json(model.to_json()), pickle.loads(pickle.dumps(model))):
        np.testing.assert_array_equal(copy.predict(train), model.predict(train))


def test_make_sequences_and_split():
    frames = np.arange(40.0).reshape(20, 2)
    targets = np.linspace(1, 0, 20)
    s = phm.lstm.make_sequences(frames, targets, length=5, stride=1)
    assert len(s) == 16 and s.feature_count == 2
    np.testing.assert_array_equal(s.frames(3), frames[3:8])
    assert s.targets[3] == np.median(targets[3:8])
    train, val, test = phm.lstm.chronological_split(s)
    assert len(train) + len(val) + len(test) == 16 and train[0] == 0


def test_bad_input():
    model = phm.lstm.Model(3, hidden_size=4)
    with pytest.raises(ValueError, match="missing key"):
        model.load_state_dict({})
    state = model.state_dict()
    state["head.weight"] = np.zeros((2, 4))
    with pytest.raises(ValueError, match="head.weight"):
        model.load_state_dict(state)
    state = model.state_dict()
    state["extra"] = np.zeros(1)
    with pytest.raises(ValueError, match="unexpected key"):
        model.load_state_dict(state)
    state = model.state_dict()
    state["head.bias"] = np.array([np.nan])
    with pytest.raises(ValueError, match="non-finite"):
        model.load_state_dict(state)
    X, y = sequences(f=2)
    with pytest.raises(ValueError, match="features"):
        phm.lstm.train(model, phm.lstm.SequenceSet.from_array(X, y), max_epochs=1)
    with pytest.raises(ValueError):
        phm.lstm.Model(0)
    with pytest.raises(ValueError, match="shape"):
        phm.lstm.SequenceSet.from_array(np.zeros((2, 3)), np.zeros(2))
    bad = X.copy()
    bad[0, 0, 0] = np.inf
    with pytest.raises(ValueError, match="finite"):
        phm.lstm.SequenceSet.from_array(bad, y)
    with pytest.raises(ValueError, match="loss"):
        phm.lstm.train(phm.lstm.Model(2), phm.lstm.SequenceSet.from_array(X, y), loss="l7")


def test_float32_model_matches_torch_float32():
    X, y = sequences(seed=4)
    model = phm.lstm.Model32(3, hidden_size=5, seed=3)
    state = model.state_dict()
    assert state["lstm.weight_ih_l0"].dtype == np.float32
    net = TorchNet(3, 5, 1)  # float32, as PyTorch trains
    net.load_state_dict({k: torch.from_numpy(v) for k, v in state.items()})
    with torch.no_grad():
        expected = net(torch.from_numpy(X.astype(np.float32))).numpy()
    got = model.predict(phm.lstm.SequenceSet.from_array(X.astype(np.float32), y))
    np.testing.assert_allclose(got, expected, rtol=0, atol=2e-6)  # float32 rounding of 7 steps
