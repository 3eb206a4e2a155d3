#!/usr/bin/python3
"""Does phm reach the loss PyTorch reaches? A synthetic task with the sizes of the reference scenario.

Usage: /usr/bin/python3 bench/peers/lstm_accuracy.py build/bin/phm

Data: 10 groups ("modes") of 190 windows; window w of group g has a health value h decaying
from 1 to a group-dependent level, and a 62-feature frame (about the scale count of the reference scenario
CWT) = a fixed random pattern scaled by (1 - h) + a second pattern + unit Gaussian noise.
Sequences of 10 windows, stride 1, target = median h; chronological split per group as in the reference scenario
(70 % first, its last 15 % validation, last 30 % test), written into the CSV's split column.
Model: LSTM(62, 32) + Linear(32, 1) + sigmoid, MSE, Adam(1e-3), batch 32, <= 60 epochs,
clip_grad_norm_ 1.0, early stopping with patience 10 and best-weights restore.

Runs, all from the same initial weights (exported from torch, loaded with --init):
  1. torch float64, no shuffling   vs  2. phm (double), --no-shuffle: the same computation,
     so test predictions must agree closely (only rounding differs);
  3. torch float32, shuffled (torch.randperm)  vs  4. phm, shuffled (phm::Rng, seed 42):
     different batch orders; the test losses should be comparable.
Prints test MSE, epochs and wall time of each run.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import torch
from torch import nn

F, H, T, WINDOWS, GROUPS = 62, 32, 10, 190, 10


def make_data():
    rng = np.random.default_rng(42)
    pattern, other = rng.normal(size=F), rng.normal(size=F)
    rows = []  # (sequence id, group, target, split, frame)
    for g in range(GROUPS):
        level = 1.0 - 0.09 * g
        w = np.arange(WINDOWS)
        h = 1.0 - (1.0 - level) * (w / (WINDOWS - 1)) ** 2
        frames = (1.0 - h)[:, None] * 3.0 * pattern + 0.3 * other + rng.normal(size=(WINDOWS, F))
        n = WINDOWS - T + 1
        n_fit = int(np.floor(0.7 * n))
        n_val = int(np.floor(0.15 * n_fit))
        for k in range(n):
            split = "train" if k < n_fit - n_val else ("validation" if k < n_fit else "test")
            target = float(np.median(h[k:k + T]))
            for t in range(T):
                rows.append((f"g{g}s{k}", g, target, split, frames[k + t]))
    return rows


def write_csv(path, rows, splits):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["sequence", "group", "target", "split"] + [f"f{j}" for j in range(F)])
        for sid, g, target, split, frame in rows:
            if split in splits:
                w.writerow([sid, g, repr(target), split] + [repr(float(v)) for v in frame])


def tensors(rows, split, dtype):
    seqs = {}
    for sid, g, target, s, frame in rows:
        if s == split:
            seqs.setdefault(sid, (target, []))[1].append(frame)
    x = torch.tensor(np.array([np.array(v[1]) for v in seqs.values()]), dtype=dtype)
    y = torch.tensor([v[0] for v in seqs.values()], dtype=dtype)
    return x, y


class Net(nn.Module):
    def __init__(self):
        super().__init__()
        self.lstm = nn.LSTM(F, H, batch_first=True)
        self.head = nn.Linear(H, 1)

    def forward(self, x):
        _, (h_n, _) = self.lstm(x)
        return torch.sigmoid(self.head(h_n[-1])).squeeze(1)


def torch_train(init_state, rows, dtype, shuffle):
    torch.manual_seed(42)
    net = Net().to(dtype)
    net.load_state_dict({k: torch.tensor(v, dtype=dtype) for k, v in init_state.items()})
    xtr, ytr = tensors(rows, "train", dtype)
    xva, yva = tensors(rows, "validation", dtype)
    xte, yte = tensors(rows, "test", dtype)
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    best, best_state, since, epochs = float("inf"), None, 0, 0
    t0 = time.perf_counter()
    for epoch in range(60):
        epochs += 1
        order = torch.randperm(len(ytr)) if shuffle else torch.arange(len(ytr))
        for i in range(0, len(ytr), 32):
            idx = order[i:i + 32]
            opt.zero_grad()
            loss = nn.functional.mse_loss(net(xtr[idx]), ytr[idx])
            loss.backward()
            torch.nn.utils.clip_grad_norm_(net.parameters(), 1.0)
            opt.step()
        with torch.no_grad():
            val = nn.functional.mse_loss(net(xva), yva).item()
        if val < best:
            best, best_state, since = val, {k: v.clone() for k, v in net.state_dict().items()}, 0
        else:
            since += 1
            if since >= 10:
                break
    seconds = time.perf_counter() - t0
    net.load_state_dict(best_state)
    with torch.no_grad():
        pred = net(xte).double().numpy()
    return pred, yte.double().numpy(), epochs, seconds


def phm_train(cli, init_path, train_csv, test_csv, shuffle, workdir):
    weights = os.path.join(workdir, f"phm_{'shuffle' if shuffle else 'ordered'}.json")
    history = weights.replace(".json", "_history.csv")
    cmd = [cli, "lstm", "train", "--in", train_csv, "--out", weights, "--history", history, "--init", init_path,
           "--epochs", "60", "--patience", "10", "-q"]
    if not shuffle:
        cmd.append("--no-shuffle")
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    seconds = time.perf_counter() - t0
    pred_csv = weights.replace(".json", "_pred.csv")
    subprocess.run([cli, "lstm", "predict", "--weights", weights, "--in", test_csv, "--out", pred_csv, "-q"], check=True)
    with open(pred_csv) as fh:
        rd = list(csv.DictReader(fh))
    with open(history) as fh:
        epochs = len(list(csv.DictReader(fh)))
    return np.array([float(r["predicted"]) for r in rd]), np.array([float(r["target"]) for r in rd]), epochs, seconds


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: lstm_accuracy.py path/to/phm")
    torch.set_num_threads(1)
    rows = make_data()
    with tempfile.TemporaryDirectory() as d:
        train_csv, test_csv = os.path.join(d, "train.csv"), os.path.join(d, "test.csv")
        write_csv(train_csv, rows, {"train", "validation"})
        write_csv(test_csv, rows, {"test"})
        torch.manual_seed(0)
        init = {k: v.double().tolist() for k, v in Net().state_dict().items()}
        init_path = os.path.join(d, "init.json")
        with open(init_path, "w") as fh:
            json.dump(init, fh)
        runs = {
            "torch float64, no shuffle": torch_train(init, rows, torch.float64, False),
            "phm double, --no-shuffle": phm_train(sys.argv[1], init_path, train_csv, test_csv, False, d),
            "torch float32, shuffled": torch_train(init, rows, torch.float32, True),
            "phm double, shuffled (seed 42)": phm_train(sys.argv[1], init_path, train_csv, test_csv, True, d),
        }
    print(f"{'run':32s} {'test MSE':>10s} {'test RMSE':>10s} {'epochs':>7s} {'time [s]':>9s}")
    for name, (pred, y, epochs, seconds) in runs.items():
        mse = float(np.mean((pred - y) ** 2))
        print(f"{name:32s} {mse:10.6f} {np.sqrt(mse):10.6f} {epochs:7d} {seconds:9.3f}")
    a = runs["torch float64, no shuffle"][0]
    b = runs["phm double, --no-shuffle"][0]
    print(f"max |prediction difference| torch float64 vs phm, same batch order: {np.max(np.abs(a - b)):.3e}")


if __name__ == "__main__":
    main()
