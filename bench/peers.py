"""Peer baselines: the closed loop of the project written the way a researcher would
write it without the project, for bench/compare.py.

Same closed loop as rendezvous::Simulator (src/sim/simulator.cpp), for a team of
unicycles (Section IV, (9)-(12), (20), law (21) = (4)-(5) with NOTES items 1-5):

    q   = p_o + l [cos phi, sin phi]                       (11)
    qd  = [c v - l s w, s v + l c w]                       (12)
    g_ij = (q_j - q_i)/|q_j - q_i| if |q_j - q_i| > delta else 0     (22)
    gd_ij = (I - g g^T)(qd_j - qd_i)/|q_j - q_i| (0 when inactive)   (NOTES 3)
    qd_r = sum_j a_ij g_ij, qdd_r = sum_j a_ij gd_ij, s = qd - qd_r  (5)
    tau = -k_c s + qd_r + Y(qdd_r, qd_r) theta_hat, theta_hat' = -gamma Y^T s   (4)
    u = J^{-T} tau,  x' = [v c, v s, w, u1/m, u2/I]        (9)-(10), NOTES 5

* numpy_rk4: vectorised numpy, hand-written classical RK4, edge modes frozen within a
  step and re-evaluated after it, steps clipped to the 50 Hz output grid exactly as the
  project does (so the step sequence is the same).
* scipy_ivp: the same right-hand side under scipy.integrate.solve_ivp (RK45). solve_ivp
  cannot freeze modes per step, so the modes are evaluated inside the right-hand side
  (the discontinuous ODE itself); with max_step = h it stays within O(h) of the
  project's trajectory, which compare.py checks.

Debian's python3-numpy and python3-scipy: run with /usr/bin/python3.
"""
import numpy as np


class Team:
    def __init__(self, initial, edges, delta, l=0.1, m=1.0, inertia=0.5 * 0.07 ** 2,
                 k_c=5.0, gamma=0.5):
        x0 = np.asarray(initial, dtype=float)  # (N, 7): x_o, y_o, phi, v, omega, th0, th1
        self.n = x0.shape[0]
        self.y0 = x0.reshape(-1).copy()
        e = np.asarray(edges, dtype=int)
        self.I, self.J = e[:, 0], e[:, 1]
        self.a = np.ones(len(e))
        self.delta, self.l, self.m, self.inertia = delta, l, m, inertia
        self.k_c, self.gamma = k_c, gamma

    def kin(self, Y):
        phi, v, w = Y[:, 2], Y[:, 3], Y[:, 4]
        c, s = np.cos(phi), np.sin(phi)
        l = self.l
        q = np.stack([Y[:, 0] + l * c, Y[:, 1] + l * s], axis=1)
        qd = np.stack([c * v - l * s * w, s * v + l * c * w], axis=1)
        return q, qd, c, s

    def modes(self, y):
        q, _, _, _ = self.kin(y.reshape(self.n, 7))
        d = q[self.J] - q[self.I]
        return np.sqrt((d * d).sum(axis=1)) > self.delta

    def rhs(self, y, active=None):
        Y = y.reshape(self.n, 7)
        q, qd, c, s = self.kin(Y)
        d = q[self.J] - q[self.I]
        dist = np.sqrt((d * d).sum(axis=1))
        if active is None:
            active = dist > self.delta
        on = active.astype(float)
        dn = np.where(active, dist, 1.0)
        g = d / dn[:, None]
        rel = qd[self.J] - qd[self.I]
        gd = (rel - g * (g * rel).sum(axis=1)[:, None]) / dn[:, None]
        ag = (self.a * on)[:, None] * g
        agd = (self.a * on)[:, None] * gd
        n = self.n
        qr = np.empty((n, 2))
        qdr = np.empty((n, 2))
        for k in range(2):
            qr[:, k] = np.bincount(self.I, ag[:, k], n) - np.bincount(self.J, ag[:, k], n)
            qdr[:, k] = np.bincount(self.I, agd[:, k], n) - np.bincount(self.J, agd[:, k], n)
        w = Y[:, 4]
        sv = qd - qr
        e1 = qdr[:, 0] + qr[:, 1] * w
        e2 = qdr[:, 1] - qr[:, 0] * w
        Y00 = e1 * c * c + e2 * s * c
        Y01 = e1 * s * s - e2 * s * c
        Y10 = e1 * s * c + e2 * s * s
        Y11 = -e1 * s * c + e2 * c * c
        t0, t1 = Y[:, 5], Y[:, 6]
        tau0 = (-self.k_c * sv[:, 0] + qr[:, 0]) + (Y00 * t0 + Y01 * t1)
        tau1 = (-self.k_c * sv[:, 1] + qr[:, 1]) + (Y10 * t0 + Y11 * t1)
        th0d = -self.gamma * (Y00 * sv[:, 0] + Y10 * sv[:, 1])
        th1d = -self.gamma * (Y01 * sv[:, 0] + Y11 * sv[:, 1])
        u0 = c * tau0 + s * tau1
        u1 = self.l * (-s * tau0 + c * tau1)
        out = np.stack([Y[:, 3] * c, Y[:, 3] * s, w, u0 / self.m, u1 / self.inertia,
                        th0d, th1d], axis=1)
        return out.reshape(-1)

    def spread(self, y):
        q, _, _, _ = self.kin(y.reshape(self.n, 7))
        d = q[:, None, :] - q[None, :, :]
        return float(np.sqrt((d * d).sum(axis=2)).max())


def numpy_rk4(team, duration, h, out_rate, sample_times=()):
    """Returns (final y, {t: y}, rendezvous time, steps)."""
    y = team.y0.copy()
    modes = team.modes(y)
    t, next_out, steps = 0.0, 1, 0
    period = 1.0 / out_rate
    rdv = 0.0 if not modes.any() else None
    samples, want = {}, sorted(sample_times)
    while t < duration:
        boundary = min(duration, next_out * period)
        step = h
        if t + step >= boundary - 1e-12 * max(1.0, abs(boundary)):
            step = boundary - t
            to_boundary = True
        else:
            to_boundary = False
        k1 = team.rhs(y, modes)
        k2 = team.rhs(y + 0.5 * step * k1, modes)
        k3 = team.rhs(y + 0.5 * step * k2, modes)
        k4 = team.rhs(y + step * k3, modes)
        y = y + (step / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        t = boundary if to_boundary else t + step
        steps += 1
        modes = team.modes(y)
        if rdv is None and not modes.any():
            rdv = t
        if to_boundary:
            while next_out * period <= t + 1e-12:
                next_out += 1
            for ts in want:
                if abs(ts - t) < 1e-9:
                    samples[ts] = y.copy()
    return y, samples, rdv, steps


def scipy_ivp(team, duration, sample_times=(), **kw):
    """solve_ivp(RK45) on the discontinuous right-hand side. Returns (final y,
    {t: y}, solution object)."""
    from scipy.integrate import solve_ivp
    t_eval = sorted(set(list(sample_times) + [duration]))
    sol = solve_ivp(lambda t, y: team.rhs(y), (0.0, duration), team.y0, method="RK45",
                    t_eval=t_eval, **kw)
    samples = {ts: sol.y[:, k] for k, ts in enumerate(sol.t)}
    return sol.y[:, -1], samples, sol
