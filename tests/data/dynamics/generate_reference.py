"""Generate the SciPy reference of tests/dynamics/reference_test.cpp.

/usr/bin/python3 tests/data/dynamics/generate_reference.py
writes m9_reference.csv (every 10th 1 kHz sample of mode M9 over 0..4 s: t, phi, omega,
alpha of the load and the motor speed) and m9_events.csv (event time, from, to), computed
with DOP853 at rtol 1e-12, atol 1e-14 (far tighter than the C++ defaults).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from msl_drivetrain import Drivetrain, simulate  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
model = Drivetrain(0.060, "exp_growth")
t, X, alpha, events = simulate(model, 4.0, 1000.0, rtol=1e-12, atol=1e-14, max_step=1e-3, method="DOP853")
sel = slice(0, None, 10)
with open(os.path.join(here, "m9_reference.csv"), "w") as f:
    f.write("t,phi,omega,alpha,motor_omega\n")
    for i in range(0, len(t), 10):
        f.write("%.17g,%.17g,%.17g,%.17g,%.17g\n" % (t[i], X[2, i], X[3, i], alpha[i], X[1, i]))
with open(os.path.join(here, "m9_events.csv"), "w") as f:
    f.write("time,from,to\n")
    for te, a, b in events:
        f.write("%.17g,%d,%d\n" % (te, a, b))
print("samples", len(t), "events", len(events))
