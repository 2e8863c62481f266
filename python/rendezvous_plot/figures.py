"""The paper's figures (Figs. 4/9, 5/10, 6/11, 7/12) and three added ones.

Every builder takes a loaded Run and returns a matplotlib Figure (Agg canvas, no
pyplot state). Artists carry a `gid` so tests can find them:

  traj:<name>            trajectory line of a robot (after the first event when there is one)
  traj_before:<name>     dashed part before the first event (Experiment 2)
  start:<name> end:<name> markers; edge:<i>-<j> final-time graph edges
  total_distance, flag, active_edges, V, V_distance, V_kinetic, V_estimation
  speed:<name>, theta_hat:<name>:<param>, theta:<name>:<param>, tau<k>:<name>, u<k>:<name>
  event:<k>              vertical dashed line of summary.json events[k]
"""
import math

import matplotlib
matplotlib.use("Agg")
import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.transforms import blended_transform_factory  # noqa: E402

PAPER_FIGURES = ("trajectories", "total_distance", "linear_velocity", "rendezvous_flag")
ADDED_FIGURES = ("lyapunov", "theta_hat", "control_inputs")
ALL_FIGURES = PAPER_FIGURES + ADDED_FIGURES

CAPTIONS = {
    "trajectories": "Head-point trajectories (paper Figs. 4 and 9): start o, end x, "
                    "graph edges at the final time as thin lines.",
    "total_distance": "Total neighbour distance sum over edges |q_i - q_j| (paper Figs. 5 and 10).",
    "linear_velocity": "Linear velocity v_i (paper Figs. 6 and 11); speed |qd_i| for models "
                       "without a heading.",
    "rendezvous_flag": "Rendezvous flag Delta of (23) (paper Figs. 7 and 12) and the number of "
                       "edges longer than delta.",
    "lyapunov": "Lyapunov function V of (7) and its three parts.",
    "theta_hat": "Parameter estimates theta_hat_i (solid) against the true theta_i (dashed, "
                 "same colour).",
    "control_inputs": "Generalized force tau_i of law (4) and, where it differs, the native "
                      "plant input u_i.",
}

PARAM_UNITS = {"m": "kg", "I/l^2": "kg"}


def robot_color(i):
    cycle = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    return cycle[i % len(cycle)]


def _new_figure(w=6.4, h=4.0):
    fig = Figure(figsize=(w, h), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _finite(a):
    a = np.array(a, dtype=float, copy=True)
    a[~np.isfinite(a)] = np.nan
    return a


def mark_events(ax, run, label=True):
    """Vertical dashed line at every summary.json event, labelled 'relocate <name>'."""
    trans = blended_transform_factory(ax.transData, ax.transAxes)
    for k, ev in enumerate(run.events):
        ax.axvline(ev.time, color="0.25", ls="--", lw=0.9, gid="event:%d" % k,
                   label="_nolegend_", zorder=1)
        if label:
            ax.text(ev.time, 0.97, " " + ev.label + " ", transform=trans, ha="right",
                    va="top", rotation=90, fontsize=7, color="0.25",
                    gid="event_label:%d" % k)


def _time_axes(ax, run):
    ax.set_xlabel("time t [s]")
    ax.grid(True, lw=0.3, alpha=0.6)
    t = run.t
    if len(t) > 1:
        ax.set_xlim(t[0], t[-1])


def _robot_legend(ax, ncol=None, **kw):
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, fontsize=7, ncol=ncol or min(3, len(labels)), **kw)


def _position_labels(run):
    if run.all_arms:
        return "q1 [rad]", "q2 [rad]"
    if run.any_arm:
        return "q_0 [m or rad]", "q_1 [m or rad]"
    return "x [m]", "y [m]"


def fig_trajectories(run):
    fig = _new_figure(6.0, 5.6)
    ax = fig.add_subplot()
    title = "Head-point trajectories"
    if run.all_arms:
        title = "Joint-space trajectories"
    if run.dofs == 1:
        # 1-D robots: position against time
        for r in run.robots:
            ax.plot(r.t, _finite(r.q[:, 0]), color=robot_color(r.index), lw=1.2,
                    label=r.name, gid="traj:%s" % r.name)
        mark_events(ax, run)
        _time_axes(ax, run)
        ax.set_ylabel("q [m]")
        ax.set_title(title + " (1-D: position against time)\n" + run.title, fontsize=9)
        _robot_legend(ax)
        return fig
    if run.dofs >= 3:
        title += " (x-y projection of %d-D positions)" % run.dofs
    t_split = run.events[0].time if run.events else None
    finals = {}
    for r in run.robots:
        c = robot_color(r.index)
        q = _finite(r.q[:, :2])
        if t_split is not None:
            before = r.t < t_split
            after = ~before
            if before.any():
                ax.plot(q[before, 0], q[before, 1], color=c, lw=1.0, ls="--",
                        label="_nolegend_", gid="traj_before:%s" % r.name)
            if after.any():
                ax.plot(q[after, 0], q[after, 1], color=c, lw=1.3, label=r.name,
                        gid="traj:%s" % r.name)
                k = np.argmax(after)
                ax.plot([q[k, 0]], [q[k, 1]], ls="none", marker="s", mfc="none", mec=c, ms=6,
                        label="_nolegend_", gid="after_event:%s" % r.name)
        else:
            ax.plot(q[:, 0], q[:, 1], color=c, lw=1.3, label=r.name, gid="traj:%s" % r.name)
        ax.plot([q[0, 0]], [q[0, 1]], ls="none", marker="o", mfc="none", mec=c, ms=7,
                label="_nolegend_", gid="start:%s" % r.name)
        ax.plot([q[-1, 0]], [q[-1, 1]], ls="none", marker="x", color=c, ms=7, mew=1.5,
                label="_nolegend_", gid="end:%s" % r.name)
        finals[r.index] = q[-1]
    for i, j, _w in run.edges:
        if i in finals and j in finals:
            ax.plot([finals[i][0], finals[j][0]], [finals[i][1], finals[j][1]], color="0.45",
                    lw=0.6, zorder=0, label="_nolegend_", gid="edge:%d-%d" % (i, j))
    ax.set_aspect("equal", adjustable="datalim")
    xl, yl = _position_labels(run)
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    ax.grid(True, lw=0.3, alpha=0.6)
    sub = "o start, x end, thin grey: graph edges at t = %.3g s" % run.t[-1]
    if t_split is not None:
        sub += "\ndashed: before %s at t = %.3g s, solid after (square: position after it)" % (
            run.events[0].label, t_split)
    ax.set_title("%s\n%s\n%s" % (title, run.title, sub), fontsize=8)
    _robot_legend(ax, loc="best")
    return fig


def fig_total_distance(run):
    fig = _new_figure()
    ax = fig.add_subplot()
    ax.plot(run.t, _finite(run.ts["total_distance_m"]), color="C0", lw=1.4,
            label="sum over edges |q_i - q_j|", gid="total_distance")
    if run.delta is not None and run.edges:
        ax.axhline(len(run.edges) * run.delta, color="0.5", ls=":", lw=1.0,
                   label="|E| delta = %d x %.3g m" % (len(run.edges), run.delta),
                   gid="edges_times_delta")
    mark_events(ax, run)
    _time_axes(ax, run)
    unit = "rad" if run.all_arms else ("m or rad" if run.any_arm else "m")
    ax.set_ylabel("total neighbour distance [%s]" % unit)
    ax.set_ylim(bottom=0)
    ax.set_title("Total neighbour distance\n" + run.title, fontsize=9)
    ax.legend(fontsize=7)
    return fig


def fig_linear_velocity(run):
    fig = _new_figure()
    ax = fig.add_subplot()
    uni = [r.is_unicycle and r.v is not None for r in run.robots]
    for r, is_v in zip(run.robots, uni):
        y = r.v if is_v else r.speed
        label = r.name if (all(uni) or not any(uni) or is_v) else r.name + " (speed |qd|)"
        ax.plot(r.t, _finite(y), color=robot_color(r.index), lw=1.1, label=label,
                gid="speed:%s" % r.name)
    mark_events(ax, run)
    _time_axes(ax, run)
    if all(uni):
        ax.set_ylabel("linear velocity v_i [m/s]")
        title = "Linear velocities"
    elif not any(uni):
        unit = "rad/s" if run.all_arms else ("m/s or rad/s" if run.any_arm else "m/s")
        ax.set_ylabel("speed |qd_i| [%s]" % unit)
        title = "Speeds |qd_i| (no heading in these models, so no linear velocity v_i)"
    else:
        ax.set_ylabel("v_i or speed |qd_i| [m/s or rad/s]")
        title = "Linear velocity v_i (unicycles) and speed |qd_i| (others)"
    ax.axhline(0, color="0.6", lw=0.5, label="_nolegend_")
    ax.set_title(title + "\n" + run.title, fontsize=9)
    _robot_legend(ax)
    return fig


def fig_rendezvous_flag(run):
    fig = _new_figure(6.4, 4.4)
    ax, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    ax.step(run.t, _finite(run.ts["rendezvous_flag"]), where="post", color="C2", lw=1.5,
            label="Delta", gid="flag")
    ax.set_ylim(-0.1, 1.15)
    ax.set_yticks([0, 1])
    ax.set_ylabel("Delta (0/1)")
    mark_events(ax, run)
    rt = run.summary.get("rendezvous_time_s")
    if isinstance(rt, (int, float)):
        ax.plot([rt], [1], ls="none", marker="v", color="C2", ms=6, label="first Delta = 1: "
                "t = %.4g s" % rt, gid="rendezvous_time")
    ax.legend(fontsize=7, loc="center right")
    ax.grid(True, lw=0.3, alpha=0.6)
    d = " (delta = %.3g m)" % run.delta if run.delta is not None else ""
    ax.set_title("Rendezvous flag Delta of (23)%s\n%s" % (d, run.title), fontsize=9)
    if "active_edges" in run.ts:
        ax2.step(run.t, _finite(run.ts["active_edges"]), where="post", color="C1", lw=1.0,
                 gid="active_edges")
    ax2.set_ylabel("edges > delta\n[count]", fontsize=8)
    ax2.set_ylim(bottom=-0.3)
    mark_events(ax2, run, label=False)
    _time_axes(ax2, run)
    return fig


def fig_lyapunov(run, scale="auto"):
    """scale: 'linear', 'log', or 'auto' (log when every plotted value is > 0 and the
    range of V spans more than two decades)."""
    fig = _new_figure()
    ax = fig.add_subplot()
    parts = [("V", "V (7)", "k", 1.6), ("V_distance", "distance part", "C0", 1.0),
             ("V_kinetic", "kinetic part 1/2 s^T M s", "C1", 1.0),
             ("V_estimation", "estimation part 1/2 gamma^-1 |theta error|^2", "C2", 1.0)]
    plotted = []
    for col, label, c, lw in parts:
        if col in run.ts:
            y = _finite(run.ts[col])
            ax.plot(run.t, y, color=c, lw=lw, label=label, gid=col)
            plotted.append(y)
    use_log = False
    if scale == "log":
        use_log = True
    elif scale == "auto" and plotted:
        allv = np.concatenate([p[np.isfinite(p)] for p in plotted])
        v = run.ts.get("V")
        if allv.size and np.all(allv > 0) and v is not None:
            vf = v[np.isfinite(v)]
            use_log = vf.size > 0 and vf.max() / vf.min() > 100
    if use_log:
        ax.set_yscale("log")
    mark_events(ax, run)
    _time_axes(ax, run)
    ax.set_ylabel("V [J-like]  (log scale)" if use_log else "V [J-like]")
    note = ""
    if run.summary.get("lyapunov_nonincreasing_without_switch") is False:
        note = " (V increased over a step without an edge switch)"
    ax.set_title("Lyapunov function%s\n%s" % (note, run.title), fontsize=9)
    ax.legend(fontsize=7)
    return fig


def _param_order(run):
    names = []
    for r in run.robots:
        for p in r.param_names:
            if p not in names:
                names.append(p)
    return names


def fig_theta_hat(run):
    names = _param_order(run)
    n = max(1, len(names))
    fig = _new_figure(6.4, 1.2 + 2.0 * n)
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    for ax, p in zip(axes, names):
        for r in run.robots:
            if p not in r.param_names:
                continue
            k = r.param_names.index(p)
            c = robot_color(r.index)
            if k < r.theta_hat.shape[1]:
                ax.plot(r.t, _finite(r.theta_hat[:, k]), color=c, lw=1.1, label=r.name,
                        gid="theta_hat:%s:%s" % (r.name, p))
            if k < len(r.theta_true):
                ax.axhline(r.theta_true[k], color=c, ls="--", lw=0.9, label="_nolegend_",
                           gid="theta:%s:%s" % (r.name, p))
        unit = PARAM_UNITS.get(p)
        ax.set_ylabel("%s [%s]" % (p, unit) if unit else p, fontsize=8)
        mark_events(ax, run, label=(ax is axes[0]))
        ax.grid(True, lw=0.3, alpha=0.6)
    _time_axes(axes[-1], run)
    axes[0].set_title("Parameter estimates theta_hat_i (solid) and true theta_i (dashed)\n"
                      + run.title, fontsize=9)
    _robot_legend(axes[0], loc="upper right")
    return fig


def fig_control_inputs(run):
    D = max((r.tau.shape[1] for r in run.robots), default=0)
    U = max((r.u.shape[1] for r in run.robots), default=0)
    show_u = False
    for r in run.robots:
        if r.u.shape != r.tau.shape or not np.allclose(r.u, r.tau, equal_nan=True):
            show_u = True
    rows = [("tau", k) for k in range(D)] + ([("u", k) for k in range(U)] if show_u else [])
    n = max(1, len(rows))
    fig = _new_figure(6.4, 1.2 + 1.7 * n)
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    for ax, (kind, k) in zip(axes, rows):
        for r in run.robots:
            a = r.tau if kind == "tau" else r.u
            if k < a.shape[1]:
                ax.plot(r.t, _finite(a[:, k]), color=robot_color(r.index), lw=0.9,
                        label=r.name, gid="%s%d:%s" % (kind, k, r.name))
        if kind == "tau":
            unit = "N m" if run.all_arms else ("N" if not run.any_arm else "N or N m")
            ax.set_ylabel("tau_%d [%s]" % (k, unit), fontsize=8)
        elif all(r.is_unicycle for r in run.robots):
            ax.set_ylabel(["u_0 force [N]", "u_1 torque [N m]"][k] if k < 2 else "u_%d" % k,
                          fontsize=8)
        else:
            ax.set_ylabel("u_%d (native)" % k, fontsize=8)
        mark_events(ax, run, label=(ax is axes[0]))
        ax.grid(True, lw=0.3, alpha=0.6)
    _time_axes(axes[-1], run)
    axes[0].set_title("Control inputs (tau of law (4)%s)\n%s"
                      % (", u applied to the plant" if show_u else "", run.title), fontsize=9)
    _robot_legend(axes[0], loc="upper right")
    return fig


BUILDERS = {
    "trajectories": fig_trajectories,
    "total_distance": fig_total_distance,
    "linear_velocity": fig_linear_velocity,
    "rendezvous_flag": fig_rendezvous_flag,
    "lyapunov": fig_lyapunov,
    "theta_hat": fig_theta_hat,
    "control_inputs": fig_control_inputs,
}


def build_figures(run, names=ALL_FIGURES, lyapunov_scale="auto"):
    """{name: Figure} for the requested figure names, in order."""
    out = {}
    for name in names:
        if name == "lyapunov":
            out[name] = fig_lyapunov(run, scale=lyapunov_scale)
        else:
            out[name] = BUILDERS[name](run)
    return out


def save_figures(figs, outdir, formats=("png", "svg"), dpi=150):
    """Write every figure as outdir/<name>.<fmt>; returns {name: {fmt: path}}."""
    import os
    paths = {}
    for name, fig in figs.items():
        paths[name] = {}
        for fmt in formats:
            p = os.path.join(outdir, "%s.%s" % (name, fmt))
            kw = {"dpi": dpi} if fmt == "png" else {}
            fig.savefig(p, format=fmt, **kw)
            paths[name][fmt] = p
    return paths


__all__ = ["build_figures", "save_figures", "mark_events", "robot_color", "ALL_FIGURES",
           "PAPER_FIGURES", "ADDED_FIGURES", "CAPTIONS", "math"]
