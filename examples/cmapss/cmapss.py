#!/usr/bin/python3
"""NASA C-MAPSS turbofan (FD001) through the phm long-table path (docs/cmapss.md).

  cmapss.py convert --data DIR --out DIR      train_FD001.txt, test_FD001.txt, RUL_FD001.txt ->
                                              train.csv, test.csv (unit, cycle, op1..op3, s1..s21),
                                              test_truth.csv (unit, true_rul)
  cmapss.py score --pred rul.csv --truth test_truth.csv [--constant C]
                                              RMSE, MAE, PHM08 score (sum), 90 % coverage, and the
                                              same for the constant guess C (chosen on training cuts)
  cmapss.py constant --train train.csv --cuts N --seed S
                                              the constant-guess baseline chosen on the training units
                                              only: the mean true RUL of N random cuts per unit
                                              at life fractions uniform in [0.3, 0.9] (the RMSE-optimal constant)

The data files are the ones published by NASA's Prognostics Center of Excellence (Saxena et al.
2008, "Damage propagation modeling for aircraft engine run-to-failure simulation"); they are not part
of the repository. Nothing here knows about turbofans: the columns are numbered, not named.
"""
import argparse
import csv
import math
import sys

import numpy as np

SETTINGS = ["op1", "op2", "op3"]
SENSORS = [f"s{i}" for i in range(1, 22)]


def read_raw(path):
    rows = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if parts:
                rows.append([float(p) for p in parts])
    table = np.array(rows)
    if table.shape[1] != 26:
        sys.exit(f"cmapss.py: {path}: expected 26 columns, found {table.shape[1]}")
    return table


def write_long(path, table):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["unit", "cycle"] + SETTINGS + SENSORS)
        for r in table:
            w.writerow([f"u{int(r[0]):03d}", int(r[1])] + [repr(float(v)) for v in r[2:]])


def convert(args):
    train = read_raw(f"{args.data}/train_FD001.txt")
    test = read_raw(f"{args.data}/test_FD001.txt")
    truth = [int(float(x)) for x in open(f"{args.data}/RUL_FD001.txt").read().split()]
    write_long(f"{args.out}/train.csv", train)
    write_long(f"{args.out}/test.csv", test)
    units = sorted(set(int(u) for u in test[:, 0]))
    if len(units) != len(truth):
        sys.exit(f"cmapss.py: {len(units)} test units but {len(truth)} true RULs")
    with open(f"{args.out}/test_truth.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["unit", "true_rul"])
        for u, r in zip(units, truth):
            w.writerow([f"u{u:03d}", r])
    print(f"train: {len(set(train[:, 0]))} units, {len(train)} rows; test: {len(units)} units, {len(test)} rows")


def phm08(d):
    """PHM08 challenge score s = exp(-d/13) - 1 (early, d < 0), exp(d/10) - 1 (late); summed."""
    return float(np.sum(np.where(d < 0, np.exp(-d / 13.0) - 1.0, np.exp(d / 10.0) - 1.0)))


def metrics(pred, truth, lower=None, upper=None):
    d = pred - truth
    out = {"rmse": math.sqrt(float(np.mean(d * d))), "mae": float(np.mean(np.abs(d))),
           "bias": float(np.mean(d)), "phm08": phm08(d)}
    if lower is not None:
        out["coverage"] = float(np.mean((truth >= lower) & (truth <= upper)))
    return out


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def score(args):
    truth = {r["unit"]: float(r["true_rul"]) for r in read_csv(args.truth)}
    pred = read_csv(args.pred)
    if set(truth) != {r["unit"] for r in pred}:
        sys.exit("cmapss.py: the prediction and truth files list different units")
    y = np.array([truth[r["unit"]] for r in pred])
    p = np.array([float(r["rul"]) for r in pred])
    lo = np.array([float(r["rul_lower"]) for r in pred])
    hi = np.array([float(r["rul_upper"]) for r in pred])
    m = metrics(p, y, lo, hi)
    print(f"units {len(y)}  RMSE {m['rmse']:.2f}  MAE {m['mae']:.2f}  bias {m['bias']:+.2f}  "
          f"PHM08 {m['phm08']:.1f}  coverage {m['coverage']:.2f}")
    statuses = {}
    for r in pred:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    print("statuses", statuses)
    if args.constant is not None:
        c = metrics(np.full_like(y, args.constant), y)
        print(f"constant {args.constant:.1f}: RMSE {c['rmse']:.2f}  MAE {c['mae']:.2f}  PHM08 {c['phm08']:.1f}")


def constant(args):
    rng = np.random.default_rng(args.seed)
    lives = {}
    for r in read_csv(args.train):
        lives[r["unit"]] = max(lives.get(r["unit"], 0.0), float(r["cycle"]))
    ruls = []
    for life in lives.values():
        cut = rng.uniform(0.3, 0.9, size=args.cuts) * life  # the cuts of --loo-random-cuts
        ruls.extend(life - cut)
    print(f"{float(np.mean(ruls)):.1f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("convert")
    c.add_argument("--data", required=True)
    c.add_argument("--out", required=True)
    s = sub.add_parser("score")
    s.add_argument("--pred", required=True)
    s.add_argument("--truth", required=True)
    s.add_argument("--constant", type=float)
    k = sub.add_parser("constant")
    k.add_argument("--train", required=True)
    k.add_argument("--cuts", type=int, default=10)
    k.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    {"convert": convert, "score": score, "constant": constant}[args.cmd](args)


if __name__ == "__main__":
    main()
