"""Fixture of `phm gmm fit --standardize` reloaded by the library (tests/health/cli_model_reload_test.cpp,
tests/cli/reloaded_fixtures.cmake).

    /usr/bin/python3 make_gmm_standardize.py PATH/TO/phm

writes feat.csv (60 rows, three features on very different scales: rms ~3, peak ~200, kurt ~-1 with
spread 0.01, so a fit without the z-scoring would differ), runs
    phm gmm fit --in feat.csv --components 2 --standardize --seed 3 --quiet --out model.json
    phm gmm score --model model.json --in feat.csv --quiet --out score.csv
and writes nll_scipy.json: the per-row NLL computed by SciPy from the model file's own fields
(z = (x - mean_) / scale_, then -logsumexp_k(log w_k + multivariate_normal(means_k, covariances_k).logpdf(z))),
independent of phm's evaluation code.
"""
import json
import subprocess
import sys

import numpy as np
from scipy.special import logsumexp
from scipy.stats import multivariate_normal

phm = sys.argv[1]
rng = np.random.default_rng(5)
n = 60
a = rng.normal(3.0, 0.5, n)
b = 200 + 40 * rng.normal(size=n) + 10 * a
c = rng.normal(-1, 0.01, n)
with open('feat.csv', 'w') as f:
    f.write('rms,peak,kurt\n')
    for i in range(n):
        f.write(f'{a[i]!r},{b[i]!r},{c[i]!r}\n')
subprocess.run([phm, 'gmm', 'fit', '--in', 'feat.csv', '--components', '2', '--standardize', '--seed', '3',
                '--quiet', '--out', 'model.json'], check=True)
subprocess.run([phm, 'gmm', 'score', '--model', 'model.json', '--in', 'feat.csv', '--quiet', '--out', 'score.csv'],
               check=True)
d = json.load(open('model.json'))
X = np.loadtxt('feat.csv', delimiter=',', skiprows=1)
s = d['standardizer']
Z = (X - np.array(s['mean_'])) / np.array(s['scale_'])
g = d['gmm']
lp = np.stack([np.log(w) + multivariate_normal(m, np.array(cov)).logpdf(Z)
               for w, m, cov in zip(g['weights_'], g['means_'], g['covariances_'])], axis=1)
with open('nll_scipy.json', 'w') as f:
    json.dump({'source': 'make_gmm_standardize.py (SciPy from the fields of model.json)',
               'nll': [float(v) for v in -logsumexp(lp, axis=1)]}, f, indent=1)
    f.write('\n')
