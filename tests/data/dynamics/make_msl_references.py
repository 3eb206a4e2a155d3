#!/usr/bin/python3
"""Independent references for the MSL Rotational examples (tests/dynamics/msl_examples_test.cpp).

Written separately from the C++ library: the models are reduced by hand where that is easy
(First, FirstGrounded, ElasticBearing, Backlash: explicit ODEs), and the friction models use a
small stick/slip simulator of its own here (numpy Lagrange multipliers, SciPy solve_ivp DOP853 at
rtol 1e-11 with terminal events located by SciPy, integration split at every input kink).
Each model writes msl_<Name>.csv with t and the compared signals on a coarse grid.

    /usr/bin/python3 tests/data/dynamics/make_msl_references.py
"""
import math
import os

import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
RTOL, ATOL = 1e-11, 1e-12


def write(name, t, columns):
    path = os.path.join(HERE, f"msl_{name}.csv")
    names = list(columns)
    with open(path, "w") as f:
        f.write(",".join(["t"] + names) + "\n")
        for k in range(len(t)):
            f.write(",".join(f"{v:.12g}" for v in [t[k]] + [columns[n][k] for n in names]) + "\n")


def smooth_ode(name, rhs, x0, t_end, dt, outputs, kinks=()):
    grid = np.round(np.arange(0, t_end + dt / 2, dt), 12)
    pieces = [0.0] + [k for k in kinks if 0 < k < t_end] + [t_end]
    x = np.array(x0, float)
    samples = {}
    for a, b in zip(pieces[:-1], pieces[1:]):
        sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=RTOL, atol=ATOL, dense_output=True, max_step=1e-3)
        for tk in grid[(grid >= a) & (grid <= b)]:
            samples[tk] = sol.sol(tk)
        x = sol.y[:, -1]
    xs = np.array([samples[tk] for tk in grid])
    write(name, grid, {n: f(xs) for n, f in outputs.items()})


# ---- First / FirstGrounded: gear reduced onto inertia2 (Jeq = J2 + ratio² J1) ---------------
def first():
    j1, j2, j3, ratio, c, d = 0.1, 2.0, 2.0, 10.0, 1e4, 10.0
    jeq = j2 + ratio**2 * j1

    def rhs(t, x):
        p2, w2, p3, w3 = x
        tau = 10 * math.sin(2 * math.pi * 5 * t)
        spring = c * (p3 - p2)
        return [w2, (ratio * tau + spring - d * w2) / jeq, w3, -spring / j3]

    for name in ("First", "FirstGrounded"):
        smooth_ode(name, rhs, [0, 0, 0, 0], 1.0, 0.005, {"inertia2.w": lambda x: x[:, 1], "inertia3.w": lambda x: x[:, 3]})


# ---- ElasticBearing: φ_b = φ_h + (φ_s − φ_h)/3 (massless gear output), Lagrange by hand ------
def elastic_bearing():
    js, jh, jl, c1, c2, d2 = 1.0, 5.0, 50.0, 1e3, 1e5, 5.0

    def rhs(t, x):
        ps, ws, ph, wh, pl, wl = x
        tau = 100 * min(max(t / 5, 0), 1)
        pb = ph + (ps - ph) / 3
        s = c1 * (pl - pb)
        return [ws, (tau + s / 3) / js, wh, (-c2 * ph - d2 * wh + 2 * s / 3) / jh, wl, -s / jl]

    smooth_ode("ElasticBearing", rhs, [0] * 6, 10.0, 0.02,
               {"housing.w": lambda x: x[:, 3], "shaft.w": lambda x: x[:, 1], "load.w": lambda x: x[:, 5]}, kinks=(5.0,))


# ---- Backlash: two independent 1-DOF oscillators ---------------------------------------------
def backlash():
    j, c, d, b = 5.0, 20e3, 50.0, math.pi / 4

    def rhs(t, x):
        p1, w1, p2, w2 = x
        sd = c * p1 + d * w1                 # flange_a fixed, φ_rel = φ1: torque −tau on inertia1
        if p2 > b / 2:
            eb = max(c * (p2 - b / 2) + d * w2, 0.0)
        elif p2 < -b / 2:
            eb = min(c * (p2 + b / 2) + d * w2, 0.0)
        else:
            eb = 0.0
        return [w1, -sd / j, w2, -eb / j]

    smooth_ode("Backlash", rhs, [math.pi / 2, 0, math.pi / 2, 0], 1.0, 0.002,
               {"inertia1.w": lambda x: x[:, 1], "inertia2.w": lambda x: x[:, 3]})


# ---- A small stick/slip simulator for the friction examples ------------------------------------
class Hybrid:
    """Nodes with inertia J (0 allowed), force function f(t, phi, w), constraint rows (permanent),
    friction elements dict(p, q, one_way, slide(t, |w|), limit(t)); ω_rel = ω_p − ω_q, p/q = None
    for the housing."""

    def __init__(self, J, force, rows, frictions, kinks):
        self.J, self.force, self.rows, self.fr, self.kinks = np.array(J, float), force, rows, frictions, kinks
        self.n = len(J)

    def crow(self, i):
        r = np.zeros(self.n)
        if self.fr[i]["p"] is not None:
            r[self.fr[i]["p"]] += 1
        if self.fr[i]["q"] is not None:
            r[self.fr[i]["q"]] -= 1
        return r

    def solve(self, t, x, modes):
        n = self.n
        phi, w = x[:n], x[n:]
        f = np.array(self.force(t, phi, w), float)
        G = [np.array(r, float) for r in self.rows]
        locked = []
        for i, m in enumerate(modes):
            c = self.crow(i)
            wr = c @ w
            if m == 0:
                G.append(c)
                locked.append(i)
            else:
                tau = m * self.fr[i]["slide"](t, abs(wr))
                f -= c * tau
        m = len(G)
        K = np.zeros((n + m, n + m))
        K[:n, :n] = np.diag(self.J)
        for k, g in enumerate(G):
            K[n + k, :n] = g
            K[:n, n + k] = g
        y = np.linalg.solve(K, np.concatenate([f, np.zeros(m)]))
        lam = {i: y[n + len(self.rows) + k] for k, i in enumerate(locked)}
        return y[:n], lam, K

    def guard(self, i, t, x, modes):
        w = x[self.n:]
        if modes[i] != 0:
            return modes[i] * (self.crow(i) @ w)
        lam = self.solve(t, x, modes)[1][i]
        lim = self.fr[i]["limit"](t) + 1e-10  # a 1e-10 N·m margin: rounding of λ = 0 is not a breakaway
        return lim - lam if self.fr[i]["one_way"] else lim - abs(lam)

    def project(self, t, x, modes):
        n = self.n
        _, _, K = self.solve(t, x, modes)
        G = K[n:, :n]
        dw = np.linalg.solve(K, np.concatenate([np.zeros(n), -G @ x[n:]]))[:n]
        x = x.copy()
        x[n:] += dw
        return x

    def settle(self, t, x, modes):
        for _ in range(20):
            changed = False
            for i in range(len(modes)):
                if modes[i] != 0:
                    continue
                g = self.guard(i, t, x, modes)
                # a guard at 0 that decreases at once (zero breakaway torque): immediate breakaway
                g_ahead = self.guard(i, t + 1e-9, x, modes) if g == 0 else g
                if g < 0 or g_ahead < 0:
                    lam = self.solve(t + (1e-9 if g >= 0 else 0), x, modes)[1][i]
                    modes[i] = 1 if (self.fr[i]["one_way"] or lam > 0) else -1
                    changed = True
                    break
            if not changed:
                return

    def run(self, x0, t_end, grid):
        n, x, t = self.n, np.array(x0, float), 0.0
        modes = []
        for i in range(len(self.fr)):
            wr = self.crow(i) @ x[n:]
            modes.append(0 if wr == 0 else int(np.sign(wr)))
        x = self.project(0, x, modes)
        self.settle(0.0, x, modes)
        out = {}
        stops = sorted(set([k for k in self.kinks if 0 < k < t_end] + [t_end]))
        while t < t_end - 1e-14:
            t_stop = min(s for s in stops if s > t + 1e-14)
            events = []
            for i in range(len(modes)):
                ev = (lambda i: lambda s, y: self.guard(i, s, y, modes))(i)
                ev.terminal, ev.direction = True, -1
                events.append(ev)
            rhs = lambda s, y: np.concatenate([y[n:], self.solve(s, y, modes)[0]])
            sol = solve_ivp(rhs, (t, t_stop), x, method="DOP853", rtol=RTOL, atol=ATOL, dense_output=True,
                            events=events, max_step=1e-3)
            t_new = sol.t[-1]
            for tk in grid[(grid >= t) & (grid <= t_new)]:
                if tk not in out or tk < t_new:
                    out[tk] = (sol.sol(tk), list(modes))
            x = sol.y[:, -1]
            hit = [i for i, te in enumerate(sol.t_events) if len(te) > 0]
            t = t_new
            if hit and sol.status == 1:
                i = hit[0]
                if modes[i] != 0:  # sliding element reached ω_rel = 0: lock it (settle decides)
                    modes[i] = 0
                    x = self.project(t, x, modes)
                else:  # locked element reached its breakaway torque: slide in the torque's direction
                    lam = self.solve(t, x, modes)[1][i]
                    modes[i] = 1 if (self.fr[i]["one_way"] or lam > 0) else -1
            self.settle(t, x, modes)
        return out


def table(mu):
    return lambda t, w: mu


def run_hybrid(name, model, x0, t_end, dt, outputs):
    grid = np.round(np.arange(0, t_end + dt / 2, dt), 12)
    out = model.run(x0, t_end, grid)
    ts = sorted(out)
    cols = {k: [] for k in outputs}
    for tk in ts:
        xk, modes = out[tk]
        for k, fn in outputs.items():
            cols[k].append(fn(tk, xk, modes))
    write(name, np.array(ts), cols)


def coupled_clutches():
    fn1 = lambda t: max(math.sin(2 * math.pi * 0.2 * t + math.pi / 2), 0.0)
    fn2 = lambda t: 1.0 if t >= 0.4 else 0.0
    fn3 = lambda t: 1.0 if t >= 0.9 else 0.0

    def clutch(p, q, fn):
        return dict(p=p, q=q, one_way=False, slide=lambda t, w: 0.5 * 20 * fn(t), limit=lambda t: 1.1 * 0.5 * 20 * fn(t))

    force = lambda t, phi, w: [10 * math.sin(2 * math.pi * 5 * t), 0, 0, 0]
    model = Hybrid([1, 1, 1, 1], force, [], [clutch(1, 0, fn1), clutch(2, 1, fn2), clutch(3, 2, fn3)], [0.4, 0.9])
    run_hybrid("CoupledClutches", model, [0, 0, 0, 0, 10, 0, 0, 0], 1.5, 0.005,
               {f"J{i + 1}.w": (lambda i: lambda t, x, m: x[4 + i])(i) for i in range(4)})


def friction():
    # nodes: 0 inertia3 (J 1), 1 inertia2 (0.05), 2 inertia1 + brake (1)
    def force(t, phi, w):
        tau = 200 * math.sin(100 * t) if t < 0.5 else 0.0
        sd = 160 * (phi[2] - phi[1]) + 1 * (w[2] - w[1])
        return [tau, sd, -sd]

    clutch = dict(p=1, q=0, one_way=False, slide=lambda t, w: 80.0, limit=lambda t: 80.0)
    brake = dict(p=2, q=None, one_way=False, slide=lambda t, w: 800.0 if t >= 0.5 else 0.0,
                 limit=lambda t: 800.0 if t >= 0.5 else 0.0)
    model = Hybrid([1, 0.05, 1], force, [], [clutch, brake], [0.5])
    run_hybrid("Friction", model, [0, 0, 0, 100, 90, 90], 3.0, 0.01,
               {"inertia1.w": lambda t, x, m: x[5], "inertia2.w": lambda t, x, m: x[4], "inertia3.w": lambda t, x, m: x[3]})


def one_way_clutch():
    def u(t):
        if t < 0.3:
            return 0.0
        return 1.0 if ((t - 0.3) % 1.3) < 0.65 else 0.0

    low = 1e-4 * 0.5 * 3
    owc = dict(p=1, q=0, one_way=True, slide=lambda t, w: 0.5 * 3 * u(t),
               limit=lambda t: 25 * 0.5 * 3 * u(t) if u(t) > 0 else low)
    force = lambda t, phi, w: [10 * math.sin(2 * math.pi * 3 * t), 0]
    model = Hybrid([1, 1], force, [], [owc], [0.3, 0.95, 1.6])
    run_hybrid("OneWayClutch", model, [0, 0, -0.5, 0], 2.0, 0.005,
               {"inertiaIn.w": lambda t, x, m: x[2], "inertiaOut.w": lambda t, x, m: x[3]})


def simple_gear_shift():
    # nodes: 0 sun + engine (J 1), 1 ring (massless), 2 carrier + load (J 10)
    r = 1.5
    ramp = lambda t: min(max((t - 2) / 0.1, 0), 1)

    def force(t, phi, w):
        return [20.0 if t >= 0.5 else 0.0, 0, -20 * (w[2] / 10.471975511966) ** 2]

    clutch = dict(p=1, q=0, one_way=False, slide=lambda t, w: 0.5 * 2 * 100 * ramp(t), limit=lambda t: 0.5 * 2 * 100 * ramp(t))
    brake = dict(p=1, q=None, one_way=False, slide=lambda t, w: 0.5 * 2 * 100 * (1 - ramp(t)),
                 limit=lambda t: 0.5 * 2 * 100 * (1 - ramp(t)))
    model = Hybrid([1, 0, 10], force, [[1, r, -(1 + r)]], [clutch, brake], [0.5, 2.0, 2.1])
    # Up to the shift only: after t = 2 s the test checks the locked phase against its closed form
    # (engine and load turn together, (J_e + J_l) ω̇ = 20 − 20 (ω/ω_n)²), which this simple
    # simulator does not reproduce with the massless ring (it misses the clutch's locking).
    run_hybrid("SimpleGearShift", model, [0] * 6, 2.0, 0.02,
               {"engine.w": lambda t, x, m: x[3], "load.w": lambda t, x, m: x[5]})


def test_friction():
    # nodes: 0 inertia (bearing), 1 inertia1 (brake), 2 inertia2, 3 inertia3, 4 inertia4, 5 inertia5
    s = lambda t: 10 * math.sin(2 * math.pi * t)
    fn = lambda t: 100.0 if t >= 0.5 else 0.0
    force = lambda t, phi, w: [s(t), s(t), s(t), 0, s(t), 0]
    bearing = dict(p=0, q=None, one_way=False, slide=lambda t, w: 1.0, limit=lambda t: 1.0)
    brake = dict(p=1, q=None, one_way=False, slide=lambda t, w: 0.5 * fn(t), limit=lambda t: 0.5 * fn(t))
    clutch = dict(p=3, q=2, one_way=False, slide=lambda t, w: 0.5 * fn(t), limit=lambda t: 0.5 * fn(t))
    owc = dict(p=4, q=5, one_way=True, slide=lambda t, w: 0.5 * fn(t),
               limit=lambda t: 0.5 * fn(t) * (1 + 1e-4) if fn(t) > 0 else 1e-4 * 0.5)
    model = Hybrid([1] * 6, force, [], [bearing, brake, clutch, owc], [0.5])
    run_hybrid("TestFriction", model, [0] * 12, 1.1, 0.005,
               {f"inertia{'' if i == 0 else i}.w": (lambda i: lambda t, x, m: x[6 + i])(i) for i in range(6)})


def lossy_gear_demo1():
    """LossyGearDemo1 reduced by hand to the speed w1 of Inertia1 (w2 = w1 / i, support fixed).

    Rolling with law  tau_a - tau_loss = k*tau_a  (k = eta1 when flange_a drives, 1/eta2 when
    flange_b drives; no bearing friction), the torque tau_a into the gear solves
        J1 w1' = tau_d - tau_a,   J2 w1'/i = load + i*k*tau_a
    so tau_a = (J2 tau_d / (i J1) - load) / (i k + J2 / (i J1)). Stuck: w1' = 0, tau_a = tau_d,
    flange_b.tau = load, tau_loss = tau_a + flange_b.tau / i; rolling starts forward when tau_loss
    > tauLossMax(tau_a) and backward when tau_loss < tauLossMin(tau_a) (MSL LossyGear).
    """
    j1, j2, i, eta = 1.0, 1.5, 2.0, 0.5
    drive = lambda t: 10 * math.sin(2 * math.pi * t)
    load = lambda t: -10 + 5 * min(t / 2, 1.0)

    def tau_a_of(t, k):
        return (j2 * drive(t) / (i * j1) - load(t)) / (i * k + j2 / (i * j1))

    def law(mode, a_drives):
        return eta if a_drives else 1 / eta

    def side_ok(mode, a_drives, ta):  # forward: a drives iff tau_a >= 0; backward: iff tau_a < 0
        return (ta >= 0) == a_drives if mode > 0 else (ta < 0) == a_drives

    def pick_side(t, mode):
        for a_drives in (True, False):
            if side_ok(mode, a_drives, tau_a_of(t, law(mode, a_drives))):
                return a_drives
        return True

    def stuck_loss(t):
        ta = drive(t)
        return ta, ta + load(t) / i

    def loss_max(ta):
        return (1 - eta) * ta if ta > 0 else (1 - 1 / eta) * ta

    def loss_min(ta):
        return (1 - 1 / eta) * ta if ta > 0 else (1 - eta) * ta

    t_end, dt = 0.5, 0.005
    grid = np.round(np.arange(0, t_end + dt / 2, dt), 12)
    out = {}
    t, w1, mode, a_drives = 0.0, 0.0, 0, True
    while t < t_end - 1e-15:
        if mode == 0:
            ta, loss = stuck_loss(t)
            if loss > loss_max(ta):
                mode = 1
            elif loss < loss_min(ta):
                mode = -1
            if mode != 0:
                a_drives = pick_side(t, mode)
                continue

            def g_break(s, y):
                ta, loss = stuck_loss(s)
                return min(loss_max(ta) - loss, loss - loss_min(ta))
            g_break.terminal, g_break.direction = True, -1
            sol = solve_ivp(lambda s, y: [0.0], (t, t_end), [w1], method="DOP853", rtol=RTOL, atol=ATOL,
                            dense_output=True, events=g_break, max_step=1e-3)
        else:
            k = law(mode, a_drives)

            def rhs(s, y):
                return [(drive(s) - tau_a_of(s, k)) / j1]

            def g_stop(s, y):
                return y[0] * mode
            g_stop.terminal, g_stop.direction = True, -1

            def g_side(s, y):
                ta = tau_a_of(s, k)
                sign = 1 if mode > 0 else -1
                return sign * ta if a_drives else -sign * ta
            g_side.terminal, g_side.direction = True, -1
            sol = solve_ivp(rhs, (t, t_end), [w1], method="DOP853", rtol=RTOL, atol=ATOL, dense_output=True,
                            events=[g_stop, g_side], max_step=1e-3)
        t1 = sol.t[-1]
        for tk in grid[(grid >= t) & (grid <= t1)]:
            if tk < t1 or sol.status == 0:
                out[tk] = (sol.sol(tk)[0], mode, a_drives)
        w1 = sol.y[0, -1]
        if sol.status == 1:
            if mode == 0:
                ta, loss = stuck_loss(t1)
                # the nearer violated bound decides (the root lies within 1e-12 s of the crossing)
                mode, w1 = (1 if loss - loss_max(ta) > loss_min(ta) - loss else -1), 0.0
                a_drives = pick_side(t1, mode)
            elif len(sol.t_events[0]) > 0 and (len(sol.t_events[1]) == 0 or sol.t_events[0][0] <= sol.t_events[1][0]):
                mode, w1 = 0, 0.0
            else:
                a_drives = not a_drives
        t = t1
        if sol.status == 0:
            break
    ts = sorted(out)

    def loss_at(tk, w, m, a):
        if m == 0:
            return stuck_loss(tk)[1]
        ta = tau_a_of(tk, law(m, a))
        return ta - law(m, a) * ta

    write("LossyGearDemo1", np.array(ts), {
        "Inertia1.w": [out[tk][0] for tk in ts],
        "Inertia2.w": [out[tk][0] / i for tk in ts],
        "gear.tau_loss": [loss_at(tk, *out[tk]) for tk in ts],
    })


if __name__ == "__main__":
    first()
    elastic_bearing()
    backlash()
    coupled_clutches()
    friction()
    one_way_clutch()
    simple_gear_shift()
    test_friction()
    lossy_gear_demo1()
