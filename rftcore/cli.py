"""Command line: ``rft simulate DESIGN [flags]`` (SI units; ``*-deg`` flags for angles),
``rft animate DESIGN [flags] --output FILE.gif``, ``rft verify-archive FILE``, ``rft open-archive FILE``.

Bad input exits with code 2 and a one-line message naming the flag (the spelling given), before anything is
simulated or written: output paths (``--trajectory``, ``animate --output``) are checked first, and a flag that
does not apply to the design is refused.  The flags use the config's names (``--tread-width``,
``--triangle-width``); the older ``--width`` and ``--vertex-offset`` still work, hidden from the help.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import os
import sys
from pathlib import Path

from rftcore import __version__
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import simulate
from rftcore.model import geometry as geo
from rftcore.model.media import GENERIC_SAND
from rftcore.model.units import DEG
from rftcore.output.archive import inspect_archive, open_archive, verify_archive
from rftcore.output.netcdf import write_netcdf
from rftcore.studies import animations

SOLID = ("superball", "cylinder")
#: The CLI's contact smoothing for the solid designs, m/s: the regularised contact rule of the superball study
#: (config ``superball.contact_smoothing``).  ``--contact-smoothing 0`` is the thesis' step rule.
SOLID_CONTACT_SMOOTHING = 1e-4
#: Design flags (by dest) and the designs they apply to; given for another design, they are refused.
DESIGN_FLAGS = {
    "bend_angle_deg": ("four-spoke",),
    "bend_angle": ("four-spoke",),
    "length": ("four-spoke",),
    "chi": ("superball",),
    "radius": SOLID,
    "height": ("triangle",),
    "vertex_depth": ("triangle",),
    "triangle_width": ("triangle",),
    "contact_smoothing": SOLID,
}
#: Old flag -> its new name: still accepted, hidden from the help.
DEPRECATED = {"--width": "--tread-width", "--vertex-offset": "--triangle-width"}

# API field -> flag, for error messages.
_FLAG_OF = {
    "bend_angle": "--bend-angle-deg",
    "length": "--length",
    "radius": "--radius",
    "chi": "--chi",
    "height": "--height",
    "vertex_depth": "--vertex-depth",
    "width": "--tread-width",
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


class _Formatter(argparse.HelpFormatter):
    """argparse's help, without the deprecated spellings of a flag."""

    def _format_action_invocation(self, action):
        shown = [o for o in action.option_strings if o not in DEPRECATED]
        if action.option_strings and shown != action.option_strings:
            action = copy.copy(action)
            action.option_strings = shown
        return super()._format_action_invocation(action)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", _Formatter)
        super().__init__(*args, **kwargs)

    def error(self, message):  # one line, exit 2 (argparse's own convention)
        self.exit(2, f"{self.prog}: error: {message}\n")


class _Spelled(argparse._StoreAction):
    """Store the value and remember which spelling of the flag was given: errors name that one."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        namespace.spelling = {**getattr(namespace, "spelling", {}), self.dest: option_string}


def _spelling(args, dest, default):
    return getattr(args, "spelling", {}).get(dest) or default


def _crossings(text):
    try:
        u, v = (int(p) for p in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected two integers U,V (e.g. 3,6)") from None
    return (u, v)


def _add_run_arguments(sim):
    """The design, condition and solver flags shared by ``simulate`` and ``animate``."""
    sim.add_argument("design", choices=geo.DESIGNS, help="wheel design")
    g = sim.add_argument_group("design (SI; each flag applies to the designs named)")
    angle = g.add_mutually_exclusive_group()
    angle.add_argument(
        "--bend-angle-deg", type=float, help="spoke bend angle theta, deg, in (0, 360) (four-spoke; Fig. 2-1)"
    )
    angle.add_argument("--bend-angle", type=float, help="spoke bend angle theta, rad, in (0, 2 pi) (four-spoke)")
    g.add_argument("--length", type=float, help="half spoke length L (axle to hinge), m (four-spoke)")
    g.add_argument("--chi", type=float, help="superball shape parameter chi (eq. 2.1), > 0 (superball)")
    g.add_argument("--radius", type=float, help="superball radius R, m (superball, cylinder)")
    g.add_argument("--height", type=float, help="tread height H (axle to tip), m (triangle)")
    g.add_argument("--vertex-depth", type=float, help="tread vertex depth along the tread, m, in (0, H) (triangle)")
    g.add_argument(
        "--triangle-width",
        "--vertex-offset",
        dest="triangle_width",
        action=_Spelled,
        type=float,
        default=None,
        help="triangle width: the tread vertex's offset from the tread axis, m (triangle; config "
        "triangle_wheel.width; default 0.15 H; old name --vertex-offset)",
    )
    g.add_argument(
        "--segments",
        type=int,
        default=None,
        help="segments per bar (four-spoke, triangle) or around the rim (superball, cylinder: a multiple of 4)",
    )
    c = sim.add_argument_group("conditions (SI)")
    c.add_argument(
        "--tread-width",
        "--width",
        dest="tread_width",
        action=_Spelled,
        type=float,
        required=True,
        help="tread width D into the plane, m (config tread_width; old name --width)",
    )
    c.add_argument("--mass", type=float, required=True, help="wheel mass m, kg")
    om = c.add_mutually_exclusive_group(required=True)
    om.add_argument(
        "--omega",
        type=float,
        help="rotation rate (clockwise), rad/s, > 0: the wheel turns clockwise and drives toward +x",
    )
    om.add_argument("--omega-deg-per-s", type=float, help="rotation rate (clockwise), deg/s, > 0")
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
        default=None,
        help=f"superball, cylinder: width of the n.v ramp replacing the solid-wheel rule's step, m/s (default "
        f"{SOLID_CONTACT_SMOOTHING:g}, the regularised rule of the superball study; 0 is the thesis' step rule, "
        "with which a solid wheel's contact chatters)",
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
    parser.add_argument("--version", action="version", version=f"rft (rftcore) {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sim = sub.add_parser("simulate", help="simulate one wheel at one condition and print the steady-state averages")
    _add_run_arguments(sim)
    out = sim.add_argument_group("output")
    out.add_argument("--json", action="store_true", help="print the result as JSON")
    out.add_argument(
        "--trajectory", metavar="FILE.nc", help="write the trajectory as NetCDF (a .nc file in an existing folder)"
    )
    anim = sub.add_parser(
        "animate",
        help="animate one wheel driving through the sand (A.1, A.3) as GIF (+ MP4)",
        description="Simulate like `rft simulate` (same flags; --duration is the simulated time) "
        "and draw the wheel with each buried segment's velocity (red) and force (blue).",
    )
    _add_run_arguments(anim)
    a = anim.add_argument_group("animation")
    a.add_argument(
        "--output",
        required=True,
        metavar="FILE.gif",
        help="GIF to write, in an existing folder (the MP4 goes beside it)",
    )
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
    opn.add_argument(
        "--no-verify",
        action="store_true",
        help="open without verifying the whole archive first (warns on stderr; each NetCDF file's checksum is "
        "still compared as it opens)",
    )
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
    offset = args.triangle_width if args.triangle_width is not None else 0.15 * args.height
    return geo.triangle_wheel(args.vertex_depth, args.height, offset, **seg)


def _flag_error(parser, exc: ValueError, given: dict | None = None):
    """Exit 2 naming the flag of the field the message starts with (``given`` maps fields to the flag used)."""
    message = str(exc)
    field = message.split(" ", 1)[0].split(".")[-1]
    flag = (given or {}).get(field) or _FLAG_OF.get(field)
    parser.error(f"{flag}: {message}" if flag else message)


def _flag_name(parser, dest):
    """The current name of the flag of ``dest`` (its first option string)."""
    action = next(a for a in parser._actions if a.dest == dest)
    return action.option_strings[0]


def _check_design_flags(sub, args):
    """Refuse a flag that does not apply to the design, naming the designs it applies to."""
    for dest, designs in DESIGN_FLAGS.items():
        if getattr(args, dest) is not None and args.design not in designs:
            flag = _spelling(args, dest, _flag_name(sub, dest))
            which = f"design {designs[0]}" if len(designs) == 1 else f"designs {', '.join(designs)}"
            sub.error(f"{flag}: applies to {which} only, not to {args.design!r}")


def _check_angles(sub, args):
    """The rate and the ``*-deg`` flags, in the unit given (the API's messages speak in radians)."""
    deg = args.bend_angle_deg
    if deg is not None and not (math.isfinite(deg) and 0.0 < deg < 360.0):
        sub.error(f"--bend-angle-deg = {deg:g} deg: must be a finite angle in (0, 360) deg, exclusive")
    turn = "the wheel turns clockwise and drives toward +x"
    for flag, value, unit in (("--omega", args.omega, "rad/s"), ("--omega-deg-per-s", args.omega_deg_per_s, "deg/s")):
        if value is not None and not (math.isfinite(value) and value > 0.0):
            sub.error(f"{flag} = {value:g} {unit}: must be a finite number > 0 {unit} ({turn})")


def _check_output_path(sub, flag, path, suffix):
    """Exit 2 naming ``flag`` unless ``path`` ends in ``suffix`` and its folder exists and is writable."""
    p = Path(path)
    folder = p.parent
    where = f"{flag}: path = {str(path)!r}"
    if p.suffix.lower() != suffix:
        sub.error(f"{where}: must end in {suffix}")
    if not folder.is_dir():
        sub.error(f"{where}: folder {str(folder)!r} does not exist")
    if p.is_dir():
        sub.error(f"{where}: is a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        sub.error(f"{where}: folder {str(folder)!r} is not writable")


def _inputs(sub, args):
    """Geometry, conditions and solver settings from the shared flags (exit 2 naming the flag)."""
    _check_design_flags(sub, args)
    _check_angles(sub, args)
    # fields with two spellings: name the flag that was given
    given = {
        "bend_angle": "--bend-angle" if args.bend_angle is not None else "--bend-angle-deg",
        "width": _spelling(args, "triangle_width", "--triangle-width"),
    }
    try:
        geometry = _geometry(sub, args)
    except ValueError as exc:
        _flag_error(sub, exc, given)
    given = {
        "omega": "--omega" if args.omega is not None else "--omega-deg-per-s",
        "width": _spelling(args, "tread_width", "--tread-width"),
    }
    smoothing = args.contact_smoothing
    if smoothing is None:
        smoothing = SOLID_CONTACT_SMOOTHING if args.design in SOLID else 0.0
    try:
        omega = args.omega if args.omega is not None else args.omega_deg_per_s * DEG
        conditions = Conditions(
            omega=omega,
            mass=args.mass,
            width=args.tread_width,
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
            contact_smoothing=smoothing,
            direction_smoothing=args.direction_smoothing,
            max_steps=args.max_steps,
            sink_limit=args.sink_limit,
        ).validate()
    except ValueError as exc:
        _flag_error(sub, exc, given)
    return geometry, conditions, solver


def _finite_or_none(value):
    return None if isinstance(value, float) and not math.isfinite(value) else value


def status_text(status) -> str:
    """A status's name, with its description only where that says more (and without repeating the name)."""
    name = status.name.lower()
    desc = status.description
    for said in (name, name.replace("_", " ")):
        if desc == said:
            return name
        if desc.startswith(f"{said}: "):
            desc = desc[len(said) + 2 :]
    return f"{name} ({desc})"


def _simulate(sub, args) -> int:
    if args.trajectory is not None:  # before the simulation: a bad path should not cost a run
        _check_output_path(sub, "--trajectory", args.trajectory, ".nc")
    geometry, conditions, solver = _inputs(sub, args)
    result = simulate(geometry, conditions, solver, trajectory=args.trajectory is not None)
    failed = None
    if args.trajectory is not None:
        try:
            write_netcdf(result.trajectory, args.trajectory)
        except OSError as exc:  # after the checks, e.g. a full disk: the result is still printed
            failed = f"{sub.prog}: error: --trajectory: could not write {args.trajectory!r}: {exc}"
    _print_result(result, args.json)
    if failed:
        print(failed, file=sys.stderr)
        return 1
    return 0 if result.status == 0 else 1


def _print_result(result, as_json):
    if as_json:  # strict JSON: NaN and infinities become null
        print(json.dumps({k: _finite_or_none(v) for k, v in result.to_dict().items()}, allow_nan=False))
    else:
        print(f"status              {status_text(result.status)}")
        print(f"v_avg               {result.v_avg:.6g} m/s")
        print(f"power_avg           {result.power_avg:.6g} W")
        print(f"slip                {result.slip:.6g}")
        print(f"cost_of_transport   {result.cost_of_transport:.6g}")
        print(f"axle_height_avg     {result.axle_height_avg:.6g} m")
        print(
            f"window              t = {result.t_first:.6g} .. {result.t_last:.6g} s "
            f"({result.averaging} averaging, {result.n_markers} crossings)"
        )


def _animate(sub, args) -> int:
    formats = ("gif", "mp4") if args.mp4 else ("gif",)
    try:  # before the simulation: a bad option should not cost a run
        animations.check_options(args.output, args.fps, args.frames, args.stride, args.dpi, formats)
    except ValueError as exc:
        _flag_error(sub, exc)
    _check_output_path(sub, "--output", args.output, ".gif")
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
    if args.no_verify:
        print(
            f"rft open-archive: warning: {args.archive}: not verified (--no-verify); only the checksums of the "
            "NetCDF files are compared as they open",
            file=sys.stderr,
        )
    else:
        problems = verify_archive(args.archive)
        if problems:
            for problem in problems:
                print(f"{args.archive}: BAD: {problem}", file=sys.stderr)
            print(
                f"{args.archive}: not opened: {len(problems)} problem{'s' if len(problems) > 1 else ''} "
                "(rft verify-archive; --no-verify opens it anyway)",
                file=sys.stderr,
            )
            return 1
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
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv:  # no command: the usage and the commands, exit 2
        parser.print_help(sys.stderr)
        parser.exit(2)
    args = parser.parse_args(argv)
    sub = parser._subparsers._group_actions[0].choices[args.command]
    try:
        return _run(sub, args)
    except BrokenPipeError:  # stdout closed early (rft ... | head): no traceback, files already written
        try:  # Python's advice: point stdout at devnull so that the flush at exit does not fail again
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 1


def _run(sub, args) -> int:
    if args.command == "simulate":
        return _simulate(sub, args)
    if args.command == "animate":
        return _animate(sub, args)
    if args.command == "verify-archive":
        return _verify_archive(args)
    return _open_archive(args)


if __name__ == "__main__":
    sys.exit(main())
