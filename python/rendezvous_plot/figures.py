"""The paper's figures (Figs. 4/9, 5/10, 6/11, 7/12) and the added ones.

Every builder takes a loaded Run and a Look (style, titles) and returns a matplotlib
Figure (Agg canvas, no pyplot state). Labels are mathtext ($\\Delta$, $\\hat\\theta_i$,
$\\|p_i - p_j\\|$); a figure has no title unless `titles` is asked for, so that it drops
into a paper as it is. Artists carry a `gid` so tests can find them:

  traj:<name>            trajectory line of a robot (after the first event when there is one)
  traj_before:<name>     dashed part before the first event (Experiment 2)
  start:<name> end:<name> markers; edge:<i>-<j> final-time graph edges
  total_distance, flag, active_edges, V, V_distance, V_kinetic, V_estimation
  speed:<name>, omega:<name>, theta_hat:<name>:<param>, theta:<name>:<param>,
  tau<k>:<name>, u<k>:<name>
  limit:v:+ limit:v:-    the linear speed limit (scenario: model max_linear_speed, or
                         realism.actuation.max_speed), limit:omega:+/- the angular one
  event:<k>, event_label:<k>  vertical dashed line of summary.json events[k] and its label
  collision:<k>          black triangle at the top of a time plot at the first contact onset
                         of summary.json collision_pairs[k] (docs/bodies.md)
  collision_at:<k>       black open star on the trajectories where that pair first touched
"""
import math
import warnings

import matplotlib
matplotlib.use("Agg")
import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.transforms import blended_transform_factory  # noqa: E402

# Only the trajectories ask for loc="best" (their data fill the axes anywhere); the time
# plots put the legend upper right, which costs nothing to place.
warnings.filterwarnings("ignore", message='Creating legend with loc="best" can be slow',
                        category=UserWarning)

PAPER_FIGURES = ("trajectories", "total_distance", "linear_velocity", "rendezvous_flag")
ADDED_FIGURES = ("angular_velocity", "lyapunov", "theta_hat", "control_inputs")
ALL_FIGURES = PAPER_FIGURES + ADDED_FIGURES

# Every style: SVG text stays text (searchable, editable, smaller and faster to write
# than glyph paths), fixed SVG ids so that the same run gives the same file.
# Cost, not looks: every axes has the same light grid, set here so that each tick is
# made with it (ax.grid() afterwards restyles every tick again); a fixed title height
# (1.0, where the automatic placement puts it above axes without top tick labels, as
# all of these are) spares measuring the x axis on every draw.
COMMON_RC = {"svg.fonttype": "none", "svg.hashsalt": "rendezvous_plot", "pdf.fonttype": 42,
             "axes.grid": True, "grid.linewidth": 0.3, "grid.alpha": 0.6, "axes.titley": 1.0}

# --style: rcParams and figure sizes. "paper" fits one column of a two-column paper
# (IEEE: 3.5 in wide), serif text with STIX mathtext at 8 pt.
STYLES = {
    "default": {"rc": {"font.size": 9, "axes.labelsize": 9, "legend.fontsize": 7,
                       "xtick.labelsize": 8, "ytick.labelsize": 8, "mathtext.fontset": "dejavusans"},
                "width": 6.4, "height": 4.0, "square": 5.6, "panel": 1.8, "lw": 1.2,
                "margins": (0.9, 0.15, 0.55, 0.15), "title": 0.45},
    "paper": {"rc": {"font.size": 8, "axes.labelsize": 8, "legend.fontsize": 6,
                     "xtick.labelsize": 7, "ytick.labelsize": 7, "font.family": "serif",
                     "font.serif": ["STIXGeneral", "DejaVu Serif"], "mathtext.fontset": "stix",
                     "axes.linewidth": 0.6, "grid.linewidth": 0.3, "lines.markersize": 4,
                     "xtick.major.width": 0.6, "ytick.major.width": 0.6,
                     "legend.handlelength": 1.5, "legend.borderpad": 0.3,
                     "legend.labelspacing": 0.25},
              "width": 3.5, "height": 2.3, "square": 3.3, "panel": 1.25, "lw": 0.9,
              "margins": (0.62, 0.08, 0.4, 0.08), "title": 0.36},
}


class _Canvas(FigureCanvasAgg):
    """An Agg canvas drawing on one renderer per pixel size and dpi, shared by the
    figures of this process (drawn one after the other): matplotlib caches text extents
    per renderer, so the tick and axis labels the figures have in common are measured
    once, and each pixel buffer is allocated once. A figure's buffer_rgba() is only valid
    until the next figure of its size is drawn."""
    _renderers = {}

    def get_renderer(self, cleared=False):
        w, h = self.figure.bbox.size
        key = (w, h, self.figure.dpi)
        renderer = _Canvas._renderers.get(key)
        if renderer is None:
            renderer = _Canvas._renderers[key] = RendererAgg(w, h, self.figure.dpi)
        elif cleared:
            renderer.clear()
        self.renderer, self._lastKey = renderer, key
        return renderer


class Look:
    """How the figures are drawn: `style` (a STYLES key), `titles`, `lyapunov_scale`,
    and `dpi`, the resolution of the PNG files (figures are built at it, so that what
    is measured while building holds for the PNG)."""

    def __init__(self, style="default", titles=False, lyapunov_scale="auto", dpi=150):
        if style not in STYLES:
            raise ValueError("unknown style %r (choose from %s)" % (style, ", ".join(STYLES)))
        self.style = style
        self.titles = titles
        self.lyapunov_scale = lyapunov_scale
        self.dpi = dpi
        self.s = dict(STYLES[style])
        self.s["rc"] = dict(COMMON_RC, **self.s["rc"])

    def figure(self, height=None, width=None, square=False):
        w = width or self.s["width"]
        h = self.s["square"] if square else (height or self.s["height"])
        fig = Figure(figsize=(w, h), dpi=self.dpi)
        _Canvas(fig)
        return fig

    def place(self, fig):
        """Fixed margins in inches (left, right, bottom, top) for the style's font sizes.
        A layout engine (constrained, tight) measures every tick label two or three
        times per figure, half the drawing time; these margins fit the labels the
        builders make. With titles, room for two title lines on top."""
        left, right, bottom, top = self.s["margins"]
        if self.titles:
            top += self.s["title"]
        w, h = fig.get_size_inches()
        n = len(fig.axes)
        fig.subplots_adjust(left=left / w, right=1 - right / w, bottom=bottom / h,
                            top=1 - top / h, hspace=(0.12 * n) if n > 1 else None)
        return fig

    def title(self, ax, run, text):
        if self.titles:
            ax.set_title("%s\n%s" % (text, run.title), fontsize="medium")


def robot_color(i):
    cycle = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    return cycle[i % len(cycle)]


def _finite(a):
    a = np.array(a, dtype=float, copy=True)
    a[~np.isfinite(a)] = np.nan
    return a


# --- wording that follows the models of the team -------------------------------------

def position_symbol(run):
    """p for head points (unicycles), q otherwise."""
    return "p" if run.robots and all(r.is_unicycle for r in run.robots) else "q"


def position_labels(run):
    if run.all_arms:
        return r"$q_{i,1}$ [rad]", r"$q_{i,2}$ [rad]"
    if run.any_arm:
        return r"$q_{i,1}$ [m or rad]", r"$q_{i,2}$ [m or rad]"
    return r"$x$ [m]", r"$y$ [m]"


def trajectory_noun(run):
    if run.all_arms:
        return "Joint-space trajectories"
    if run.robots and all(r.is_unicycle for r in run.robots):
        return "Head-point trajectories"
    if run.robots and all(r.model == "point_mass" for r in run.robots):
        return "Point-mass trajectories"
    return "Trajectories"


def distance_unit(run):
    return "rad" if run.all_arms else ("m or rad" if run.any_arm else "m")


def caption(name, run):
    """One sentence per figure for report.html, in the team's words."""
    p = position_symbol(run)
    noun = trajectory_noun(run)
    if run.dofs >= 3:
        noun += " (x-y projection)"
    caps = {
        "trajectories": "%s (paper Figs. 4 and 9): start o, end x, graph edges at the final "
                        "time as thin grey lines%s." % (noun, "; dashed before the first event, "
                                                       "solid after it" if run.events else ""),
        "total_distance": "Total neighbour distance, the sum over edges of |%s_i - %s_j| (paper "
                          "Figs. 5 and 10), with |E| delta dotted." % (p, p),
        "linear_velocity": ("Linear velocity v_i (paper Figs. 6 and 11)" if _all_v(run) else
                            "Speed |qd_i| (these models have no heading, so no linear "
                            "velocity v_i)") + "; dashed: the speed limit the scenario states.",
        "angular_velocity": "Angular velocity omega_i of the unicycles; dashed: the turn-rate "
                            "limit the scenario states.",
        "rendezvous_flag": "Rendezvous flag Delta of (23) (paper Figs. 7 and 12) and the number "
                           "of edges longer than delta.",
        "lyapunov": "Lyapunov function V of (7) and its three parts.",
        "theta_hat": "Parameter estimates theta_hat_i (solid) against the true theta_i (dashed, "
                     "same colour).",
        "control_inputs": "Generalized force tau_i of law (4) and, where it differs, the native "
                          "plant input u_i.",
    }
    return caps.get(name, "")


def _all_v(run):
    return bool(run.robots) and all(r.is_unicycle and r.v is not None for r in run.robots)


# --- hardware limits ------------------------------------------------------------------

def speed_limits(run):
    """{"v": (limit, source), "omega": (limit, source)} from the run's scenario.yaml:
    realism.actuation.max_speed / max_turn_rate (enforced) or else the unicycle models'
    max_linear_speed / max_angular_speed (recorded), when every robot states the same."""
    doc = run.scenario_doc or {}
    out = {}
    act = (doc.get("realism") or {}).get("actuation") if isinstance(doc.get("realism"),
                                                                   dict) else None
    act = act if isinstance(act, dict) else {}
    robots = doc.get("robots") if isinstance(doc.get("robots"), list) else []
    for key, a_key, m_key in (("v", "max_speed", "max_linear_speed"),
                              ("omega", "max_turn_rate", "max_angular_speed")):
        if _positive(act.get(a_key)):
            out[key] = (float(act[a_key]), "realism.actuation.%s" % a_key)
            continue
        vals = {float(r["model"][m_key]) for r in robots
                if isinstance(r, dict) and isinstance(r.get("model"), dict)
                and _positive(r["model"].get(m_key))}
        if len(vals) == 1 and robots and all(isinstance(r, dict) and isinstance(
                r.get("model"), dict) and m_key in r["model"] for r in robots):
            out[key] = (vals.pop(), "model %s" % m_key)
    return out


def _positive(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0


def _limit_lines(ax, limit, unit, key, lw):
    value, source = limit
    enforced = source.startswith("realism")
    for sign in (1, -1):
        ax.axhline(sign * value, color="#d62728", ls=(0, (4, 2)), lw=lw * 0.8, zorder=1.5,
                   label=("limit $\\pm$%.3g %s (%s)" % (value, unit, "enforced" if enforced
                                                        else "hardware")) if sign > 0
                   else "_nolegend_", gid="limit:%s:%s" % (key, "+" if sign > 0 else "-"))


# --- shared pieces of the time plots --------------------------------------------------

def mark_events(ax, run, label=True):
    """A vertical dashed line at every summary.json event; its label ('relocate tb3_5')
    sits beside the line at the top of the axes, on the side with room."""
    trans = blended_transform_factory(ax.transData, ax.transAxes)
    t = run.t
    span = (t[0], t[-1]) if len(t) > 1 else (0.0, 1.0)
    for k, ev in enumerate(run.events):
        ax.axvline(ev.time, color="0.25", ls="--", lw=0.8, gid="event:%d" % k,
                   label="_nolegend_", zorder=1)
        if label and span[0] <= ev.time <= span[1]:
            right = (ev.time - span[0]) < 0.7 * (span[1] - span[0])
            ann = ax.annotate(ev.label, xy=(ev.time, 1.0), xycoords=trans,
                        xytext=(2.5 if right else -2.5, -2.5), textcoords="offset points",
                        ha="left" if right else "right", va="top", fontsize="x-small",
                        color="0.2", gid="event_label:%d" % k, annotation_clip=False,
                        zorder=6,  # above a legend that the layout put under it
                        bbox={"boxstyle": "square,pad=0.15", "fc": "white", "ec": "none",
                              "alpha": 0.8})
            ann.set_in_layout(False)  # inside the axes; the layout need not make room


COLLISION_COLOR = "black"  # apart from every robot colour (the end markers are coloured x)


def mark_collisions(ax, run):
    """A black triangle at the top edge of the axes at each colliding pair's first contact
    onset (summary.json collision_pairs); not in the legend, which names the robots."""
    if not run.collisions:
        return
    trans = blended_transform_factory(ax.transData, ax.transAxes)
    for k, c in enumerate(run.collisions):
        ax.plot([c.time], [0.97], transform=trans, ls="none", marker="v", ms=5, mew=0.8,
                color=COLLISION_COLOR, clip_on=False, zorder=6, gid="collision:%d" % k,
                label="_nolegend_")


def _mark_collisions_on_paths(ax, run):
    """A black open star midway between the two robots' positions at each pair's first onset
    (the recorded sample nearest to it)."""
    by_name = {r.name: r for r in run.robots}
    for k, c in enumerate(run.collisions):
        ra, rb = by_name.get(c.a), by_name.get(c.b)
        if ra is None or rb is None or not len(ra.t) or not len(rb.t):
            continue
        ia = int(np.argmin(np.abs(ra.t - c.time)))
        ib = int(np.argmin(np.abs(rb.t - c.time)))
        mid = 0.5 * (ra.q[ia, :2] + rb.q[ib, :2])
        if np.all(np.isfinite(mid)):
            ax.plot([mid[0]], [mid[1]], ls="none", marker="*", ms=9, mew=0.6, mfc="none",
                    color=COLLISION_COLOR, zorder=5, gid="collision_at:%d" % k,
                    label="_nolegend_")


def _time_axes(ax, run):
    ax.set_xlabel(r"time $t$ [s]")
    t = run.t
    if len(t) > 1:
        ax.set_xlim(t[0], t[-1])


def _robot_legend(ax, ncol=None, loc="upper right"):
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, ncol=ncol or min(3, len(labels)), loc=loc)


# --- the figures -----------------------------------------------------------------------

def fig_trajectories(run, look):
    lw = look.s["lw"]
    if run.dofs == 1:  # 1-D robots: position against time
        fig = look.figure()
        ax = fig.add_subplot()
        for r in run.robots:
            ax.plot(r.t, _finite(r.q[:, 0]), color=robot_color(r.index), lw=lw,
                    label=r.name, gid="traj:%s" % r.name)
        mark_events(ax, run)
        mark_collisions(ax, run)
        _time_axes(ax, run)
        ax.set_ylabel(r"$q_i$ [%s]" % distance_unit(run))
        look.title(ax, run, trajectory_noun(run) + " (1-D: position against time)")
        _robot_legend(ax)
        return fig
    fig = look.figure(square=True)
    ax = fig.add_subplot()
    t_split = run.events[0].time if run.events else None
    finals = {}
    for r in run.robots:
        c = robot_color(r.index)
        q = _finite(r.q[:, :2])
        if t_split is not None:
            before = r.t < t_split
            after = ~before
            if before.any():
                ax.plot(q[before, 0], q[before, 1], color=c, lw=0.8 * lw, ls="--",
                        label="_nolegend_", gid="traj_before:%s" % r.name)
            if after.any():
                ax.plot(q[after, 0], q[after, 1], color=c, lw=lw, label=r.name,
                        gid="traj:%s" % r.name)
                k = np.argmax(after)
                ax.plot([q[k, 0]], [q[k, 1]], ls="none", marker="s", mfc="none", mec=c,
                        label="_nolegend_", gid="after_event:%s" % r.name)
        else:
            ax.plot(q[:, 0], q[:, 1], color=c, lw=lw, label=r.name, gid="traj:%s" % r.name)
        ax.plot([q[0, 0]], [q[0, 1]], ls="none", marker="o", mfc="none", mec=c,
                label="_nolegend_", gid="start:%s" % r.name)
        ax.plot([q[-1, 0]], [q[-1, 1]], ls="none", marker="x", color=c, mew=1.2,
                label="_nolegend_", gid="end:%s" % r.name)
        finals[r.index] = q[-1]
    for i, j, _w in run.edges:
        if i in finals and j in finals:
            ax.plot([finals[i][0], finals[j][0]], [finals[i][1], finals[j][1]], color="0.45",
                    lw=0.5, zorder=0, label="_nolegend_", gid="edge:%d-%d" % (i, j))
    ax.set_aspect("equal", adjustable="datalim")
    xl, yl = position_labels(run)
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    title = trajectory_noun(run)
    if run.dofs >= 3:
        title += " (x-y projection of %d-D positions)" % run.dofs
    look.title(ax, run, title)
    _mark_collisions_on_paths(ax, run)
    _robot_legend(ax, loc="best")
    return fig


def fig_total_distance(run, look):
    fig = look.figure()
    ax = fig.add_subplot()
    p = position_symbol(run)
    ax.plot(run.t, _finite(run.ts["total_distance_m"]), color="C0", lw=1.2 * look.s["lw"],
            label=r"$\sum_{(i,j)\in\mathcal{E}} \|%s_i - %s_j\|$" % (p, p), gid="total_distance")
    if run.delta is not None and run.edges:
        ax.axhline(len(run.edges) * run.delta, color="0.5", ls=":", lw=look.s["lw"],
                   label=r"$|\mathcal{E}|\,\delta$ = %d $\times$ %.3g %s"
                   % (len(run.edges), run.delta, distance_unit(run)), gid="edges_times_delta")
    mark_events(ax, run)
    mark_collisions(ax, run)
    _time_axes(ax, run)
    ax.set_ylabel(r"total distance $\sum\, \|%s_i - %s_j\|$ [%s]" % (p, p, distance_unit(run)))
    ax.set_ylim(bottom=0)
    look.title(ax, run, "Total neighbour distance")
    ax.legend(loc="upper right")
    return fig


def _velocity_figure(run, look, key):
    """v_i (or |qd_i|) with key "v", omega_i with key "omega"; the scenario's limit dashed."""
    fig = look.figure()
    ax = fig.add_subplot()
    lw = look.s["lw"]
    uni = [r.is_unicycle and r.v is not None for r in run.robots]
    for r, is_v in zip(run.robots, uni):
        if key == "omega":
            if r.omega is None:
                continue
            y, label, gid = r.omega, r.name, "omega:%s" % r.name
        else:
            y = r.v if is_v else r.speed
            label = r.name if (all(uni) or not any(uni) or is_v) else \
                r.name + r" ($\|\dot q_i\|$)"
            gid = "speed:%s" % r.name
        ax.plot(r.t, _finite(y), color=robot_color(r.index), lw=0.9 * lw, label=label, gid=gid)
    limits = speed_limits(run)
    if key == "omega":
        ax.set_ylabel(r"angular velocity $\omega_i$ [rad/s]")
        title = "Angular velocities"
        if "omega" in limits:
            _limit_lines(ax, limits["omega"], "rad/s", "omega", lw)
    else:
        if all(uni):
            ax.set_ylabel(r"linear velocity $v_i$ [m/s]")
            title = "Linear velocities"
        elif not any(uni):
            unit = "rad/s" if run.all_arms else ("m/s or rad/s" if run.any_arm else "m/s")
            ax.set_ylabel(r"speed $\|\dot q_i\|$ [%s]" % unit)
            title = "Speeds (no heading in these models, so no linear velocity)"
        else:
            ax.set_ylabel(r"$v_i$ or $\|\dot q_i\|$ [m/s or rad/s]")
            title = "Linear velocity (unicycles) and speed (others)"
        if "v" in limits and any(uni):
            _limit_lines(ax, limits["v"], "m/s", "v", lw)
    mark_events(ax, run)
    mark_collisions(ax, run)
    _time_axes(ax, run)
    ax.axhline(0, color="0.6", lw=0.5, label="_nolegend_")
    look.title(ax, run, title)
    _robot_legend(ax, ncol=4)
    return fig


def fig_linear_velocity(run, look):
    return _velocity_figure(run, look, "v")


def fig_angular_velocity(run, look):
    return _velocity_figure(run, look, "omega")


def fig_rendezvous_flag(run, look):
    fig = look.figure(height=look.s["height"] * 1.1)
    ax, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    ax.step(run.t, _finite(run.ts["rendezvous_flag"]), where="post", color="C2",
            lw=1.2 * look.s["lw"], label=r"$\Delta$", gid="flag")
    ax.set_ylim(-0.1, 1.15)
    ax.set_yticks([0, 1])
    ax.set_ylabel(r"$\Delta$")
    mark_events(ax, run)
    mark_collisions(ax, run)
    rt = run.summary.get("rendezvous_time_s")
    if isinstance(rt, (int, float)):
        ax.plot([rt], [1], ls="none", marker="v", color="C2",
                label=r"first $\Delta = 1$: $t$ = %.4g s" % rt, gid="rendezvous_time")
    ax.legend(loc="center right")
    d = r" ($\delta$ = %.3g m)" % run.delta if run.delta is not None else ""
    look.title(ax, run, r"Rendezvous flag $\Delta$ of (23)%s" % d)
    if "active_edges" in run.ts:
        ax2.step(run.t, _finite(run.ts["active_edges"]), where="post", color="C1",
                 lw=0.8 * look.s["lw"], gid="active_edges")
    p = position_symbol(run)
    ax2.set_ylabel(r"edges with" "\n" r"$\|%s_i - %s_j\| > \delta$" % (p, p), fontsize="small")
    ax2.set_ylim(bottom=-0.3)
    mark_events(ax2, run, label=False)
    mark_collisions(ax2, run)
    _time_axes(ax2, run)
    return fig


def fig_lyapunov(run, look):
    """scale: 'linear', 'log', or 'auto' (log when every plotted value is > 0 and the
    range of V spans more than two decades)."""
    fig = look.figure()
    ax = fig.add_subplot()
    lw = look.s["lw"]
    parts = [("V", r"$V$ of (7)", "k", 1.3 * lw),
             ("V_distance", "distance part", "C0", 0.8 * lw),
             ("V_kinetic", r"kinetic part ($s_i^\top M_i s_i$)", "C1", 0.8 * lw),
             ("V_estimation", r"estimation part ($\|\hat\theta_i - \theta_i\|^2$)", "C2",
              0.8 * lw)]
    plotted = []
    for col, label, c, w in parts:
        if col in run.ts:
            y = _finite(run.ts[col])
            ax.plot(run.t, y, color=c, lw=w, label=label, gid=col)
            plotted.append(y)
    scale = look.lyapunov_scale
    use_log = scale == "log"
    if scale == "auto" and plotted:
        allv = np.concatenate([p[np.isfinite(p)] for p in plotted])
        v = run.ts.get("V")
        if allv.size and np.all(allv > 0) and v is not None:
            vf = v[np.isfinite(v)]
            use_log = vf.size > 0 and vf.max() / vf.min() > 100
    if use_log:
        ax.set_yscale("log")
    mark_events(ax, run)
    mark_collisions(ax, run)
    _time_axes(ax, run)
    ax.set_ylabel(r"$V$ [J-like]")
    note = ""
    if run.summary.get("lyapunov_nonincreasing_without_switch") is False:
        note = " (V increased over a step without an edge switch)"
    look.title(ax, run, "Lyapunov function" + note)
    ax.legend(loc="upper right")
    return fig


PARAM_SYMBOLS = {"m": (r"$\hat m_i$", "kg"), "I/l^2": (r"$\widehat{I/l^2}_i$", "kg")}


def _param_order(run):
    names = []
    for r in run.robots:
        for p in r.param_names:
            if p not in names:
                names.append(p)
    return names


def fig_theta_hat(run, look):
    names = _param_order(run)
    n = max(1, len(names))
    fig = look.figure(height=0.6 + look.s["panel"] * n)
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    for k_ax, (ax, p) in enumerate(zip(axes, names)):
        for r in run.robots:
            if p not in r.param_names:
                continue
            k = r.param_names.index(p)
            c = robot_color(r.index)
            if k < r.theta_hat.shape[1]:
                ax.plot(r.t, _finite(r.theta_hat[:, k]), color=c, lw=0.9 * look.s["lw"],
                        label=r.name, gid="theta_hat:%s:%s" % (r.name, p))
            if k < len(r.theta_true):
                ax.axhline(r.theta_true[k], color=c, ls="--", lw=0.7 * look.s["lw"],
                           label="_nolegend_", gid="theta:%s:%s" % (r.name, p))
        sym, unit = PARAM_SYMBOLS.get(p, (r"$\hat\theta_{i,%d}$" % (k_ax + 1), None))
        label = sym if p in PARAM_SYMBOLS else "%s\n%s" % (sym, p)
        ax.set_ylabel("%s [%s]" % (label, unit) if unit else label, fontsize="small")
        mark_events(ax, run, label=(ax is axes[0]))
        mark_collisions(ax, run)
    _time_axes(axes[-1], run)
    look.title(axes[0], run, r"Parameter estimates $\hat\theta_i$ (solid) and true $\theta_i$ "
               "(dashed)")
    _robot_legend(axes[0], loc="upper right")
    return fig


def fig_control_inputs(run, look):
    D = max((r.tau.shape[1] for r in run.robots), default=0)
    U = max((r.u.shape[1] for r in run.robots), default=0)
    show_u = any(r.u.shape != r.tau.shape or not np.allclose(r.u, r.tau, equal_nan=True)
                 for r in run.robots)
    rows = [("tau", k) for k in range(D)] + ([("u", k) for k in range(U)] if show_u else [])
    n = max(1, len(rows))
    fig = look.figure(height=0.6 + look.s["panel"] * n)
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    for ax, (kind, k) in zip(axes, rows):
        for r in run.robots:
            a = r.tau if kind == "tau" else r.u
            if k < a.shape[1]:
                ax.plot(r.t, _finite(a[:, k]), color=robot_color(r.index),
                        lw=0.8 * look.s["lw"], label=r.name, gid="%s%d:%s" % (kind, k, r.name))
        if kind == "tau":
            unit = "N m" if run.all_arms else ("N" if not run.any_arm else "N or N m")
            ax.set_ylabel(r"$\tau_{i,%d}$ [%s]" % (k + 1, unit), fontsize="small")
        elif all(r.is_unicycle for r in run.robots):
            ax.set_ylabel([r"force $u_{i,1}$ [N]", r"torque $u_{i,2}$ [N m]"][k] if k < 2
                          else r"$u_{i,%d}$" % (k + 1), fontsize="small")
        else:
            ax.set_ylabel(r"$u_{i,%d}$ (native)" % (k + 1), fontsize="small")
        mark_events(ax, run, label=(ax is axes[0]))
        mark_collisions(ax, run)
    _time_axes(axes[-1], run)
    look.title(axes[0], run, r"Control inputs ($\tau_i$ of law (4)%s)"
               % (r", $u_i$ applied to the plant" if show_u else ""))
    _robot_legend(axes[0], loc="upper right")
    return fig


BUILDERS = {
    "trajectories": fig_trajectories,
    "total_distance": fig_total_distance,
    "linear_velocity": fig_linear_velocity,
    "angular_velocity": fig_angular_velocity,
    "rendezvous_flag": fig_rendezvous_flag,
    "lyapunov": fig_lyapunov,
    "theta_hat": fig_theta_hat,
    "control_inputs": fig_control_inputs,
}


def applicable(run, names=ALL_FIGURES):
    """The figure names that apply to the run (angular_velocity needs a heading)."""
    return [n for n in names
            if n != "angular_velocity" or any(r.omega is not None for r in run.robots)]


def build_figure(run, name, look=None):
    look = look or Look()
    with matplotlib.rc_context(look.s["rc"]):
        return look.place(BUILDERS[name](run, look))


def build_figures(run, names=ALL_FIGURES, look=None, **look_args):
    """{name: Figure} for the requested figure names that apply to the run, in order.
    `look` (or its arguments style=, titles=, lyapunov_scale=) says how they are drawn."""
    look = look or Look(**look_args)
    return {name: build_figure(run, name, look) for name in applicable(run, names)}


def render(fig, fmt, look=None, dpi=150):
    """The figure as bytes in `fmt` (png, svg, pdf), drawn in the look's rc settings."""
    import io
    look = look or Look()
    with matplotlib.rc_context(look.s["rc"]):
        if fmt == "png":
            return _png(fig, dpi)
        buf = io.BytesIO()
        fig.savefig(buf, format=fmt, dpi=dpi, metadata=_metadata(fmt))
    return buf.getvalue()


# zlib strategy of the PNG encoder: Z_RLE. On these figures (white, thin anti-aliased
# lines) it compresses about as well as the default strategy in 40 % less time.
_PNG_ZLIB_STRATEGY = 3


def _png(fig, dpi):
    """The pixels savefig(format="png", dpi=dpi) writes, encoded at less cost: drawn on
    the figure's Agg canvas, then written by Pillow as RGB when every pixel is opaque (as
    the figures are: savefig keeps an alpha channel of 255 everywhere), without a date
    or software tag so that the same run gives the same bytes."""
    import io
    from PIL import Image
    old = fig.dpi
    fig.dpi = dpi
    try:
        fig.canvas.draw()
        rgba = np.asarray(fig.canvas.buffer_rgba())
        if (rgba[:, :, 3] == 255).all():
            image = Image.fromarray(np.ascontiguousarray(rgba[:, :, :3]), "RGB")
        else:
            image = Image.fromarray(rgba.copy(), "RGBA")
    finally:
        fig.dpi = old
    buf = io.BytesIO()
    image.save(buf, format="png", dpi=(dpi, dpi), compress_type=_PNG_ZLIB_STRATEGY)
    return buf.getvalue()


def _metadata(fmt):
    # no creation date, so that the same run gives byte-identical files
    if fmt == "svg":
        return {"Date": None}
    if fmt == "pdf":
        return {"CreationDate": None, "ModDate": None}
    if fmt == "png":
        return {"Software": None}
    return None


def save_figures(figs, outdir, formats=("png", "svg"), dpi=150, look=None):
    """Write every figure as outdir/<name>.<fmt>; returns {name: {fmt: path}}."""
    import os
    paths = {}
    for name, fig in figs.items():
        paths[name] = {}
        for fmt in formats:
            p = os.path.join(outdir, "%s.%s" % (name, fmt))
            with open(p, "wb") as f:
                f.write(render(fig, fmt, look, dpi))
            paths[name][fmt] = p
    return paths


__all__ = ["build_figures", "build_figure", "save_figures", "render", "mark_events",
           "mark_collisions",
           "robot_color", "speed_limits", "caption", "applicable", "Look", "STYLES",
           "ALL_FIGURES", "PAPER_FIGURES", "ADDED_FIGURES"]
