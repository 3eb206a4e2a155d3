"""Independent SciPy implementation of the phm::dynamics drivetrain (MSL semantics).

Used (1) by generate_reference.py to produce the reference CSVs of the C++ tests and
(2) by bench/peers/dynamics_peer.py as the timing peer. Written from the model equations
in docs/dynamics.md, not from the C++ code: solve_ivp with terminal events for the friction
state machine, integration restarted at every trapezoid corner and at the disturbance start.
Run with /usr/bin/python3 (numpy, scipy).
"""
import math

import numpy as np
from scipy.integrate import solve_ivp

FORWARD, STUCK, BACKWARD = 1, 0, -1

# Table 2 of the paper: (name, bearing tau [N m], disturbance kind, constant amplitude [N m])
PAPER_MODES = [
    ("M0", 0.030, "none", 0.0), ("M1", 0.033, "none", 0.0), ("M2", 0.036, "none", 0.0),
    ("M3", 0.039, "none", 0.0), ("M4", 0.042, "none", 0.0), ("M5", 0.036, "constant", 0.004),
    ("M6", 0.039, "constant", 0.006), ("M7", 0.042, "exp_growth", 0.0),
    ("M8", 0.050, "exp_growth", 0.0), ("M9", 0.060, "exp_growth", 0.0),
]


class Drivetrain:
    """Jm -> BearingFriction (Coulomb tau_b, peak 1) -> spring-damper -> JL <- disturbance."""

    def __init__(self, tau_b, kind="none", amplitude=0.0, Jm=8e-4, JL=2e-2, c=50.0, d=0.02, fd=10.0,
                 A0=0.002, k=0.161, t0=3.0):
        self.tau_b, self.kind, self.amplitude = tau_b, kind, amplitude
        self.Jm, self.JL, self.c, self.d, self.fd = Jm, JL, c, d, fd
        self.A0, self.k, self.t0 = A0, k, t0
        # MSL Trapezoid: period 0.4, rising 0.05, width 0.15, falling 0.05, amplitude 0.25, offset -0.125
        self.period, self.rising, self.width, self.falling = 0.4, 0.05, 0.15, 0.05
        self.amp_drive, self.offset = 0.25, -0.125

    def drive(self, t):
        n = math.floor(t / self.period)
        tau = t - n * self.period
        r, w, f = self.rising, self.width, self.falling
        if tau < r:
            return self.offset + self.amp_drive * tau / r
        if tau < r + w:
            return self.offset + self.amp_drive
        if tau < r + w + f:
            return self.offset + self.amp_drive * (r + w + f - tau) / f
        return self.offset

    def amplitude_at(self, t):
        if self.kind == "constant":
            return self.amplitude
        if self.kind == "exp_growth":
            return 0.0 if t < self.t0 else self.A0 * math.exp(self.k * (t - self.t0))
        return 0.0

    def disturbance(self, t):
        return self.amplitude_at(t) * math.sin(2 * math.pi * self.fd * t)

    def kinks(self, t_end):
        ks = set()
        n = 0
        while n * self.period <= t_end:
            for c in (0.0, self.rising, self.rising + self.width, self.rising + self.width + self.falling):
                tk = n * self.period + c
                if 0 < tk < t_end:
                    ks.add(tk)
            n += 1
        if self.kind == "exp_growth" and 0 < self.t0 < t_end:
            ks.add(self.t0)
        return sorted(ks)

    def forces(self, t, x, mode):
        pm, wm, pl, wl = x
        spring = self.c * (pm - pl) + self.d * (wm - wl)
        drive = self.drive(t)
        dist = self.disturbance(t)
        holding = drive - spring
        if mode == FORWARD:
            fr = self.tau_b
        elif mode == BACKWARD:
            fr = -self.tau_b
        else:
            fr = holding
        acc_m = 0.0 if mode == STUCK else (holding - fr) / self.Jm
        acc_l = (spring + dist) / self.JL
        return acc_m, acc_l, holding

    def rhs(self, t, x, mode):
        acc_m, acc_l, _ = self.forces(t, x, mode)
        return [0.0 if mode == STUCK else x[1], acc_m, x[3], acc_l]

    def decide(self, t, x):
        sa = self.forces(t, x, STUCK)[2]
        if sa > self.tau_b:
            return FORWARD
        if sa < -self.tau_b:
            return BACKWARD
        return STUCK


def simulate(model, duration, fs, rtol=1e-8, atol=1e-10, max_step=1e-3, method="RK45"):
    """Samples t_k = k/fs, k < round(duration*fs). Returns (t, X[4,n], alpha, events)."""
    n = int(round(duration * fs))
    grid = np.arange(n) / fs
    t_end = grid[-1]
    stops = model.kinks(t_end) + [t_end]
    x = np.zeros(4)
    t = 0.0
    mode = model.decide(0.0, x)
    out_t, out_x, out_mode, events = [], [], [], []
    k = 0
    for stop in stops:
        while t < stop:
            if mode == FORWARD:
                ev = lambda s, y, m: y[1]
            elif mode == BACKWARD:
                ev = lambda s, y, m: -y[1]
            else:
                ev = lambda s, y, m: model.tau_b - abs(model.forces(s, y, STUCK)[2])
            ev.terminal, ev.direction = True, -1
            sol = solve_ivp(model.rhs, (t, stop), x, method=method, rtol=rtol, atol=atol, max_step=max_step,
                            events=ev, args=(mode,), dense_output=True)
            t_hit = sol.t_events[0][0] if sol.status == 1 else None
            t_seg = t_hit if t_hit is not None else stop
            while k < n and (grid[k] < t_seg or (t_hit is None and grid[k] <= stop)):
                out_t.append(grid[k])
                out_x.append(sol.sol(grid[k]))
                out_mode.append(mode)
                k += 1
            if t_hit is None:
                x = sol.y[:, -1].copy()
                t = stop
                break
            x = sol.y_events[0][0].copy()
            if mode == STUCK:
                new = FORWARD if model.forces(t_hit, x, STUCK)[2] >= 0 else BACKWARD
            else:
                x[1] = 0.0
                new = model.decide(t_hit, x)
            events.append((t_hit, mode, new))
            mode, t = new, t_hit
    X = np.array(out_x).T
    alpha = np.array([model.forces(tt, X[:, i], out_mode[i])[1] for i, tt in enumerate(out_t)])
    return np.array(out_t), X, alpha, events
