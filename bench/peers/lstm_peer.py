#!/usr/bin/python3
"""PyTorch nn.LSTM (CPU) vs phm::lstm on identical sizes: one training epoch and inference.

Usage: /usr/bin/python3 bench/peers/lstm_peer.py build/bench/bench_lstm
Sizes (bench/lstm.cpp): 1024 sequences of 10 frames of 64 features, batch 32, one LSTM layer
with hidden 32 or 128, dense(1) + sigmoid, MSE, Adam(lr=1e-3), clip_grad_norm_(1.0), float32.
The peer is timed with torch.set_num_threads(1) and with all threads; phm is single-threaded.
Times are medians of repeated runs (min 1 s per case); ratio = peer time / phm time (> 1: phm faster).
"""
import json
import os
import subprocess
import sys
import time

import torch
from torch import nn

N, T, F, B = 1024, 10, 64, 32


class Net(nn.Module):
    def __init__(self, h):
        super().__init__()
        self.lstm = nn.LSTM(F, h, batch_first=True)
        self.head = nn.Linear(h, 1)

    def forward(self, x):
        _, (h_n, _) = self.lstm(x)
        return torch.sigmoid(self.head(h_n[-1])).squeeze(1)


def median_time(fn, min_seconds=1.0, min_runs=3):
    times = []
    start = time.perf_counter()
    while len(times) < min_runs or time.perf_counter() - start < min_seconds:
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    times.sort()
    return times[len(times) // 2]


def peer_times(h, threads):
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    x = torch.randn(N, T, F)
    y = torch.rand(N)
    net = Net(h)
    state = {k: v.clone() for k, v in net.state_dict().items()}

    def epoch():
        net.load_state_dict(state)
        opt = torch.optim.Adam(net.parameters(), lr=1e-3)
        perm = torch.randperm(N)
        for i in range(0, N, B):
            idx = perm[i:i + B]
            opt.zero_grad()
            loss = nn.functional.mse_loss(net(x[idx]), y[idx])
            loss.backward()
            torch.nn.utils.clip_grad_norm_(net.parameters(), 1.0)
            opt.step()

    def infer():
        with torch.no_grad():
            for i in range(0, N, B):
                net(x[i:i + B])

    return median_time(epoch), median_time(infer)


def phm_times(binary):
    out = subprocess.run([binary, "--benchmark_format=json", "--benchmark_min_time=1",
                          "--benchmark_filter=<float>"], check=True, capture_output=True, text=True).stdout
    res = {}
    for b in json.loads(out)["benchmarks"]:
        scale = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}[b["time_unit"]]
        res[b["name"]] = b["real_time"] * scale
    return res


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: lstm_peer.py path/to/bench_lstm")
    phm = phm_times(sys.argv[1])
    all_threads = os.cpu_count() or 1
    print(f"torch {torch.__version__}, {all_threads} hardware threads; times per pass over {N} sequences")
    print(f"{'case':34s} {'peer [ms]':>10s} {'phm [ms]':>10s} {'ratio':>7s}")
    for h in (32, 128):
        for threads in (1, all_threads):
            train_t, infer_t = peer_times(h, threads)
            for name, peer, ours in (("train epoch", train_t, phm[f"BM_TrainEpoch<float>/{h}"]),
                                     ("inference", infer_t, phm[f"BM_Predict<float>/{h}"])):
                case = f"{name} H={h} torch threads={threads}"
                print(f"{case:34s} {peer * 1e3:10.2f} {ours * 1e3:10.2f} {peer / ours:7.2f}")


if __name__ == "__main__":
    main()
