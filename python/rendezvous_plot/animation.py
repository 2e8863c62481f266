"""Animation of the head points: H.264 MP4 through ffmpeg, GIF (Pillow) as fallback."""
import math
import shutil
import subprocess

import matplotlib
matplotlib.use("Agg")
import numpy as np  # noqa: E402
from matplotlib import animation as mpl_animation  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.colors import to_rgba_array  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from .figures import position_labels, robot_color  # noqa: E402

MAX_FRAMES = 300
FPS = 15
NEAR_COLOR = "#2ca02c"   # edge with |q_i - q_j| <= delta
FAR_COLOR = "#b0b0b0"    # edge longer than delta


def ffmpeg_h264_available():
    """True when matplotlib finds ffmpeg and that ffmpeg has an H.264 encoder."""
    if not mpl_animation.FFMpegWriter.isAvailable():
        return False
    exe = matplotlib.rcParams["animation.ffmpeg_path"]
    exe = shutil.which(exe) or exe
    try:
        out = subprocess.run([exe, "-hide_banner", "-encoders"], capture_output=True,
                             text=True, timeout=20).stdout
    except (OSError, subprocess.SubprocessError):
        return False
    return "libx264" in out or " h264" in out


def frame_indices(t, max_frames=MAX_FRAMES, fps=FPS):
    """Sample indices to draw: at most fps frames per simulated second and max_frames."""
    n = len(t)
    if n == 0:
        return np.zeros(0, int)
    duration = float(t[-1] - t[0])
    nf = int(min(max_frames, max(2, math.ceil(fps * duration) + 1), n))
    targets = np.linspace(t[0], t[-1], nf)
    idx = np.searchsorted(t, targets, side="left")
    idx = np.clip(idx, 0, n - 1)
    return np.unique(idx)


def _triangles(p, phi, size):
    """Heading triangles (..., 3, 2) of head points p (..., 2) and headings phi (...):
    tip 0.2 size ahead of the point, base 1.6 size behind it, size wide. The sines are
    libm's (math), one by one, so that every platform draws the same frames."""
    cos = np.array([math.cos(x) for x in phi.ravel()]).reshape(phi.shape)
    sin = np.array([math.sin(x) for x in phi.ravel()]).reshape(phi.shape)
    d = np.stack([cos, sin], axis=-1)
    n = np.stack([-sin, cos], axis=-1)
    back = p - 1.6 * size * d
    return np.stack([p + 0.2 * size * d, back + 0.5 * size * n, back - 0.5 * size * n],
                    axis=-2)


def write_animation(run, path_stem, prefer="mp4", size_in=4.8, dpi=100, warn=None,
                    on_frame=None):
    """Write path_stem + '.mp4' (or '.gif' as fallback). Returns (path, n_frames).
    on_frame(done, total) is called every few frames (progress)."""
    robots = run.robots
    t = robots[0].t
    idx = frame_indices(t)
    delta = run.delta or 0.0
    P = np.stack([np.nan_to_num(r.q[:, :2] if r.q.shape[1] >= 2 else
                                np.column_stack([r.q[:, 0], np.zeros(len(r.t))]),
                                nan=0.0, posinf=0.0, neginf=0.0) for r in robots])  # (N, T, 2)
    lo = P[:, idx].reshape(-1, 2).min(axis=0) - max(delta, 0.1)
    hi = P[:, idx].reshape(-1, 2).max(axis=0) + max(delta, 0.1)
    c, half = (lo + hi) / 2, max(hi - lo) / 2 * 1.05
    tri = 0.035 * 2 * half

    fig = Figure(figsize=(size_in, size_in), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes([0.13, 0.1, 0.84, 0.82])
    ax.set_xlim(c[0] - half, c[0] + half)
    ax.set_ylim(c[1] - half, c[1] + half)
    ax.set_aspect("equal")
    xl, yl = position_labels(run)
    ax.set_xlabel(xl, fontsize=8)
    ax.set_ylabel(yl, fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(True, lw=0.3, alpha=0.5)
    edges = [(i, j) for i, j, _ in run.edges if i < len(robots) and j < len(robots)]
    ei = np.array([e[0] for e in edges], int)
    ej = np.array([e[1] for e in edges], int)
    # One collection per kind of moving thing: the graph's edges and the delta circles
    # around the robots (one line collection, edges drawn first), the robot triangles,
    # the head points; four artists a frame instead of one per robot and kind.
    colors = [robot_color(r.index) for r in robots]
    ring = np.column_stack([np.cos(np.linspace(0, 2 * np.pi, 49)),
                            np.sin(np.linspace(0, 2 * np.pi, 49))]) * delta
    n_ring = len(robots) if delta > 0 else 0
    links = LineCollection([], linewidths=[1.2] * len(edges) + [0.6] * n_ring,
                           linestyles=["solid"] * len(edges) + [":"] * n_ring, zorder=1,
                           animated=True)
    ax.add_collection(links)
    with_heading = [r.index for r in robots if r.heading is not None]
    tris = PolyCollection([], facecolors=[colors[i] for i in with_heading], edgecolors="k",
                          linewidths=0.4, alpha=0.85, zorder=3, animated=True)
    ax.add_collection(tris)
    dots = ax.scatter(np.zeros(len(robots)), np.zeros(len(robots)), s=12, c=colors, zorder=4,
                      animated=True)
    handles = [Line2D([], [], ls="none", marker="o", ms=3.5, color=c, label=r.name)
               for r, c in zip(robots, colors)]
    ax.legend(handles=handles, fontsize=6, loc="upper right", ncol=min(3, len(robots)),
              framealpha=0.7)
    stamp = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=8,
                    family="monospace", animated=True)
    title = run.title + ("  (x-y projection)" if run.dofs >= 3 else "")
    ax.set_title(title, fontsize=8)
    duration = float(t[-1] - t[0]) if len(t) else 0.0
    speedup = duration / (len(idx) / FPS) if len(idx) else 1.0
    ev_times = [(e.time, e.label) for e in run.events]
    Q = np.stack([np.nan_to_num(r.q) for r in robots])  # (N, T, D): distances in every dof
    H = np.stack([np.nan_to_num(r.heading) if r.heading is not None else np.zeros(len(r.t))
                  for r in robots])
    flag = run.ts.get("rendezvous_flag")

    # Every frame's geometry at once (numpy over frames), with the operations of the
    # per-frame code it replaces, so that the frames are the same to the bit.
    F = len(idx)
    pos_f = np.ascontiguousarray(P[:, idx].transpose(1, 0, 2))  # (F, N, 2)
    paths_f = [[] for _ in range(F)]
    rgba_f = np.zeros((F, 0, 4))
    if edges:
        near_f = np.linalg.norm(Q[ei][:, idx] - Q[ej][:, idx], axis=2).T <= delta  # (F, E)
        seg_f = np.stack([pos_f[:, ei], pos_f[:, ej]], axis=2)  # (F, E, 2, 2)
        rgba_f = np.where(near_f[:, :, None], to_rgba_array(NEAR_COLOR),
                          to_rgba_array(FAR_COLOR))
        paths_f = [list(s) for s in seg_f]
    if n_ring:
        ring_f = pos_f[:, :, None, :] + ring[None, None, :, :]  # (F, N, 49, 2)
        paths_f = [p + list(r) for p, r in zip(paths_f, ring_f)]
        rgba_f = np.concatenate([rgba_f, np.broadcast_to(to_rgba_array(colors),
                                                         (F, n_ring, 4))], axis=1)
    if with_heading:
        tri_f = _triangles(pos_f[:, with_heading], H[with_heading][:, idx].T, tri)
    labels = []
    for k in idx:
        txt = "t = %6.2f s" % t[k]
        if flag is not None and k < len(flag):
            txt += "  Delta = %d" % int(flag[k] > 0.5)
        for te, lab in ev_times:
            if te <= t[k] < te + 2.0:
                txt += "\n" + lab
        labels.append(txt)

    def draw(n):
        links.set_segments(paths_f[n])
        links.set_color(rgba_f[n])
        dots.set_offsets(pos_f[n])
        if with_heading:
            tris.set_verts(tri_f[n])
        stamp.set_text(labels[n])

    use_mp4 = prefer == "mp4" and ffmpeg_h264_available()
    if prefer == "mp4" and not use_mp4 and warn:
        warn("ffmpeg with an H.264 encoder not found; writing %s.gif instead of .mp4"
             % path_stem)
    if use_mp4:
        path = path_stem + ".mp4"
        writer = mpl_animation.FFMpegWriter(
            fps=FPS, codec="libx264", bitrate=-1,
            extra_args=["-pix_fmt", "yuv420p", "-preset", "veryfast", "-crf", "26",
                        "-movflags", "+faststart"],
            metadata={"comment": "speed-up x%.2f" % speedup})
    else:
        path = path_stem + ".gif"
        writer = mpl_animation.PillowWriter(fps=FPS)
    dynamic = ([links] if F and paths_f[0] else []) + ([tris] if with_heading else []) \
        + [dots, stamp]
    canvas = fig.canvas
    with writer.saving(fig, path, dpi):
        # Blitting: the axes, ticks and legend are rendered once; every frame restores
        # that background and draws only the moving artists (about 10x faster than a
        # full savefig per frame).
        canvas.draw()
        pixels = np.asarray(canvas.buffer_rgba())
        background = pixels.copy()
        for n in range(F):
            if on_frame and n % 10 == 0:
                on_frame(n, F)
            draw(n)
            np.copyto(pixels, background)
            for a in dynamic:
                ax.draw_artist(a)
            _emit_frame(writer, canvas, dynamic)
    return path, F


def _emit_frame(writer, canvas, dynamic):
    """Hand the blitted canvas buffer to the writer without a full redraw."""
    buf = canvas.buffer_rgba()
    if isinstance(writer, mpl_animation.FFMpegWriter) and getattr(writer, "_proc", None) \
            and writer.frame_format == "rgba":
        writer._proc.stdin.write(buf)  # the buffer itself, no copy
    elif isinstance(writer, mpl_animation.PillowWriter) and hasattr(writer, "_frames"):
        from PIL import Image
        h, w = buf.shape[0], buf.shape[1]
        writer._frames.append(Image.frombuffer("RGBA", (w, h), bytes(buf), "raw", "RGBA", 0, 1))
    else:  # unknown writer internals: slow but correct full redraw
        for a in dynamic:
            a.set_animated(False)
        writer.grab_frame()
        for a in dynamic:
            a.set_animated(True)
