"""Command line: ``rft simulate DESIGN [flags]`` (SI units; ``*-deg`` flags for angles),
``rft animate DESIGN [flags] --output FILE.gif``, ``rft verify-archive FILE``, ``rft open-archive FILE``.

Bad input exits with code 2 and a one-line message naming the flag.
"""

from __future__ import annotations

import argparse
import json
import sys

from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import simulate
from rftcore.model import geometry as geo
from rftcore.model.media import GENERIC_SAND
from rftcore.model.units import DEG
from rftcore.output.archive import inspect_archive, open_archive
from rftcore.studies import animations

# API field -> flag, for error messages.
_FLAG_OF = {
    "bend_angle": "--bend-angle-deg",
    "length": "--length",
    "radius": "--radius",
    "chi": "--chi",
    "height": "--height",
    "vertex_depth": "--vertex-depth",
    "width": "--width",
    "mass": "--mass",
    "omega": "--omega",
    "gravity": "--gravity",
    "drawbar": "--drawbar",
    "zeta_hat": "--zeta-hat",
    "spring_mass": "--spring-mass",
    "duration": "--duration",
    "rtol": "--rtol",
    "atol": "--atol",
    "crossings": "--crossings",
    "periods": "--periods",
    "segments_per_bar": "--segments",
    "n_segments": "--segments",
    "contact_smoothing": "--contact-smoothing",
    "direction_smoothing": "--direction-smoothing",
    "initial_axle_height": "--initial-height",
    "max_step": "--max-step",
    "steady_rtol": "--steady-rtol",
    "max_steps": "--max-steps",
    "sink_limit": "--sink-limit",
    # rft animate
    "path": "--output",
    "fps": "--fps",
    "frames": "--frames",
    "stride": "--stride",
    "dpi": "--dpi",
    "formats": "--mp4",
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse's own convention)
        self.exit(2, f"{self.prog}: error: {message}\n")


def _crossings(text):
    try:
        u, v = (int(p) for p in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected two integers U,V (e.g. 3,6)") from None
    return (u, v)


def _add_run_arguments(sim):
    """The design, condition and solver flags shared by ``simulate`` and ``animate``."""
    sim.add_argument("design", choices=geo.DESIGNS, help="wheel design")
    g = sim.add_argument_group("design (SI)")
    angle = g.add_mutually_exclusive_group()
    angle.add_argument("--bend-angle-deg", type=float, help="four-spoke hinge angle theta, deg (Fig. 2-1)")
    angle.add_argument("--bend-angle", type=float, help="four-spoke hinge angle theta, rad")
    g.add_argument("--length", type=float, help="four-spoke bar length L (axle to hinge), m")
    g.add_argument("--chi", type=float, help="superball shape parameter chi (eq. 2.1), > 0")
    g.add_argument("--radius", type=float, help="superball/cylinder radius R, m")
    g.add_argument("--height", type=float, help="triangle tread height H, m")
    g.add_argument("--vertex-depth", type=float, help="triangle vertex depth along the tread, m")
    g.add_argument(
        "--vertex-offset",
        type=float,
        default=None,
        help="triangle vertex offset from the tread axis, m (default 0.15 H)",
    )
    g.add_argument("--segments", type=int, default=None, help="segments per bar (treaded) or around the rim (solid)")
    c = sim.add_argument_group("conditions (SI)")
    c.add_argument("--width", type=float, required=True, help="out-of-plane width D, m")
    c.add_argument("--mass", type=float, required=True, help="wheel mass m, kg")
    om = c.add_mutually_exclusive_group(required=True)
    om.add_argument("--omega", type=float, help="rotation rate, rad/s, clockwise positive")
    om.add_argument("--omega-deg-per-s", type=float, help="rotation rate, deg/s")
    c.add_argument("--gravity", type=float, default=9.81, help="m/s^2 (default 9.81)")
    c.add_argument("--drawbar", type=float, default=0.0, help="drawbar force opposing +x, N (default 0)")
    c.add_argument(
        "--zeta-hat",
        type=float,
        default=GENERIC_SAND.zeta_hat,
        help="sand factor zeta_hat of eq. 2.9 (default 2.576/9.81)",
    )
    c.add_argument(
        "--spring-mass", type=float, default=0.0, help="rig spring lift as mass, kg (A.2 Fspring; default 0)"
    )
    c.add_argument("--initial-height", type=float, default=0.0, help="initial axle height, m (default 0: A.1)")
    s = sim.add_argument_group("solver")
    s.add_argument("--duration", type=float, default=None, help="s (default: 2 turns thesis, 8 turns exact)")
    s.add_argument("--rtol", type=float, default=1e-4, help="relative tolerance (default 1e-4, A.1)")
    s.add_argument("--atol", type=float, default=1e-7, help="absolute tolerance (default 1e-7, A.1)")
    s.add_argument("--max-step", type=float, default=None, help="largest step, s (default 0.1 duration)")
    s.add_argument(
        "--averaging", choices=("thesis", "exact"), default="thesis", help="period averaging (default thesis)"
    )
    s.add_argument("--crossings", type=_crossings, default=(3, 6), help="thesis mode: crossings U,V (default 3,6, A.1)")
    s.add_argument("--periods", type=int, default=4, help="exact mode: intervals per window (default 4)")
    s.add_argument("--steady-rtol", type=float, default=1e-3, help="exact mode: periodicity tolerance (default 1e-3)")
    s.add_argument(
        "--contact-smoothing",
        type=float,
        default=0.0,
        help="solid wheels: n.v ramp width, m/s (default 0: thesis step)",
    )
    s.add_argument(
        "--direction-smoothing",
        type=float,
        default=0.0,
        help="force direction from v / sqrt(|v|^2 + eps^2), eps in m/s (default 0: thesis)",
    )
    s.add_argument("--max-steps", type=int, default=2_000_000, help="step budget (default 2e6)")
    s.add_argument(
        "--sink-limit", type=float, default=None, help="axle depth that counts as sunk, m (default 10 outer radii)"
    )


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rft", description="Resistive Force Theory wheel simulations (Slonaker 2015).")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sim = sub.add_parser("simulate", help="simulate one wheel at one condition and print the steady-state averages")
    _add_run_arguments(sim)
    out = sim.add_argument_group("output")
    out.add_argument("--json", action="store_true", help="print the result as JSON")
    out.add_argument("--trajectory", metavar="FILE.nc", help="write the trajectory as NetCDF")
    anim = sub.add_parser(
        "animate",
        help="animate one wheel driving through the sand (A.1, A.3) as GIF (+ MP4)",
        description="Simulate like `rft simulate` (same flags; --duration is the simulated time) "
        "and draw the wheel with each buried segment's velocity (red) and force (blue).",
    )
    _add_run_arguments(anim)
    a = anim.add_argument_group("animation")
    a.add_argument("--output", required=True, metavar="FILE.gif", help="GIF to write (the MP4 goes beside it)")
    a.add_argument("--fps", type=float, default=10.0, help="frames per second of playback (default 10)")
    a.add_argument(
        "--frames",
        type=int,
        default=None,
        help="frames spread evenly over the simulated time (default: one per 1/fps of it, real time)",
    )
    a.add_argument("--mp4", action="store_true", help="also write an MP4 (needs ffmpeg on PATH)")
    a.add_argument(
        "--stride", type=int, default=1, help="draw every stride-th buried segment's arrows (default 1: all)"
    )
    a.add_argument("--dpi", type=float, default=80.0, help="resolution of the 6.4 x 4 in frames (default 80)")
    a.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    ver = sub.add_parser("verify-archive", help="check a results archive: checksums, manifest, NetCDF files open")
    ver.add_argument("archive", metavar="FILE", help="a .tar.gz written by rftcore.output.archive.write_archive")
    opn = sub.add_parser(
        "open-archive",
        help="list the datasets of a results archive with their dimensions",
        description="In Python: rftcore.output.archive.open_archive(FILE) -> {member path: xarray.Dataset}.",
    )
    opn.add_argument("archive", metavar="FILE", help="a .tar.gz written by rftcore.output.archive.write_archive")
    return parser


def _require(parser, args, *names):
    for name in names:
        if getattr(args, name) is None:
            parser.error(f"--{name.replace('_', '-')} is required for design {args.design!r}")


def _geometry(parser, args):
    seg = (
        {}
        if args.segments is None
        else (
            {"n_segments": args.segments}
            if args.design in ("superball", "cylinder")
            else {"segments_per_bar": args.segments}
        )
    )
    if args.design == "four-spoke":
        if args.bend_angle is None and args.bend_angle_deg is None:
            parser.error("--bend-angle-deg (or --bend-angle) is required for design 'four-spoke'")
        _require(parser, args, "length")
        theta = args.bend_angle if args.bend_angle is not None else args.bend_angle_deg * DEG
        return geo.four_spoke(theta, args.length, **seg)
    if args.design == "superball":
        _require(parser, args, "chi", "radius")
        return geo.superball(args.chi, args.radius, **seg)
    if args.design == "cylinder":
        _require(parser, args, "radius")
        return geo.cylinder(args.radius, **seg)
    _require(parser, args, "height", "vertex_depth")
    offset = args.vertex_offset if args.vertex_offset is not None else 0.15 * args.height
    return geo.triangle_wheel(args.vertex_depth, args.height, offset, **seg)


def _flag_error(parser, exc: ValueError, given: dict | None = None):
    """Exit 2 naming the flag of the field the message starts with (``given`` maps fields to the flag used)."""
    message = str(exc)
    field = message.split(" ", 1)[0].split(".")[-1]
    flag = (given or {}).get(field) or _FLAG_OF.get(field)
    parser.error(f"{flag}: {message}" if flag else message)


def _inputs(sub, args):
    """Geometry, conditions and solver settings from the shared flags (exit 2 naming the flag)."""
    # fields with two spellings: name the flag that was given
    given = {
        "bend_angle": "--bend-angle" if args.bend_angle is not None else "--bend-angle-deg",
        "width": "--vertex-offset" if args.design == "triangle" else "--width",
    }
    try:
        geometry = _geometry(sub, args)
    except ValueError as exc:
        _flag_error(sub, exc, given)
    given = {"omega": "--omega" if args.omega is not None else "--omega-deg-per-s"}
    try:
        omega = args.omega if args.omega is not None else args.omega_deg_per_s * DEG
        conditions = Conditions(
            omega=omega,
            mass=args.mass,
            width=args.width,
            gravity=args.gravity,
            drawbar=args.drawbar,
            spring_mass=args.spring_mass,
            medium=GENERIC_SAND.with_zeta_hat(args.zeta_hat),
            initial_axle_height=args.initial_height,
        ).validate()
        solver = SolverSettings(
            averaging=args.averaging,
            crossings=args.crossings,
            periods=args.periods,
            steady_rtol=args.steady_rtol,
            rtol=args.rtol,
            atol=args.atol,
            duration=args.duration,
            max_step=args.max_step,
            contact_smoothing=args.contact_smoothing,
            direction_smoothing=args.direction_smoothing,
            max_steps=args.max_steps,
            sink_limit=args.sink_limit,
        ).validate()
    except ValueError as exc:
        _flag_error(sub, exc, given)
    return geometry, conditions, solver


def _simulate(sub, args) -> int:
    geometry, conditions, solver = _inputs(sub, args)
    result = simulate(geometry, conditions, solver, trajectory=bool(args.trajectory))
    if args.trajectory:
        result.trajectory.to_netcdf(args.trajectory, engine="netcdf4")
    if args.json:
        print(json.dumps(result.to_dict(), allow_nan=True))
    else:
        print(f"status              {result.status.name.lower()} ({result.status.description})")
        print(f"v_avg               {result.v_avg:.6g} m/s")
        print(f"power_avg           {result.power_avg:.6g} W")
        print(f"slip                {result.slip:.6g}")
        print(f"cost_of_transport   {result.cost_of_transport:.6g}")
        print(f"axle_height_avg     {result.axle_height_avg:.6g} m")
        print(
            f"window              t = {result.t_first:.6g} .. {result.t_last:.6g} s "
            f"({result.averaging} averaging, {result.n_markers} crossings)"
        )
    return 0 if result.status == 0 else 1


def _animate(sub, args) -> int:
    formats = ("gif", "mp4") if args.mp4 else ("gif",)
    try:  # before the simulation: a bad option should not cost a run
        animations.check_options(args.output, args.fps, args.frames, args.stride, args.dpi, formats)
    except ValueError as exc:
        _flag_error(sub, exc)
    geometry, conditions, solver = _inputs(sub, args)
    try:
        animations.check_options(
            args.output,
            args.fps,
            args.frames,
            args.stride,
            args.dpi,
            formats,
            t_end=solver.resolved_duration(conditions.omega),
        )
    except ValueError as exc:
        _flag_error(sub, exc)
    info = animations.animate(
        geometry,
        conditions,
        solver,
        args.output,
        fps=args.fps,
        frames=args.frames,
        stride=args.stride,
        formats=formats,
        dpi=args.dpi,
        progress=not args.quiet,
    )
    vx, _, x, z, _ = info.final_state
    print(
        f"wrote {', '.join(str(p) for p in info.paths)}: {info.frames} frames to t = {info.t_end:g} s "
        f"(status {info.status.name.lower()}; final x = {x:.4g} m, z = {z:.4g} m, v_x = {vx:.4g} m/s)"
    )
    return 0 if info.status == 0 else 1


def _verify_archive(args) -> int:
    problems, files = inspect_archive(args.archive)
    if problems:
        more = f" (and {len(problems) - 1} more problems)" if len(problems) > 1 else ""
        print(f"{args.archive}: BAD: {problems[0]}{more}", file=sys.stderr)
        return 1
    print(f"{args.archive}: OK, {len(files)} files verified")
    return 0


def _open_archive(args) -> int:
    try:
        datasets = open_archive(args.archive)
    except (OSError, ValueError) as exc:
        print(f"{args.archive}: {exc}", file=sys.stderr)
        return 1
    for name, ds in datasets.items():
        dims = ", ".join(f"{d}={n}" for d, n in ds.sizes.items()) or "scalar"
        print(f"{name}: dims ({dims}); {len(ds.data_vars)} variables")
    print(f"{len(datasets)} datasets; in Python: rftcore.output.archive.open_archive({args.archive!r})")
    return 0


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    sub = parser._subparsers._group_actions[0].choices[args.command]
    if args.command == "simulate":
        return _simulate(sub, args)
    if args.command == "animate":
        return _animate(sub, args)
    if args.command == "verify-archive":
        return _verify_archive(args)
    return _open_archive(args)


if __name__ == "__main__":
    sys.exit(main())
