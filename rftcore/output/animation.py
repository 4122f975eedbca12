"""Animation frames of a wheel driving through sand (thesis Appendix A.1 and A.3), drawn from given data.

Each frame shows the wheel at its time, the sand (z < 0, shaded, with fixed
grain marks so that forward motion reads while the camera follows the axle),
the axle's track so far, and for every buried segment its velocity (red) and
resistive force (blue).  Nothing here simulates: :class:`AnimationFrames`
holds what is drawn (frame times, axle states, per-segment positions,
velocities and forces per frame, the body outline, the axle's track), and
:func:`render_animation` draws it and writes the files.
:mod:`rftcore.studies.animations` simulates a wheel and fills it in.  GIF
always (Pillow, which matplotlib brings); MP4 as well when asked for and
``ffmpeg`` is on PATH.  Files are written atomically.

Units are SI throughout.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rftcore.output.files import atomic_path

FORMATS = ("gif", "mp4")
MAX_FRAMES = 2000  # frames are held in memory until encoded (about 0.5 MB each at 80 dpi)

# Default arrow scales, relative to the wheel's outer radius R_out so that any
# size of wheel reads the same: the rim speed omega R_out spans 0.3 R_out, and
# in 90% of the frames the largest force arrow is at most 0.3 R_out.
# A percentile over frames, not the overall maximum: a four-spoke wheel dropped
# at the surface (A.1) starts with per-segment forces ten times its rolling
# ones, which would shrink every later arrow to nothing.
VELOCITY_REACH = 0.3
FORCE_REACH = 0.3
FORCE_PERCENTILE = 90.0

_SAND = "#ecdcae"
_SAND_EDGE = "#a8843a"
_GRAIN = "#a88a4a"


@dataclass(frozen=True)
class AnimationFrames:
    """What the frames show, SI.

    ``segments[i]`` is float64[n_seg, 6] at ``times[i]``: x, z (absolute), v_x,
    v_z, f_x, f_z per segment (the columns of
    :func:`rftcore.kernels.forces.segment_forces`); ``states[i]`` is the axle
    state (v_x, v_z, x, z, E).  ``outline`` holds the body-frame polylines
    (k, 2) of the wheel, turned by ``omega t`` in each frame; ``trail_t`` and
    ``trail_xz`` are the times and axle positions (x, z) of its drawn track.
    """

    times: np.ndarray  # s, (n,)
    states: np.ndarray  # (n, 5)
    segments: np.ndarray  # (n, n_seg, 6)
    omega: float  # rad/s
    outline: list  # body-frame polylines (k, 2), m
    solid: bool  # a solid body: filled, with a radius mark that shows its rotation
    outer_radius: float  # m
    label: str
    trail_t: np.ndarray  # s, (m,)
    trail_xz: np.ndarray  # m, (m, 2)


def check_options(path, fps=10.0, frames=None, stride=1, dpi=80.0, formats=("gif",), t_end=None) -> tuple:
    """Validate the animation options; returns the formats to write (GIF first).

    Raises ValueError whose message starts with the option's name (the CLI maps
    it to the flag).  GIF is always written; ``formats`` containing "mp4" adds
    an MP4 beside it (``path`` with suffix .mp4), which needs ffmpeg on PATH.
    With ``t_end`` (s, simulated) the frame count is checked against ``MAX_FRAMES``.
    """
    if Path(path).suffix.lower() != ".gif":
        raise ValueError(f"path = {str(path)!r}: must end in .gif")
    if not (
        isinstance(fps, (int, float, np.integer, np.floating))
        and not isinstance(fps, bool)
        and math.isfinite(fps)
        and fps > 0
    ):
        raise ValueError(f"fps = {fps!r}: must be a finite number > 0")
    if frames is not None and not (
        isinstance(frames, (int, np.integer)) and not isinstance(frames, bool) and frames >= 2
    ):
        raise ValueError(
            f"frames = {frames!r}: must be an integer >= 2 (or None: one frame per 1/fps of simulated time)"
        )
    if not (isinstance(stride, (int, np.integer)) and not isinstance(stride, bool) and stride >= 1):
        raise ValueError(f"stride = {stride!r}: must be an integer >= 1")
    if not (
        isinstance(dpi, (int, float, np.integer, np.floating))
        and not isinstance(dpi, bool)
        and math.isfinite(dpi)
        and 20 <= dpi <= 600
    ):
        raise ValueError(f"dpi = {dpi!r}: must be a number in [20, 600]")
    if t_end is not None and frames is None and _frame_count(t_end, fps, None) > MAX_FRAMES:
        raise ValueError(
            f"fps = {fps!r}: one frame per 1/fps of {t_end:g} s simulated is more than {MAX_FRAMES} "
            "frames; lower it or give frames"
        )
    if frames is not None and frames > MAX_FRAMES:
        raise ValueError(f"frames = {frames!r}: at most {MAX_FRAMES}")
    formats = tuple(formats)
    unknown = [f for f in formats if f not in FORMATS]
    if unknown:
        raise ValueError(f"formats = {formats!r}: unknown {unknown}; choose from {FORMATS}")
    if "mp4" in formats and shutil.which("ffmpeg") is None:
        raise ValueError(f"formats = {formats!r}: mp4 needs ffmpeg on PATH, and there is none (the GIF needs nothing)")
    return ("gif",) + (("mp4",) if "mp4" in formats else ())


def check_scales(velocity_scale=None, force_scale=None):
    """Raise ValueError naming the option unless each given arrow scale is a finite number > 0."""
    for name, value in (("velocity_scale", velocity_scale), ("force_scale", force_scale)):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} = {value!r}: must be a finite number > 0")


def _frame_count(t_end, fps, frames):
    return max(2, frames if frames is not None else int(math.floor(t_end * fps + 1e-9)) + 1)


def frame_times(t_end: float, fps: float, frames: int | None) -> np.ndarray:
    """Evenly spaced frame times over [0, t_end]: ``frames`` of them, or one per 1/fps (A.1's real time)."""
    return np.linspace(0.0, t_end, _frame_count(t_end, fps, frames))


def arrow_scales(
    segments, omega: float, outer_radius: float, velocity_scale: float | None = None, force_scale: float | None = None
) -> tuple[float, float]:
    """(velocity_scale in s, force_scale in m/N): the given ones, or scaled to the wheel (``VELOCITY_REACH``).

    ``segments`` as :attr:`AnimationFrames.segments`; a frame with no buried
    segment (all forces 0) does not count towards the force percentile.
    """
    if velocity_scale is None:
        velocity_scale = VELOCITY_REACH / omega
    if force_scale is None:
        largest = np.hypot(segments[:, :, 4], segments[:, :, 5]).max(axis=1)  # per frame (0 above the sand)
        largest = largest[largest > 0.0]
        force_scale = FORCE_REACH * outer_radius / np.percentile(largest, FORCE_PERCENTILE) if largest.size else 1.0
    return float(velocity_scale), float(force_scale)


def _rotate(points, angle):
    """Body-frame points (k, 2) turned clockwise by ``angle`` (eq. 1.9)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.column_stack([c * points[:, 0] + s * points[:, 1], -s * points[:, 0] + c * points[:, 1]])


def _view(states, r_out, aspect):
    """z limits over the whole run, the x width of the window, and whether the camera follows the axle."""
    z = states[:, 3]
    top = max(float(z.max()) + 1.25 * r_out, 0.4 * r_out)
    bottom = min(float(z.min()) - 1.25 * r_out, -0.4 * r_out)
    width = aspect * (top - bottom)
    travel = float(states[:, 2].max() - states[:, 2].min())
    return bottom, top, width, travel + 2.4 * r_out > width


def _render(ax, *, artists, frames, i, follow, width, x_mid, velocity_scale, force_scale, stride):
    """Move the wheel, trail and arrows to frame i."""
    tf, state, seg = frames.times[i], frames.states[i], frames.segments[i]
    angle = frames.omega * tf
    for line, fill, body in zip(artists["outline"], artists["fill"], frames.outline):
        xz = _rotate(body, angle) + state[2:4]
        line.set_data(xz[:, 0], xz[:, 1])
        if fill is not None:
            fill.set_xy(xz)
    if artists["marker"] is not None:  # a solid wheel's rotation shows only through a mark on it
        tip = _rotate(np.array([[frames.outer_radius, 0.0]]), angle)[0]
        artists["marker"].set_data([state[2], state[2] + tip[0]], [state[3], state[3] + tip[1]])
    artists["axle"].set_data([state[2]], [state[3]])
    k = int(np.searchsorted(frames.trail_t, tf, side="right"))
    artists["trail"].set_data(np.append(frames.trail_xz[:k, 0], state[2]), np.append(frames.trail_xz[:k, 1], state[3]))
    for q in artists.pop("quivers", ()):
        q.remove()
    buried = np.flatnonzero(seg[:, 1] < 0.0)[::stride]
    s = seg[buried]
    artists["quivers"] = [
        ax.quiver(
            s[:, 0],
            s[:, 1],
            s[:, 2] * velocity_scale,
            s[:, 3] * velocity_scale,
            color="tab:red",
            angles="xy",
            scale_units="xy",
            scale=1.0,
            width=0.0035,
            zorder=5,
        ),
        ax.quiver(
            s[:, 0],
            s[:, 1],
            s[:, 4] * force_scale,
            s[:, 5] * force_scale,
            color="tab:blue",
            angles="xy",
            scale_units="xy",
            scale=1.0,
            width=0.0035,
            zorder=6,
        ),
    ]
    centre = state[2] + 0.1 * width if follow else x_mid
    ax.set_xlim(centre - 0.5 * width, centre + 0.5 * width)
    artists["title"].set_text(f"{frames.label}    t = {tf:6.2f} s    x = {state[2]:.3f} m")


def _draw_frames(
    frames: AnimationFrames,
    *,
    dpi: float = 80.0,
    stride: int = 1,
    velocity_scale: float,
    force_scale: float,
    progress: bool = False,
) -> list[np.ndarray]:
    """Render every frame to an RGB array (uint8, h x w x 3)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Polygon

    fig = Figure(figsize=(6.4, 4.0), dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((0.1, 0.12, 0.86, 0.78))
    aspect = (0.86 * 6.4) / (0.78 * 4.0)
    states = frames.states
    r_out = frames.outer_radius
    bottom, top, width, follow = _view(states, r_out, aspect)
    x_lo, x_hi = float(states[:, 2].min()), float(states[:, 2].max())
    x_mid = 0.5 * (x_lo + x_hi)
    ax.set_ylim(bottom, top)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.axhspan(bottom - (top - bottom), 0.0, color=_SAND, zorder=0)
    ax.axhline(0.0, color=_SAND_EDGE, lw=1.0, zorder=1)
    # Grains fixed in the world: with a following camera they are what moves.
    span = (x_lo - width, x_hi + width)
    n_grains = int(min(6000, 160 * (span[1] - span[0]) / width))
    rng = np.random.default_rng(0)
    ax.scatter(rng.uniform(*span, n_grains), rng.uniform(bottom, 0.0, n_grains), s=2.5, c=_GRAIN, lw=0, zorder=1)
    artists = {"outline": [], "fill": []}
    for body in frames.outline:
        artists["fill"].append(
            ax.add_patch(Polygon(body, closed=True, fc="0.85", ec="none", alpha=0.8, zorder=2))
            if frames.solid
            else None
        )
        artists["outline"].append(ax.plot([], [], color="k", lw=1.8 if not frames.solid else 1.2, zorder=3)[0])
    artists["marker"] = ax.plot([], [], color="0.3", lw=1.2, zorder=3)[0] if frames.solid else None
    artists["axle"] = ax.plot([], [], "o", color="k", ms=3.5, zorder=7)[0]
    artists["trail"] = ax.plot([], [], ":", color="0.35", lw=1.0, zorder=2)[0]
    artists["title"] = ax.set_title("", y=1.0)
    ax.legend(
        handles=[
            Line2D([], [], color="tab:red", lw=2, label=f"velocity (x {velocity_scale:.3g} s)"),
            Line2D([], [], color="tab:blue", lw=2, label=f"force (x {force_scale:.3g} m/N)"),
        ],
        loc="upper right",
        fontsize=7,
        framealpha=0.85,
    )
    n = len(frames.times)
    images = []
    for i in range(n):
        _render(
            ax,
            artists=artists,
            frames=frames,
            i=i,
            follow=follow,
            width=width,
            x_mid=x_mid,
            velocity_scale=velocity_scale,
            force_scale=force_scale,
            stride=stride,
        )
        canvas.draw()
        images.append(np.asarray(canvas.buffer_rgba())[:, :, :3].copy())
        if progress:
            print(f"\r{frames.label}: frames {i + 1}/{n}", end="" if i + 1 < n else "\n", file=sys.stderr, flush=True)
    return images


def _write_gif(images, path, fps):
    """RGB frames (uint8, h x w x 3) as a looping GIF at ``fps``, atomically."""
    from PIL import Image

    # Each frame gets its own palette by the fast octree: median cut (PIL's default) cost 12 ms a frame, 2 s a study.
    pictures = [Image.fromarray(im).quantize(256, method=Image.Quantize.FASTOCTREE) for im in images]
    with atomic_path(path) as tmp:  # the temporary name has no .gif suffix: name the format
        pictures[0].save(
            tmp, format="GIF", save_all=True, append_images=pictures[1:], duration=max(10, round(1000.0 / fps)), loop=0
        )


def _write_mp4(images, path, fps):
    """RGB frames as an H.264 MP4 through ffmpeg's stdin (raw rgb24), atomically."""
    h, w = images[0].shape[:2]
    with atomic_path(path) as tmp:
        cmd = [
            shutil.which("ffmpeg") or "ffmpeg",
            "-y",
            "-loglevel",
            "error",
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-s",
            f"{w}x{h}",
            "-r",
            f"{fps:g}",
            "-i",
            "-",
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",  # yuv420p needs even sizes
            "-vcodec",
            "libx264",
            "-pix_fmt",
            "yuv420p",
            "-f",
            "mp4",
            str(tmp),
        ]
        proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
        try:
            for im in images:
                proc.stdin.write(im.tobytes())
            proc.stdin.close()
        except BrokenPipeError:
            pass
        err = proc.stderr.read().decode(errors="replace")
        if proc.wait() != 0:
            raise RuntimeError(f"ffmpeg failed writing {path}: {err.strip()}")


def render_animation(
    frames: AnimationFrames,
    path,
    fps: float = 10.0,
    formats=("gif",),
    dpi: float = 80.0,
    stride: int = 1,
    velocity_scale: float | None = None,
    force_scale: float | None = None,
    progress: bool = True,
) -> list[Path]:
    """Draw ``frames`` and write ``path`` (.gif; .mp4 beside it with "mp4" in ``formats``); returns the paths.

    ``stride`` draws the arrows of every stride-th buried segment;
    ``velocity_scale`` (s) and ``force_scale`` (m/N) fix the arrow lengths,
    None scales them to the wheel (:func:`arrow_scales`).
    """
    formats = check_options(path, fps, None, stride, dpi, formats)
    check_scales(velocity_scale, force_scale)
    velocity_scale, force_scale = arrow_scales(
        frames.segments, frames.omega, frames.outer_radius, velocity_scale, force_scale
    )
    images = _draw_frames(
        frames, dpi=dpi, stride=stride, velocity_scale=velocity_scale, force_scale=force_scale, progress=progress
    )
    path = Path(path)
    paths = [path]
    _write_gif(images, path, fps)
    if "mp4" in formats:
        paths.append(path.with_suffix(".mp4"))
        _write_mp4(images, paths[-1], fps)
    return paths
