"""Fixture of `phm lstm train --standardize` / `phm lstm predict` (tests/lstm/cli_predict_reload_test.cpp,
tests/cli/reloaded_fixtures.cmake).

    /usr/bin/python3 make_cli_standardize.py PATH/TO/phm

writes seq.csv (8 sequences of 5 steps, features f1 ~ 100 and f2 ~ 0.01: very different scales, so
predicting without the stored standardizer gives other numbers), then runs
    phm lstm train --in seq.csv --epochs 3 --hidden 3 --standardize --seed 1 --quiet --out weights.json
    phm lstm predict --weights weights.json --in seq.csv --quiet --out pred.csv
"""
import subprocess
import sys

import numpy as np

phm = sys.argv[1]
rng = np.random.default_rng(18)
with open('seq.csv', 'w') as f:
    f.write('sequence,target,f1,f2\n')
    for s in range(8):
        target = s / 8
        for _ in range(5):
            f.write(f'{s},{target!r},{100 + 20 * target + rng.normal()!r},{0.01 * (1 - target) + 1e-3 * rng.normal()!r}\n')
subprocess.run([phm, 'lstm', 'train', '--in', 'seq.csv', '--epochs', '3', '--hidden', '3', '--standardize', '--seed', '1',
                '--quiet', '--out', 'weights.json'], check=True)
subprocess.run([phm, 'lstm', 'predict', '--weights', 'weights.json', '--in', 'seq.csv', '--quiet', '--out', 'pred.csv'],
               check=True)
