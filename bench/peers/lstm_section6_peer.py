#!/usr/bin/python3
"""§6 LSTM on the reference scenario's frames: PyTorch vs phm on identical sequences and split.

Usage:
  build/examples/section6_cwt_lstm OUT --write-sequences      # writes OUT/section6_sequences.csv
  /usr/bin/python3 bench/peers/lstm_section6_peer.py OUT/section6_sequences.csv build/bin/phm [seeds...]

Protocol (reference scenario, as bench/peers/reproduce_peer.py): LSTM(F, 32) + Linear(32, 1) + sigmoid, MSE,
Adam(1e-3), batch 32, <= 60 epochs, clip_grad_norm_ 1.0, early stopping (patience 10) with the
best weights; float32. The CSV's split column (train/validation/test, chronological per mode)
is used by both. For every seed: torch with torch.manual_seed(seed) (init and shuffling), phm
with --seed/--init-seed (its own initialisation stream), and phm started from torch's initial
weights (--init). Prints test RMSE/MAE, epochs and training wall time per run, and the means.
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


def load(path):
    seqs = {}
    with open(path) as fh:
        rd = csv.reader(fh)
        header = next(rd)
        fcols = [i for i, h in enumerate(header) if h.startswith("f")]
        for row in rd:
            sid = row[0]
            if sid not in seqs:
                seqs[sid] = (float(row[2]), row[3], [])
            seqs[sid][2].append([float(row[i]) for i in fcols])
    out = {}
    for split in ("train", "validation", "test"):
        items = [(k, v) for k, v in seqs.items() if v[1] == split]
        x = torch.tensor(np.array([v[2] for _, v in items]), dtype=torch.float32)
        y = torch.tensor([v[0] for _, v in items], dtype=torch.float32)[:, None]
        out[split] = (x, y, [k for k, _ in items])
    return out


class Net(torch.nn.Module):
    def __init__(self, f):
        super().__init__()
        self.lstm = torch.nn.LSTM(f, 32, batch_first=True)
        self.head = torch.nn.Linear(32, 1)

    def forward(self, x):
        h, _ = self.lstm(x)
        return torch.sigmoid(self.head(h[:, -1]))


def torch_run(data, seed):
    torch.manual_seed(seed)
    xtr, ytr, _ = data["train"]
    xva, yva, _ = data["validation"]
    xte, yte, _ = data["test"]
    net = Net(xtr.shape[2])
    init = {k: v.double().tolist() for k, v in net.state_dict().items()}
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    g = torch.Generator().manual_seed(seed)
    best, best_state, wait, epochs = np.inf, None, 0, 0
    t0 = time.perf_counter()
    for _ in range(60):
        epochs += 1
        perm = torch.randperm(len(xtr), generator=g)
        for i in range(0, len(xtr), 32):
            b = perm[i:i + 32]
            opt.zero_grad()
            loss = torch.nn.functional.mse_loss(net(xtr[b]), ytr[b])
            loss.backward()
            torch.nn.utils.clip_grad_norm_(net.parameters(), 1.0)
            opt.step()
        with torch.no_grad():
            v = torch.nn.functional.mse_loss(net(xva), yva).item()
        if v < best:
            best, wait, best_state = v, 0, {k: x.clone() for k, x in net.state_dict().items()}
        else:
            wait += 1
            if wait >= 10:
                break
    seconds = time.perf_counter() - t0
    net.load_state_dict(best_state)
    with torch.no_grad():
        p = net(xte)
    return float(torch.sqrt(((p - yte) ** 2).mean())), float((p - yte).abs().mean()), epochs, seconds, init


def phm_run(cli, csv_path, data, seed, workdir, init=None):
    w = os.path.join(workdir, f"w{seed}{'i' if init else ''}.json")
    hist = w + ".history.csv"
    cmd = [cli, "lstm", "train", "--in", csv_path, "--out", w, "--history", hist, "--float", "-q",
           "--seed", str(seed), "--init-seed", str(seed)]
    if init:
        ip = os.path.join(workdir, f"init{seed}.json")
        with open(ip, "w") as fh:
            json.dump(init, fh)
        cmd += ["--init", ip]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    seconds = time.perf_counter() - t0
    pred = os.path.join(workdir, "pred.csv")
    subprocess.run([cli, "lstm", "predict", "--weights", w, "--in", csv_path, "--out", pred, "-q"], check=True)
    with open(pred) as fh:
        p = {r["sequence"]: float(r["predicted"]) for r in csv.DictReader(fh)}
    _, yte, ids = data["test"]
    pt = np.array([p[i] for i in ids])
    yt = yte.numpy()[:, 0]
    with open(hist) as fh:
        epochs = len(list(csv.DictReader(fh)))
    return float(np.sqrt(np.mean((pt - yt) ** 2))), float(np.mean(np.abs(pt - yt))), epochs, seconds


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    csv_path, cli = sys.argv[1], sys.argv[2]
    seeds = [int(s) for s in sys.argv[3:]] or [42, 1, 2]
    torch.set_num_threads(1)
    data = load(csv_path)
    print(f"{len(data['train'][1])} train, {len(data['validation'][1])} validation, {len(data['test'][1])} test "
          f"sequences of {data['train'][0].shape[1]} x {data['train'][0].shape[2]}; torch {torch.__version__}, 1 thread")
    print(f"{'run':30s} {'RMSE':>8s} {'MAE':>8s} {'epochs':>7s} {'time [s]':>9s}")
    rows = {"torch": [], "phm": [], "phm from torch init": []}
    with tempfile.TemporaryDirectory() as d:
        for seed in seeds:
            r = torch_run(data, seed)
            rows["torch"].append(r[:4])
            rows["phm"].append(phm_run(cli, csv_path, data, seed, d))
            rows["phm from torch init"].append(phm_run(cli, csv_path, data, seed, d, init=r[4]))
            for name in rows:
                rmse, mae, ep, sec = rows[name][-1]
                print(f"{name + ' seed ' + str(seed):30s} {rmse:8.4f} {mae:8.4f} {ep:7d} {sec:9.2f}")
    for name, rs in rows.items():
        a = np.array(rs)
        print(f"{'mean ' + name:30s} {a[:, 0].mean():8.4f} {a[:, 1].mean():8.4f} {a[:, 2].mean():7.1f} {a[:, 3].mean():9.2f}")
    print("phm times include reading the ~20 MB CSV and process start; torch times are the training loop only.")


if __name__ == "__main__":
    main()
