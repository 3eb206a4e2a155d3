#!/usr/bin/env python3
"""Side-by-side timing of the paper pipeline after simulation: phm vs the Python stack.

The Python side is what a PHM engineer would otherwise glue together: NumPy features,
scikit-learn GaussianMixture with BIC over K = 1..8 (5 restarts), a NumPy FFT Morlet CWT
(L1 normalised, 8 voices/octave, 2-400 Hz) pooled into per-window frames, and a PyTorch
LSTM (hidden 32, sigmoid head, MSE, Adam 1e-3, batch 32, <= 60 epochs with early stopping,
gradient clipping 1.0). It reads the very signals phm simulated (signals.csv written by
`phm reproduce`), so both sides process identical inputs.

usage: /usr/bin/python3 bench/peers/reproduce_peer.py [bench_binary_unused] PHM_TOOL [--config FILE]
Run with /usr/bin/python3 (Debian's numpy, scipy, sklearn, torch).
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np


def features(x, window, hop):
    n = (len(x) - window) // hop + 1
    idx = np.arange(window)[None, :] + hop * np.arange(n)[:, None]
    w = x[idx]
    mean = w.mean(axis=1)
    rms = np.sqrt((w * w).mean(axis=1))
    std = w.std(axis=1)
    var = w.var(axis=1)
    mx, mn = w.max(axis=1), w.min(axis=1)
    crest = np.abs(w).max(axis=1) / rms
    return np.column_stack([mean, rms, std, var, mx - mn, mx, mn, crest])


def morlet_frames(x, fs, fmin, fmax, voices, w0, window, hop):
    n = len(x)
    octaves = np.log2(fmax / fmin)
    count = int(np.floor(octaves * voices + 1e-9)) + 1
    freqs = fmin * 2.0 ** (np.arange(count) / voices)
    scales = w0 / (2 * np.pi * freqs)  # seconds
    npad = 1 << int(np.ceil(np.log2(2 * n)))
    xh = np.fft.fft(x - x.mean(), npad)
    omega = 2 * np.pi * np.fft.fftfreq(npad, d=1.0 / fs)
    nw = (n - window) // hop + 1
    frames = np.empty((nw, count))
    for j, s in enumerate(scales):
        psi = np.where(omega > 0, 2.0 * np.exp(-0.5 * (s * omega - w0) ** 2), 0.0)
        w = np.abs(np.fft.ifft(xh * psi)[:n])
        lw = np.log1p(w)
        frames[:, j] = lw[: nw * hop].reshape(nw, hop)[:, :window].mean(axis=1) if hop == window else \
            np.array([lw[i * hop:i * hop + window].mean() for i in range(nw)])
    return frames


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bench", nargs="?")
    ap.add_argument("phm", nargs="?", default="build/dev/bin/phm")
    ap.add_argument("--config", default="examples/configs/paper.json")
    ap.add_argument("--patience", type=int, default=None)
    args = ap.parse_args()

    out = tempfile.mkdtemp(prefix="phm_reproduce_peer_")
    t0 = time.perf_counter()
    subprocess.run([args.phm, "reproduce", "--config", args.config, "--out", out, "--quiet"], check=True)
    phm_wall = time.perf_counter() - t0
    with open(os.path.join(out, "timings.json")) as f:
        phm_t = json.load(f)
    with open(args.config) as f:
        cfg = json.load(f)
    lcfg = cfg.get("lstm", {})
    patience = args.patience if args.patience is not None else lcfg.get("patience", 10)

    # --- load the signals phm simulated --------------------------------------------------
    modes, alpha = {}, {}
    with open(os.path.join(out, "signals.csv")) as f:
        r = csv.DictReader(f)
        for row in r:
            alpha.setdefault(row["mode"], []).append(float(row["alpha"]))
    names = list(alpha.keys())
    healthy = [m for m in names if m in ("M0", "M1", "M2")]
    sig = {m: np.asarray(v) for m, v in alpha.items()}
    py = {}

    # --- §4 features -----------------------------------------------------------------------
    t = time.perf_counter()
    F = {m: features(sig[m], 100, 100) for m in names}
    py["features"] = time.perf_counter() - t

    # --- §5 GMM with BIC -------------------------------------------------------------------
    from sklearn.mixture import GaussianMixture
    t = time.perf_counter()
    XH = np.vstack([F[m] for m in healthy])
    mu, sd = XH.mean(axis=0), XH.std(axis=0)
    Z = {m: (F[m] - mu) / sd for m in names}
    ZH = (XH - mu) / sd
    best, best_bic = None, np.inf
    for k in range(1, 9):
        g = GaussianMixture(k, covariance_type="full", n_init=5, reg_covar=1e-6, random_state=42).fit(ZH)
        b = g.bic(ZH)
        if b < best_bic:
            best, best_bic = g, b
    hi = {m: -best.score_samples(Z[m]) for m in names}
    hih = np.concatenate([hi[m] for m in healthy])
    HH, sH = np.median(hih), hih.std()
    HF = HH + 7 * sH
    rul = {m: np.clip(1 - (hi[m] - HH) / (HF - HH), 0, 1) for m in names}
    py["gmm_health"] = time.perf_counter() - t

    # --- §6 CWT frames ---------------------------------------------------------------------
    t = time.perf_counter()
    fr = {m: morlet_frames(sig[m], 1000.0, 2.0, 400.0, 8, 6.0, 100, 100) for m in names}
    py["cwt"] = time.perf_counter() - t

    # --- §6 LSTM ---------------------------------------------------------------------------
    import torch
    torch.manual_seed(42)
    t = time.perf_counter()
    L = 10
    tr, va, te = [], [], []
    for m in names:
        f, y = fr[m], rul[m]
        seqs = [(f[i:i + L], np.median(y[i:i + L])) for i in range(len(f) - L + 1)]
        n_train = int(np.floor(0.7 * len(seqs)))
        n_val = int(np.floor(0.15 * n_train))
        tr += seqs[:n_train - n_val]
        va += seqs[n_train - n_val:n_train]
        te += seqs[n_train:]
    def tens(s):
        return (torch.tensor(np.stack([a for a, _ in s]), dtype=torch.float32),
                torch.tensor([b for _, b in s], dtype=torch.float32)[:, None])
    Xtr, ytr = tens(tr); Xva, yva = tens(va); Xte, yte = tens(te)

    class Net(torch.nn.Module):
        def __init__(self, f):
            super().__init__()
            self.lstm = torch.nn.LSTM(f, 32, batch_first=True)
            self.head = torch.nn.Linear(32, 1)
        def forward(self, x):
            h, _ = self.lstm(x)
            return torch.sigmoid(self.head(h[:, -1]))
    net = Net(Xtr.shape[2])
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    g = torch.Generator().manual_seed(42)
    best_val, best_state, wait, epochs = np.inf, None, 0, 0
    for epoch in range(60):
        epochs += 1
        perm = torch.randperm(len(Xtr), generator=g)
        for i in range(0, len(Xtr), 32):
            b = perm[i:i + 32]
            opt.zero_grad()
            loss = torch.nn.functional.mse_loss(net(Xtr[b]), ytr[b])
            loss.backward()
            torch.nn.utils.clip_grad_norm_(net.parameters(), 1.0)
            opt.step()
        with torch.no_grad():
            v = torch.nn.functional.mse_loss(net(Xva), yva).item()
        if v < best_val:
            best_val, wait = v, 0
            best_state = {k: x.clone() for k, x in net.state_dict().items()}
        else:
            wait += 1
            if wait >= patience:
                break
    net.load_state_dict(best_state)
    with torch.no_grad():
        p = net(Xte)
    rmse = float(torch.sqrt(((p - yte) ** 2).mean()))
    mae = float((p - yte).abs().mean())
    py["lstm"] = time.perf_counter() - t

    stages = ["features", "gmm_health", "cwt", "lstm"]
    phm_stage = {k: float(phm_t.get(k, float("nan"))) for k in stages}
    print(f"{'stage':<12}{'python [s]':>12}{'phm [s]':>10}{'ratio':>8}")
    for k in stages:
        print(f"{k:<12}{py[k]:>12.3f}{phm_stage[k]:>10.3f}{py[k] / phm_stage[k]:>8.1f}")
    tp, tq = sum(py.values()), sum(phm_stage.values())
    print(f"{'total':<12}{tp:>12.3f}{tq:>10.3f}{tp / tq:>8.1f}")
    print(f"phm reproduce wall time (all stages incl. simulation, figures, report): {phm_wall:.3f} s")
    print(f"python: K = {best.n_components}, LSTM epochs = {epochs}, test RMSE = {rmse:.4f}, MAE = {mae:.4f}")
    print(f"phm:    K = {phm_t.get('gmm_components')}, LSTM epochs = {phm_t.get('lstm_epochs')}, "
          f"test RMSE = {phm_t.get('test_rmse')}, MAE = {phm_t.get('test_mae')}")


if __name__ == "__main__":
    sys.exit(main())
