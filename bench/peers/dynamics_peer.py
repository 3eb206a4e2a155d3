"""Peer comparison for phm::dynamics: the same drivetrain in SciPy (solve_ivp with events).

/usr/bin/python3 bench/peers/dynamics_peer.py BENCH_BINARY [PHM_CLI]

The SciPy model (tests/data/dynamics/msl_drivetrain.py, written independently from the model
equations) restarts solve_ivp at every friction event (terminal event functions) and at every
trapezoid corner, exactly like phm. Both use a Dormand-Prince 5(4) pair (SciPy RK45, odeint
runge_kutta_dopri5) at rtol 1e-8, atol 1e-10, max_step 1e-3 s. Equal accuracy is checked, not
assumed: both solutions of M9 over 0..4 s are compared with the DOP853 rtol 1e-12 reference of
tests/data/dynamics/m9_reference.csv. To stay within a minute, SciPy runs M0 and M9 for the full
20 s; its time for the ten-mode scenario is extrapolated from those two (the modes differ by a
few per cent in step count). phm's time comes from its Google Benchmark binary (one thread).
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "data", "dynamics"))
from msl_drivetrain import PAPER_MODES, Drivetrain, simulate  # noqa: E402

RTOL, ATOL, MAX_STEP = 1e-8, 1e-10, 1e-3


def scipy_mode(name, duration):
    _, tau, kind, amp = next(m for m in PAPER_MODES if m[0] == name)
    start = time.perf_counter()
    t, X, alpha, events = simulate(Drivetrain(tau, kind, amp), duration, 1000.0, RTOL, ATOL, MAX_STEP, "RK45")
    return time.perf_counter() - start, t, alpha, events


def phm_bench(binary):
    out = subprocess.run([binary, "--benchmark_format=json", "--benchmark_min_time=0.3",
                          "--benchmark_filter=BM_reference_scenario/1/|BM_mode/0/8/|BM_mode/9/8/"],
                         check=True, capture_output=True, text=True).stdout
    res = {}
    for b in json.loads(out)["benchmarks"]:
        scale = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}[b["time_unit"]]
        res[b["name"]] = b["real_time"] * scale
    return res


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    binary = sys.argv[1]
    cli = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(os.path.dirname(binary)), "bin", "phm")

    # Accuracy at these settings, against the tight DOP853 reference.
    ref = np.loadtxt(os.path.join(ROOT, "tests", "data", "dynamics", "m9_reference.csv"), delimiter=",", skiprows=1)
    _, t4, a4, _ = scipy_mode("M9", 4.0)
    scipy_err = np.max(np.abs(a4[::10] - ref[:, 3]))
    phm_err = float("nan")
    if os.path.exists(cli):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "m9.csv")
            subprocess.run([cli, "simulate", "--mode", "M9", "--duration", "4", "--transient", "0", "--noise", "0",
                            "--out", path, "-q"], check=True)
            sim = np.loadtxt(path, delimiter=",", skiprows=1, usecols=(0, 3))
            phm_err = np.max(np.abs(sim[::10, 1] - ref[:, 3]))

    scipy_times = {}
    for name in ("M0", "M9"):
        scipy_times[name], _, _, _ = scipy_mode(name, 20.0)
    phm = phm_bench(binary)
    scipy_all = 5 * (scipy_times["M0"] + scipy_times["M9"])

    rows = [("M0, 20 s at 1 kHz", scipy_times["M0"], phm["BM_mode/0/8/real_time"]),
            ("M9, 20 s at 1 kHz", scipy_times["M9"], phm["BM_mode/9/8/real_time"]),
            ("10 modes x 20 s (SciPy extrapolated)", scipy_all, phm["BM_reference_scenario/1/real_time"])]
    print("accuracy of alpha vs DOP853 rtol 1e-12 (M9, 0-4 s): max |d alpha| SciPy RK45 %.2e, phm %.2e rad/s^2"
          % (scipy_err, phm_err))
    print("%-40s %12s %12s %10s %16s" % ("case", "peer [s]", "phm [s]", "ratio", "phm sim-s/s"))
    for case, peer, ours in rows:
        sim_seconds = 200.0 if case.startswith("10") else 20.0
        print("%-40s %12.4f %12.4f %9.0fx %16.0f" % (case, peer, ours, peer / ours, sim_seconds / ours))


if __name__ == "__main__":
    main()
