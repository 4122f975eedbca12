"""Command line: ``rft simulate DESIGN [flags]`` (SI units; ``*-deg`` flags for angles),
``rft animate DESIGN [flags] --output FILE.gif``, ``rft forces DESIGN [flags] --sinkage H (--slip S | --vx V)
--omega W``, ``rft slip-curve DESIGN [flags] --mass M [--slips a,b,c | START:STOP:STEP] [--dynamic] [--model rft3d]``,
``rft optimise DESIGN --bounds NAME=LOW:HIGH [--objective O] [--pareto O2 | --bands] [conditions] [--json]``,
``rft sweep DESIGN [flags] --omega GRID --mass GRID [--drawbar GRID] [--gravity GRID] [--model rft3d
[--slip-angle-deg GRID]] --output FILE.nc``,
``rft verify-archive FILE``, ``rft open-archive FILE``.  DESIGN is a built-in design or the user's own:
``outline --file F.csv|.npy|.svg|.stl [--scale S]``, ``polar --r EXPR`` or ``grousered`` (docs/outlines.md).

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
import re
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from rftcore import __version__
from rftcore.analysis import design_optimisation as dopt
from rftcore.analysis.uncertainty import optimum_bands
from rftcore.api import interaction
from rftcore.api import rft3d as rft3d_api
from rftcore.api.cubes import condition_cube
from rftcore.api.settings import SOLID_CONTACT_SMOOTHING, Conditions, SolverSettings
from rftcore.api.simulation import simulate, whole_period_crossings
from rftcore.model import geometry as geo
from rftcore.model import outlines
from rftcore.model.expressions import parameter_names
from rftcore.model.media import MEDIA, load_medium
from rftcore.model.media3d import Medium3D
from rftcore.model.mesh import UNITS, extruded, from_stl
from rftcore.model.status import Status, status_summary
from rftcore.model.units import DEG
from rftcore.model.validation import check_wheel_size
from rftcore.output.archive import inspect_archive, open_archive, verify_archive
from rftcore.output.files import write_table
from rftcore.output.netcdf import provenance, write_netcdf
from rftcore.studies import animations

SOLID = ("superball", "cylinder")
#: Design flags (by dest) and the designs they apply to; given for another design, they are refused.
DESIGN_FLAGS = {
    "bend_angle_deg": ("four-spoke",),
    "bend_angle": ("four-spoke",),
    "length": ("four-spoke",),
    "chi": ("superball",),
    "radius": (*SOLID, "grousered"),
    "height": ("triangle",),
    "vertex_depth": ("triangle",),
    "triangle_width": ("triangle",),
    "contact_smoothing": (*SOLID, *outlines.USER_DESIGNS),
    "file": ("outline",),
    "scale": ("outline",),
    "section_y": ("outline",),
    "r": ("polar",),
    "segment_length": outlines.USER_DESIGNS,
    "grousers": ("grousered",),
    "grouser_height": ("grousered",),
    "grouser_thickness": ("grousered",),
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
    "drft_lambda": "--drft-lambda",
    "drft_surface_drop": "--drft-surface-drop",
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
    # the user's own outlines
    "scale": "--scale",
    "segment_length": "--segment-length",
    "section_y": "--section-y",
    "n_grousers": "--grousers",
    "thickness": "--grouser-thickness",
    # rft animate
    "path": "--output",
    "fps": "--fps",
    "frames": "--frames",
    "stride": "--stride",
    "dpi": "--dpi",
    "formats": "--mp4",
    # rft forces, rft slip-curve
    "sinkage": "--sinkage",
    "vx": "--vx",
    "slip": "--slip",
    "slips": "--slips",
    "vz": "--vz",
    "phase_average": "--phase-average",
}

# the 3D law's flags (rft forces/simulate --model rft3d, docs/rft3d.md)
_FLAG_OF.update(
    {
        "mu_int": "--mu-int",
        "mu_surf": "--mu-surf",
        "density": "--density",
        "slip_angle": "--slip-angle-deg",
        "plate_thickness": "--plate-thickness",
    }
)
#: Flags of the 3D law only: refused under --model rft2d.
RFT3D_FLAGS = ("mu_int", "mu_surf", "density", "slip_angle_deg", "plate_thickness")
#: The CLI's default medium friction for the 3D law (mu_int = mu_surf; Medium3D.matched's reading).
RFT3D_MU = 0.4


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
    _add_design_arguments(sim)
    _add_condition_and_solver_arguments(sim)


def _add_design_arguments(sim):
    """The design and its flags (``simulate``, ``animate``, ``forces``, ``slip-curve``)."""
    sim.add_argument("design", choices=(*geo.DESIGNS, *outlines.USER_DESIGNS), help="wheel design")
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
        help="segments per bar (four-spoke, triangle) or around the rim (superball, cylinder: a multiple of 4; "
        "polar: >= 8, default 200)",
    )
    u = sim.add_argument_group("your own wheel (docs/outlines.md)")
    u.add_argument(
        "--file",
        metavar="F",
        help="outline: x, z points (.csv with optional id column, .npy), an SVG drawing (.svg) or an STL mesh "
        "(.stl, axle along y: its section at --section-y); a closed outline is a solid wheel",
    )
    u.add_argument("--scale", type=float, help="outline: metres per file unit (default 1; 0.001 for millimetres)")
    u.add_argument("--section-y", type=float, help="outline, STL: the section plane y, file units (default: mid-plane)")
    u.add_argument("--r", metavar="EXPR", help="polar: radius r(phi) in m, e.g. '0.1*(1 + 0.05*cos(8*phi))'")
    u.add_argument(
        "--segment-length",
        type=float,
        help="outline, polar, grousered: longest segment, m (default: outer radius / 90; polar: --segments)",
    )
    u.add_argument("--grousers", type=int, help="grousered: number of grousers on the rim (--radius)")
    u.add_argument("--grouser-height", type=float, help="grousered: grouser height above the rim, m")
    u.add_argument("--grouser-thickness", type=float, help="grousered: grouser thickness, m")


def _add_medium_arguments(group):
    """--medium NAME / --medium-file FILE (docs/media.md)."""
    m = group.add_mutually_exclusive_group()
    m.add_argument(
        "--medium",
        choices=sorted(MEDIA),
        default=None,
        help="a medium of the catalogue data/media/ (default generic: thesis Table 1.1; docs/media.md)",
    )
    m.add_argument("--medium-file", default=None, help="a medium file (TOML, the catalogue's format; docs/media.md)")


def _medium(sub, args):
    """The medium of --medium / --medium-file, with --zeta-hat applied (exit 2 naming the flag)."""
    try:
        medium = load_medium(args.medium_file) if args.medium_file else MEDIA[args.medium or "generic"]
    except ValueError as exc:
        sub.error(f"--medium-file: {exc}")
    if not medium.verified and not getattr(args, "medium_warned", False):  # its numbers need the caveat: say so once
        args.medium_warned = True
        print(
            f"{sub.prog}: warning: medium {medium.name!r}: its coefficients are not verified against their source "
            f"({medium.reference}); docs/media.md",
            file=sys.stderr,
        )
    if args.zeta_hat is None:
        return medium
    try:
        return medium.with_zeta_hat(args.zeta_hat)
    except ValueError as exc:
        sub.error(f"--zeta-hat: {exc}")


#: A grid such as -0.5:0.9:0.05 or -1,0,1 is a value, not a flag (argparse's own test knows only plain negative
#: numbers; --slips=-0.5:0.9:0.05 works either way): the matcher of the parsers that take grids.
NEGATIVE_VALUE = re.compile(r"^-\d+$|^-\d*\.\d+$|^-[\d.]+(?:[eE][-+]?\d+)?[:,]")


def _value_grid(text):
    """A number, a list a,b,c or START:STOP:STEP (:func:`_range_values`) -> the values (``rft sweep``'s grids,
    ``rft slip-curve --slips``)."""
    if ":" in text:
        return _range_values(text)
    try:
        return [float(p) for p in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a number, a list a,b,c or START:STOP:STEP") from None


def _add_condition_and_solver_arguments(sim, grids: bool = False):
    """The conditions and solver flags; with ``grids`` (``rft sweep``) mass, omega, drawbar and gravity take a grid
    (:func:`_value_grid`) and give one dimension each where they hold more than one value."""
    number = _value_grid if grids else float
    c = sim.add_argument_group(
        "conditions (SI)" + ("; mass, omega, drawbar, gravity: V, a,b,c or START:STOP:STEP" if grids else "")
    )
    c.add_argument(
        "--tread-width",
        "--width",
        dest="tread_width",
        action=_Spelled,
        type=float,
        required=True,
        help="tread width D into the plane, m (config tread_width; old name --width)",
    )
    c.add_argument("--mass", type=number, required=True, help="wheel mass m, kg")
    om = c.add_mutually_exclusive_group(required=True)
    om.add_argument(
        "--omega",
        type=number,
        help="rotation rate (clockwise), rad/s, > 0: the wheel turns clockwise and drives toward +x",
    )
    om.add_argument("--omega-deg-per-s", type=number, help="rotation rate (clockwise), deg/s, > 0")
    c.add_argument("--gravity", type=number, default=[9.81] if grids else 9.81, help="m/s^2 (default 9.81)")
    c.add_argument(
        "--drawbar", type=number, default=[0.0] if grids else 0.0, help="drawbar force opposing +x, N (default 0)"
    )
    c.add_argument(
        "--zeta-hat",
        type=float,
        default=None,
        help="sand factor zeta_hat of eq. 2.9, overriding the medium's (default: the medium's; generic 2.576/9.81)",
    )
    _add_medium_arguments(c)
    c.add_argument(
        "--spring-mass", type=float, default=0.0, help="rig spring lift as mass, kg (A.2 Fspring; default 0)"
    )
    c.add_argument("--initial-height", type=float, default=0.0, help="initial axle height, m (default 0: A.1)")
    d = sim.add_argument_group("dynamic RFT (Agarwal et al. 2021, eq. 4; docs/model.md): both 0 is RFT")
    d.add_argument(
        "--drft-lambda",
        type=float,
        default=0.0,
        help="lambda of the inertial term lambda rho v_n^2, rho the medium's bulk density (default 0: off; paper 1)",
    )
    d.add_argument(
        "--drft-surface-drop",
        type=float,
        default=0.0,
        help="psi of the rear free-surface drop dh = psi r (r omega^2 / g) (default 0: off; paper 1)",
    )
    s = sim.add_argument_group("solver")
    s.add_argument("--duration", type=float, default=None, help="s (default: 8 turns; A.1 runs 25 s)")
    s.add_argument("--rtol", type=float, default=1e-4, help="relative tolerance (default 1e-4, A.1)")
    s.add_argument("--atol", type=float, default=1e-7, help="absolute tolerance (default 1e-7, A.1)")
    s.add_argument("--max-step", type=float, default=None, help="largest step, s (default 0.1 duration)")
    s.add_argument(
        "--averaging",
        choices=("thesis", "exact"),
        default=None,
        help="period averaging (default thesis; under --model rft3d exact, the only one)",
    )
    s.add_argument("--crossings", type=_crossings, default=(3, 6), help="thesis mode: crossings U,V (default 3,6, A.1)")
    s.add_argument(
        "--periods",
        type=_periods,
        default=SolverSettings().periods,
        help="exact mode: crossings per settled window (default 4); auto (simulate's and sweep's default): 4, and "
        "where that fails over windows that are not whole periods of the wheel, the whole-period window",
    )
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


#: ``rft slip-curve``'s slips where none are given: driving, from free rolling to nearly spinning in place.
DEFAULT_SLIPS = "0:0.9:0.05"


def _periods(text):
    """--periods: a whole number >= 1, or auto (:func:`rftcore.api.simulation.whole_period_crossings`)."""
    if text == "auto":
        return text
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a whole number >= 1 or auto")
    return value


def _range_values(text):
    """START:STOP:STEP -> the values from START to STOP (included) by STEP (:func:`_value_grid`'s ranges)."""
    try:
        start, stop, step = (float(p) for p in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected START:STOP:STEP (e.g. -0.5:0.9:0.05)") from None
    if not all(math.isfinite(x) for x in (start, stop, step)):
        raise argparse.ArgumentTypeError(f"{text!r}: START, STOP and STEP must be finite")
    if step == 0.0:
        raise argparse.ArgumentTypeError(f"{text!r}: STEP must be non-zero")
    n = math.floor((stop - start) / step + 1e-9) + 1
    if n < 1 or n > 100_000:
        raise argparse.ArgumentTypeError(f"{text!r}: STEP must lead from START to STOP in at most 100000 points")
    return [round(start + i * step, 12) for i in range(n)]


def _add_interaction_arguments(p):
    """The design and medium flags of ``forces`` and ``slip-curve`` (those of ``simulate``, where they apply)."""
    _add_design_arguments(p)
    c = p.add_argument_group("wheel and sand (SI)")
    c.add_argument(
        "--tread-width",
        "--width",
        dest="tread_width",
        action=_Spelled,
        type=float,
        required=True,
        help="tread width D into the plane, m",
    )
    c.add_argument("--gravity", type=float, default=9.81, help="m/s^2 (default 9.81)")
    c.add_argument(
        "--zeta-hat",
        type=float,
        default=None,
        help="sand factor zeta_hat of eq. 2.9, overriding the medium's (default: the medium's; generic 2.576/9.81)",
    )
    _add_medium_arguments(c)
    c.add_argument(
        "--phase-average",
        type=int,
        default=1,
        help="average over N phases of one tread period (one rim edge for a round wheel; default 1)",
    )
    c.add_argument(
        "--contact-smoothing",
        type=float,
        default=None,
        help=f"superball, cylinder: width of the n.v ramp of the solid-wheel rule, m/s (default "
        f"{SOLID_CONTACT_SMOOTHING:g}, as rft simulate; 0 is the thesis' step rule)",
    )
    c.add_argument(
        "--direction-smoothing", type=float, default=0.0, help="force direction regularisation, m/s (default 0)"
    )


def _add_rft3d_arguments(p, slip_angle=True, grid=False):
    """--model and the 3D law's flags (``forces``, ``simulate``; with ``grid``, ``sweep``'s --slip-angle-deg takes a
    grid, :func:`_value_grid`)."""
    g = p.add_argument_group("3D law (--model rft3d: Agarwal et al. 2023 on a mesh of the design; docs/rft3d.md)")
    g.add_argument(
        "--model",
        choices=("rft2d", "rft3d"),
        default="rft2d",
        help="force law: rft2d, the thesis' planar law (default), or rft3d, the 3D law on the design extruded "
        "over --tread-width",
    )
    g.add_argument(
        "--mu-int", type=float, default=None, help=f"internal friction mu_int, in (0, 0.9] (default {RFT3D_MU})"
    )
    g.add_argument("--mu-surf", type=float, default=None, help="interface friction mu_surf, <= mu_int (default mu_int)")
    g.add_argument(
        "--density",
        type=float,
        default=None,
        help="rho_c, kg/m^3 (default: the density at which a horizontal plate pushed down meets the 2D sand of "
        "--zeta-hat)",
    )
    g.add_argument(
        "--plate-thickness", type=float, default=None, help="open designs (four-spoke, triangle): plate thickness, m"
    )
    if slip_angle:
        g.add_argument(
            "--slip-angle-deg",
            type=_value_grid if grid else float,
            default=None,
            help="side-slip angle of the axle's velocity, deg, in (-90, 90)"
            + ("; V, a,b,c or START:STOP:STEP" if grid else ""),
        )


def _check_model_flags(sub, args):
    """Refuse the 3D law's flags under --model rft2d, and the 2D law's averaging window under rft3d."""
    if args.model == "rft3d":
        periods = getattr(args, "periods", None)
        if periods not in (None, "auto", sub.get_default("periods")):
            sub.error(f"--periods {periods}: applies to --model rft2d only (the 3D law averages whole tread periods)")
        for dest in ("drft_lambda", "drft_surface_drop"):
            if getattr(args, dest, 0.0):
                sub.error(f"{_flag_name(sub, dest)}: applies to --model rft2d only (the 3D law is quasi-static)")
        whole_periods = "the 3D law averages whole tread periods of the run's second half (exact averaging)"
        if getattr(args, "averaging", None) == "thesis":
            sub.error(f"--averaging thesis: applies to --model rft2d only ({whole_periods})")
        crossings = getattr(args, "crossings", None)
        if crossings not in (None, sub.get_default("crossings")):
            sub.error(f"--crossings {','.join(map(str, crossings))}: applies to --model rft2d only ({whole_periods})")
        return
    for dest in RFT3D_FLAGS:
        if getattr(args, dest, None) is not None:
            sub.error(f"{_flag_name(sub, dest)}: applies to --model rft3d only")


def _medium3d(sub, args) -> Medium3D:
    """The 3D medium from the flags (ValueError naming the field)."""
    mu_int = RFT3D_MU if args.mu_int is None else args.mu_int
    mu_surf = mu_int if args.mu_surf is None else args.mu_surf
    return Medium3D.from_settings(mu_int, mu_surf, args.density, _medium(sub, args))


def _mesh_and_medium(sub, args, geometry):
    """The design's mesh and the 3D medium from the flags (exit 2 naming the flag)."""
    given = {"width": _spelling(args, "tread_width", "--tread-width")}
    try:
        medium = _medium3d(sub, args)
        mesh = _stl_mesh(sub, args, geometry) or extruded(
            geometry, args.tread_width, plate_thickness=args.plate_thickness
        )
    except ValueError as exc:
        _flag_error(sub, exc, given)
    return mesh, medium


#: STL scales the 3D law reads (--scale, metres per file unit) and their units (rftcore.model.mesh.UNITS).
_STL_SCALES = {factor: name for name, factor in UNITS.items()}
#: An STL wheel's width (along the axle) and --tread-width agree to this, relative.
STL_WIDTH_RTOL = 1e-6


def _stl_mesh(sub, args, geometry):
    """An outline STL under the 3D law: the file's own mesh (crown, lugs across the width), not its mid-plane
    section extruded; None for every other design.  --tread-width must be the mesh's width (exit 2 otherwise)."""
    if args.design != "outline" or Path(args.file).suffix.lower() != ".stl":
        return None
    scale = 1.0 if args.scale is None else args.scale
    if scale not in _STL_SCALES:
        sub.error(
            f"--scale = {scale:g}: the 3D law reads an STL in m, cm, mm or in (--scale "
            + ", ".join(f"{factor:g}" for factor in _STL_SCALES)
            + ")"
        )
    mesh = from_stl(args.file, _STL_SCALES[scale], design="outline", symmetry=geometry.symmetry)
    if not abs(args.tread_width - mesh.width) <= STL_WIDTH_RTOL * mesh.width:
        sub.error(
            f"--tread-width = {args.tread_width:g} m: the 3D law loads the STL's own mesh, {mesh.width:.6g} m wide "
            f"along the axle; give --tread-width {mesh.width:.6g}"
        )
    return mesh


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rft", description="Resistive Force Theory wheel simulations (Slonaker 2015).")
    parser.add_argument("--version", action="version", version=f"rft (rftcore) {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sim = sub.add_parser("simulate", help="simulate one wheel at one condition and print the steady-state averages")
    _add_run_arguments(sim)
    _add_rft3d_arguments(sim)
    sim.set_defaults(periods="auto")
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
    frc = sub.add_parser(
        "forces",
        help="quasi-static loads from the sand on a wheel held at one state (sinkage, velocity, rotation)",
        description="The RFT loads at a prescribed state (docs/interaction.md): fx (N, + toward +x), fz (N, + up), "
        "torque (N m, the drive torque: power = torque omega) and the segments in contact.",
    )
    _add_interaction_arguments(frc)
    st = frc.add_argument_group("state (SI)")
    st.add_argument("--sinkage", type=float, required=True, help="depth h of the lowest point, m (axle at R_out - h)")
    v = st.add_mutually_exclusive_group(required=True)
    v.add_argument("--slip", type=float, help="slip s = 1 - vx / (omega R_out) (needs --omega > 0)")
    v.add_argument("--vx", type=float, help="horizontal axle velocity, m/s")
    st.add_argument(
        "--omega", type=float, required=True, help="rotation rate (clockwise), rad/s, >= 0 (0: translation)"
    )
    st.add_argument("--vz", type=float, default=0.0, help="vertical axle velocity, m/s, + up (default 0)")
    st.add_argument("--phase-deg", type=float, default=0.0, help="rotation phase, deg, clockwise (default 0)")
    frc.add_argument("--json", action="store_true", help="print {fx, fz, torque, n_contact} as JSON (SI)")
    _add_rft3d_arguments(frc)
    slc = sub.add_parser(
        "slip-curve",
        help="drawbar pull, sinkage, torque and efficiency against slip: quasi-static, optionally dynamic",
        description="At each slip of the grid the sinkage at which fz carries (m - spring mass) g, and the loads "
        "there (docs/interaction.md); with --dynamic also free-wheel simulations under those drawbar pulls.",
    )
    _add_interaction_arguments(slc)
    slc._negative_number_matcher = NEGATIVE_VALUE
    sc = slc.add_argument_group("load and slips (SI)")
    sc.add_argument("--mass", type=float, required=True, help="wheel mass m, kg")
    sc.add_argument("--spring-mass", type=float, default=0.0, help="rig spring lift as mass, kg (default 0)")
    sc.add_argument("--omega", type=float, default=1.0, help="rotation rate (clockwise), rad/s, > 0 (default 1)")
    sc.add_argument("--vz", type=float, default=0.0, help="vertical axle velocity, m/s (quasi-static; default 0)")
    sc.add_argument(
        "--slips",
        type=_value_grid,
        default=DEFAULT_SLIPS,
        metavar="GRID",
        help=f"slip grid: a,b,c or START:STOP:STEP, stop included (default {DEFAULT_SLIPS}: driving slips; "
        "negative slips brake)",
    )
    sc.add_argument(
        "--dynamic",
        action="store_true",
        help="also simulate the free wheel (exact averaging) under each quasi-static drawbar pull and report its "
        "steady slip, sinkage and torque (a round wheel needs a ramp of about --contact-smoothing 0.01 to settle; "
        "with --model rft3d the 3D law's planar runs, side slip held at --slip-angle-deg)",
    )
    sc.add_argument("--threads", type=int, default=1, help="threads for --dynamic (default 1)")
    sc.add_argument("--quiet", action="store_true", help="no progress counter of the --dynamic runs on stderr")
    so = slc.add_mutually_exclusive_group()
    so.add_argument(
        "--json", action="store_true", help="print the curves as JSON (SI, their units under 'units'; NaN as null)"
    )
    so.add_argument(
        "--csv",
        metavar="FILE.csv",
        help="write the curves as CSV, units in the column names (a .csv file in an existing folder)",
    )
    _add_rft3d_arguments(slc)
    _add_optimise_parser(sub)
    swp = sub.add_parser(
        "sweep",
        help="one wheel (any design, your own outline too) over grids of omega, mass, drawbar and gravity (and the "
        "side-slip angle under --model rft3d), as a NetCDF cube",
        description="Simulate the wheel at every point of the grids (one batched call; Ctrl-C leaves no file) and "
        "write a CF-1.10 NetCDF cube: one dimension per condition given more than one value, every field with units "
        "and long names, failed points NaN with their status. Exits 1 when some point is not ok (the cube is "
        "written).",
    )
    swp._negative_number_matcher = NEGATIVE_VALUE
    _add_design_arguments(swp)
    _add_condition_and_solver_arguments(swp, grids=True)
    _add_rft3d_arguments(swp, grid=True)
    # as the workflow's cubes: the settled average, the thesis window beside it; whole periods where 4 are not
    swp.set_defaults(averaging="exact", periods="auto")
    sw = swp.add_argument_group("output")
    sw.add_argument(
        "--output", "-o", required=True, metavar="FILE.nc", help="the cube (a .nc file in an existing folder)"
    )
    sw.add_argument("--threads", type=int, default=1, help="threads (default 1; numbers do not depend on it)")
    sw.add_argument("--quiet", action="store_true", help="no progress counter on stderr")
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


def _user_geometry(parser, args):
    """An outline, polar or grousered wheel from its flags (model/outlines.py)."""
    if args.design == "outline":
        _require(parser, args, "file")
        if args.segments is not None:
            parser.error("--segments: applies to the built-in designs and polar; give --segment-length for 'outline'")
        scale = 1.0 if args.scale is None else args.scale
        return outlines.load_outline(args.file, scale, args.segment_length, args.section_y, scale_flag="--scale")
    if args.design == "polar":
        _require(parser, args, "r")
        n = 200 if args.segments is None else args.segments
        # optimise: the formula's parameters at a wheel within their --bounds (checks before any search)
        return outlines.polar(args.r, n, args.segment_length, what="--r", values=getattr(args, "r_values", None))
    _require(parser, args, "radius", "grousers", "grouser_height", "grouser_thickness")
    if args.segments is not None:
        parser.error("--segments: applies to the built-in designs and polar; give --segment-length for 'grousered'")
    return outlines.grousered(
        args.radius, args.grousers, args.grouser_height, args.grouser_thickness, segment_length=args.segment_length
    )


def _geometry(parser, args):
    if args.design in outlines.USER_DESIGNS:
        return _user_geometry(parser, args)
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


def _check_threads(sub, args):
    """--threads: an integer >= 1 (exit 2 naming the flag)."""
    if not (isinstance(args.threads, int) and args.threads >= 1):
        sub.error(f"--threads = {args.threads}: must be an integer >= 1")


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


#: The flag that sets each design's size (named when the wheel is too large: a size typed in mm).
SIZE_FLAGS = {
    "four-spoke": "--length",
    "superball": "--radius",
    "cylinder": "--radius",
    "triangle": "--height",
    "outline": "--scale",
    "polar": "--r",
    "grousered": "--radius",
}


def _flagged_geometry(sub, args):
    """The design's geometry from its flags; a bad value exits 2 naming the flag as the user spelled it."""
    given = {
        "bend_angle": "--bend-angle" if args.bend_angle is not None else "--bend-angle-deg",
        "width": _spelling(args, "triangle_width", "--triangle-width"),
        **({"height": "--grouser-height"} if args.design == "grousered" else {}),
    }
    try:
        geometry = _geometry(sub, args)
    except ValueError as exc:
        _flag_error(sub, exc, given)
    try:
        check_wheel_size("the wheel's outer radius", geometry.outer_radius)
    except ValueError as exc:
        sub.error(f"{SIZE_FLAGS[args.design]}: {exc}")
    if getattr(args, "tread_width", None) is not None:
        try:
            check_wheel_size(_spelling(args, "tread_width", "--tread-width"), args.tread_width)
        except ValueError as exc:
            sub.error(str(exc))
    return geometry


def _contact_smoothing(args, geometry=None) -> float:
    """--contact-smoothing, or its default: the regularised rule for solid designs, the thesis' step otherwise."""
    if args.contact_smoothing is not None:
        return args.contact_smoothing
    return SOLID_CONTACT_SMOOTHING if args.design in SOLID or getattr(geometry, "solid", False) else 0.0


def _inputs(sub, args):
    """Geometry, conditions and solver settings from the shared flags (exit 2 naming the flag)."""
    _check_design_flags(sub, args)
    _check_angles(sub, args)
    if args.periods == "auto" and args.command not in ("simulate", "sweep"):
        sub.error("--periods auto: applies to simulate and sweep; give a whole number")
    # fields with two spellings: name the flag that was given
    geometry = _flagged_geometry(sub, args)
    given = {
        "omega": "--omega" if args.omega is not None else "--omega-deg-per-s",
        "width": _spelling(args, "tread_width", "--tread-width"),
    }
    smoothing = _contact_smoothing(args, geometry)
    medium = _medium(sub, args)
    try:
        omega = args.omega if args.omega is not None else args.omega_deg_per_s * DEG
        conditions = Conditions(
            omega=omega,
            mass=args.mass,
            width=args.tread_width,
            gravity=args.gravity,
            drawbar=args.drawbar,
            spring_mass=args.spring_mass,
            medium=medium,
            initial_axle_height=args.initial_height,
            drft_lambda=args.drft_lambda,
            drft_surface_drop=args.drft_surface_drop,
        ).validate()
        solver = SolverSettings(
            averaging=args.averaging or "thesis",
            crossings=args.crossings,
            periods=SolverSettings().periods if args.periods == "auto" else args.periods,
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
    _check_model_flags(sub, args)
    if args.model == "rft3d":
        return _simulate3d(sub, args)
    if args.trajectory is not None:  # before the simulation: a bad path should not cost a run
        _check_output_path(sub, "--trajectory", args.trajectory, ".nc")
    geometry, conditions, solver = _inputs(sub, args)
    result = simulate(geometry, conditions, solver, trajectory=args.trajectory is not None)
    widened = None
    if args.periods == "auto" and result.status == Status.NO_STEADY_STATE:
        widened = whole_period_crossings(geometry, conditions.omega, solver, result.n_markers, result.t_reached)
        if widened is not None:  # windows of whole periods of the wheel (docs/outlines.md)
            result = simulate(
                geometry, conditions, replace(solver, periods=widened), trajectory=result.trajectory is not None
            )
    failed = None
    if args.trajectory is not None:
        record = {"command": ["rft", *args.argv], "design": geometry.design, "medium": conditions.medium.name}
        attrs = {**provenance(None), "config_json": json.dumps(record)}  # as rft sweep's cubes
        try:
            write_netcdf(result.trajectory, args.trajectory, attrs)
        except OSError as exc:  # after the checks, e.g. a full disk: the result is still printed
            failed = f"{sub.prog}: error: --trajectory: could not write {args.trajectory!r}: {exc}"
    _print_result(result, args.json)
    if widened is not None:
        outcome = (
            f"averaged over windows of {widened}"
            if result.status == Status.OK
            else f"windows of {widened} did not settle either ({result.status.name.lower()})"
        )
        print(
            f"{sub.prog}: note: windows of {solver.periods} crossings are not whole periods of this wheel (its lobes "
            f"are not exact copies); {outcome} (--periods auto)",
            file=sys.stderr,
        )
    hint = _periods_hint(geometry, solver, conditions.omega, result.status, result.n_markers, result.t_reached)
    if hint and args.periods != "auto":
        print(f"{sub.prog}: note: {hint}", file=sys.stderr)
    if failed:
        print(failed, file=sys.stderr)
        return 1
    return 0 if result.status == 0 else 1


def _periods_hint(geometry, solver, omega, status, n_markers, t_reached) -> str | None:
    """Where the settled check failed over windows of --periods crossings that are not a whole number of the wheel's
    periods (several crossings per period: lobes that are not exact copies), the --periods that would be."""
    if status != Status.NO_STEADY_STATE:
        return None
    periods = whole_period_crossings(geometry, omega, solver, n_markers, t_reached)
    if periods is None:
        return None
    return (
        f"no steady state over windows of --periods {solver.periods} crossings, but the wheel repeats itself only "
        f"every few crossings (about {n_markers} in {t_reached:.3g} s): windows that are not whole periods "
        f"disagree; try --periods {periods} (or --periods auto)"
    )


def _simulate3d(sub, args) -> int:
    """``rft simulate --model rft3d``: planar dynamics under the 3D law (docs/rft3d.md); F_y, M_x, M_z reported."""
    if args.trajectory is not None:
        sub.error("--trajectory: not available with --model rft3d")
    angle = _slip_angle(sub, args)
    geometry, conditions, solver = _inputs(sub, args)
    mesh, medium = _mesh_and_medium(sub, args, geometry)
    # the 3D dynamics average over whole tread periods of the second half of the run (exact mode's duration)
    try:
        result = rft3d_api.simulate(
            mesh, conditions, replace(solver, averaging="exact"), medium=medium, slip_angle=angle * DEG
        )
    except ValueError as exc:  # what the 3D run refuses before any step (a duration under two tread periods)
        _flag_error(sub, exc)
    out = {k: (v.name.lower() if k == "status" else v) for k, v in result.items()}
    out["status_code"] = int(result["status"])
    if args.json:
        print(json.dumps({k: _finite_or_none(v) for k, v in out.items()}, allow_nan=False))
    else:
        print(f"status              {status_text(result['status'])}")
        for key, unit in (("v_avg", "m/s"), ("power_avg", "W"), ("slip", ""), ("axle_height_avg", "m")):
            print(f"{key:<20}{result[key]:.6g} {unit}".rstrip())
        for key, unit in (("fy_avg", "N"), ("mx_avg", "N m"), ("mz_avg", "N m")):
            print(f"{key:<20}{result[key]:.6g} {unit} (reported, not integrated)")
        print(f"window              t = {result['t_first']:.6g} .. {result['t_last']:.6g} s")
    return 0 if result["status"] == 0 else 1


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


def _interaction_inputs(sub, args):
    """Geometry and the keyword arguments shared by the interaction API calls (exit 2 naming the flag)."""
    _check_design_flags(sub, args)
    _check_angles(sub, argparse.Namespace(bend_angle_deg=args.bend_angle_deg, omega=None, omega_deg_per_s=None))
    geometry = _flagged_geometry(sub, args)
    smoothing = _contact_smoothing(args, geometry)
    medium = _medium(sub, args)
    return geometry, dict(
        width=args.tread_width,
        medium=medium,
        gravity=args.gravity,
        contact_smoothing=smoothing,
        direction_smoothing=args.direction_smoothing,
        phase_average=args.phase_average,
    )


def _check_omega(sub, omega, low_open, slip_given):
    if not (math.isfinite(omega) and (omega > 0.0 if low_open else omega >= 0.0)):
        rng = "> 0" if low_open else ">= 0 (0: pure translation)"
        sub.error(f"--omega = {omega:g} rad/s: must be a finite number {rng} rad/s (clockwise)")
    if slip_given and omega == 0.0:
        sub.error("--slip: needs --omega > 0 (slip = 1 - vx / (omega R_out)); give --vx for pure translation")


_LOAD_NOTES_2D = {"fx": "N (+ toward +x)", "fz": "N (+ up)", "torque": "N m (drive torque: power = torque omega)"}


def _print_loads(r, args, notes):
    """`rft forces`' output: the loads named by ``notes`` ({key: unit and note}, in print order), as JSON with
    ``--json``; n_contact an integer unless phase-averaged."""
    out = {k: float(r[k]) for k in notes}
    if args.phase_average == 1:
        out["n_contact"] = int(out["n_contact"])
    if args.json:
        print(json.dumps({k: _finite_or_none(v) for k, v in out.items()}, allow_nan=False))
    else:
        for key, note in notes.items():
            print(f"{key:<12}{out[key]:.6g} {note}")


def _forces(sub, args) -> int:
    _check_model_flags(sub, args)
    geometry, kwargs = _interaction_inputs(sub, args)
    if args.model == "rft3d":
        return _forces3d(sub, args, geometry, kwargs)
    _check_omega(sub, args.omega, False, args.slip is not None)
    if not math.isfinite(args.phase_deg):
        sub.error(f"--phase-deg = {args.phase_deg:g} deg: must be a finite angle")
    given = {"width": _spelling(args, "tread_width", "--tread-width")}
    try:
        r = interaction.loads(
            geometry,
            args.sinkage,
            args.vx,
            slip=args.slip,
            vz=args.vz,
            omega=args.omega,
            phase=args.phase_deg * DEG,
            **kwargs,
        )
    except ValueError as exc:
        _flag_error(sub, exc, given)
    _print_loads(r, args, {**_LOAD_NOTES_2D, "n_contact": f"of {geometry.n_segments} segments"})
    return 0


def _slip_angle(sub, args) -> float:
    """--slip-angle-deg (default 0), deg, checked (exit 2 naming the flag)."""
    angle = 0.0 if args.slip_angle_deg is None else args.slip_angle_deg
    if not (math.isfinite(angle) and abs(angle) < 90.0):
        sub.error(f"--slip-angle-deg = {angle:g} deg: must be a finite angle in (-90, 90) deg")
    return angle


def _law3d(sub, args, geometry, kwargs):
    """The mesh and the keyword arguments the 3D API's loads and slip curve share (side slip, vz, omega, medium,
    gravity, phases), from the flags (exit 2 naming the flag)."""
    angle = _slip_angle(sub, args)
    mesh, medium = _mesh_and_medium(sub, args, geometry)
    law = dict(
        slip_angle=angle * DEG,
        vz=args.vz,
        omega=args.omega,
        medium=medium,
        gravity=kwargs["gravity"],
        phase_average=kwargs["phase_average"],
    )
    return mesh, law


def _forces3d(sub, args, geometry, kwargs) -> int:
    """``rft forces --model rft3d``: the 3D law's loads, with the lateral force and the moments about x and z."""
    _check_omega(sub, args.omega, False, args.slip is not None)
    if not math.isfinite(args.phase_deg):
        sub.error(f"--phase-deg = {args.phase_deg:g} deg: must be a finite angle")
    mesh, law = _law3d(sub, args, geometry, kwargs)
    try:
        r = rft3d_api.loads(mesh, args.sinkage, args.vx, slip=args.slip, phase=args.phase_deg * DEG, **law)
    except ValueError as exc:
        _flag_error(sub, exc)
    notes = {
        "fx": _LOAD_NOTES_2D["fx"],
        "fy": "N (+ along the axle, +y)",
        "fz": _LOAD_NOTES_2D["fz"],
        "torque": _LOAD_NOTES_2D["torque"],
        "mx": "N m (moment about x through the axle)",
        "mz": "N m (moment about z through the axle)",
        "n_contact": f"of {mesh.n_facets} facets",
    }
    _print_loads(r, args, notes)
    return 0


CURVE_COLUMNS = ("slip", "vx", "sinkage", "drawbar_pull", "torque", "power", "efficiency", "status")
#: Under the 3D law the lateral force and the moments about x and z too (rftcore.api.rft3d.slip_curve).
CURVE_COLUMNS_3D = (*CURVE_COLUMNS[:4], "lateral_force", *CURVE_COLUMNS[4:-1], "mx", "mz", "status")
#: The curves' units (SI): in the table's header, as the CSV columns' suffixes (``drawbar_pull_N``, as the
#: workflow's tables name theirs) and as the JSON's ``units``; slip and efficiency are ratios.
CURVE_UNITS = {
    "vx": "m/s",
    "sinkage": "m",
    "drawbar_pull": "N",
    "lateral_force": "N",
    "torque": "N m",
    "power": "W",
    "mx": "N m",
    "mz": "N m",
}


def _csv_column(name: str) -> str:
    """A curve's CSV column: its name with its unit (``vx_m_per_s``, ``torque_N_m``)."""
    unit = CURVE_UNITS.get(name)
    return name if unit is None else f"{name}_{unit.replace('/', '_per_').replace(' ', '_')}"


#: A slip difference between the free wheel and the quasi-static curve beyond this is pointed out (the cylinder's
#: agree to 1e-5 of the load in drawbar pull, docs/interaction.md; a lobed rim's differed by 0.5 in slip).
SLIP_CURVES_APART = 0.05


def _note_drawbar_beyond_weight(sub, qs, weight, outer_radius):
    """A note on stderr where the quasi-static drawbar pull exceeds the weight (a traction coefficient above 1)."""
    dp = np.abs(np.asarray(qs["drawbar_pull"], dtype=float))
    if not np.nanmax(dp, initial=0.0) > weight:
        return
    i = int(np.nanargmax(dp))
    depth = float(qs["sinkage"][i])
    print(
        f"{sub.prog}: note: the quasi-static drawbar pull reaches {float(qs['drawbar_pull'][i]):.4g} N, "
        f"{dp[i] / weight:.3g} x the weight ({weight:.4g} N), at slip {float(qs['slip'][i]):g}, {depth:.3g} m deep "
        f"({depth / outer_radius:.2g} of the outer radius): "
        "the quasi-static law holds the wheel at one depth and averages its loads over phases, which a treaded or "
        "spoked wheel free in the sand does not (it bobs, digs in, or is dragged back): compare with --dynamic "
        "(docs/interaction.md, 'Workflow target slip_curves')",
        file=sys.stderr,
    )


def _slip_curve(sub, args) -> int:
    if args.csv is not None:  # before anything runs
        _check_output_path(sub, "--csv", args.csv, ".csv")
    _check_model_flags(sub, args)
    geometry, kwargs = _interaction_inputs(sub, args)
    _check_omega(sub, args.omega, True, False)
    _check_threads(sub, args)
    given = {"width": _spelling(args, "tread_width", "--tread-width")}
    columns = CURVE_COLUMNS
    try:
        if args.model == "rft3d":
            columns = CURVE_COLUMNS_3D
            mesh, law = _law3d(sub, args, geometry, kwargs)
            qs = rft3d_api.slip_curve(mesh, args.slips, args.mass, spring_mass=args.spring_mass, **law)
        else:
            qs = interaction.slip_curve(
                geometry, args.slips, args.mass, omega=args.omega, vz=args.vz, spring_mass=args.spring_mass, **kwargs
            )
    except ValueError as exc:
        _flag_error(sub, exc, given)
    qs = {k: qs[k] for k in columns}
    qs["status"] = [interaction.EquilibriumStatus(int(c)).name.lower() for c in qs["status"]]
    spinning = [s for s, st in zip(qs["slip"], qs["status"]) if st == "sank" and abs(s - 1.0) < 1e-9]
    if spinning and args.model == "rft2d" and kwargs.get("contact_smoothing", 0.0) > 0.0:
        print(
            f"{sub.prog}: note: at slip 1 the wheel spins in place: the rim of a round wheel then moves only along "
            "itself, so under the contact ramp (--contact-smoothing > 0) no part of it leads into the sand and "
            "nothing carries the load ('sank'); grousers, or the thesis' step rule (--contact-smoothing 0), do "
            "(docs/interaction.md, 'Slip 1')",
            file=sys.stderr,
        )
    _note_drawbar_beyond_weight(sub, qs, args.mass * kwargs["gravity"], geometry.outer_radius)
    curves = {"quasi_static": qs}
    if args.dynamic:
        ok = np.isfinite(qs["drawbar_pull"])
        drawbars = qs["drawbar_pull"][ok]
        free = dict(omega=args.omega, spring_mass=args.spring_mass, gravity=kwargs["gravity"], threads=args.threads)
        free["progress"] = not args.quiet
        if args.model == "rft3d":  # free runs under the 3D law, side slip held (rft simulate --model rft3d's)
            dyn = rft3d_api.dynamic_slip_curve(
                mesh, drawbars, args.mass, slip_angle=law["slip_angle"], medium=law["medium"], **free
            )
        else:
            solver = SolverSettings(
                averaging="exact",
                contact_smoothing=kwargs["contact_smoothing"],
                direction_smoothing=kwargs["direction_smoothing"],
            )
            dyn = interaction.dynamic_slip_curve(
                geometry, drawbars, args.mass, width=kwargs["width"], medium=kwargs["medium"], solver=solver, **free
            )
        dyn = {k: dyn[k] for k in columns}
        dyn["status"] = [Status(int(c)).name.lower() for c in dyn["status"]]
        curves["dynamic"] = dyn
    all_ok = all(s == "ok" for c in curves.values() for s in c["status"])
    if args.json:
        doc = {
            name: {k: [v if isinstance(v, str) else _finite_or_none(float(v)) for v in c[k]] for k in columns}
            for name, c in curves.items()
        }
        doc["units"] = {k: CURVE_UNITS[k] for k in columns if k in CURVE_UNITS}
        print(json.dumps(doc, allow_nan=False))
        return 0 if all_ok else 1
    rows = [
        {"method": name, **{k: (c[k][i] if k == "status" else float(c[k][i])) for k in columns}}
        for name, c in curves.items()
        for i in range(len(c["slip"]))
    ]
    if args.csv is not None:
        try:
            write_table([{_csv_column(k): v for k, v in row.items()} for row in rows], csv_path=args.csv)
        except OSError as exc:
            print(f"{sub.prog}: error: --csv: could not write {args.csv!r}: {exc}", file=sys.stderr)
            return 1
        print(f"wrote {args.csv}: {len(rows)} rows ({', '.join(curves)})")
        return 0 if all_ok else 1
    head = [f"{k} ({CURVE_UNITS[k]})" if k in CURVE_UNITS else k for k in columns]
    print("method        " + "  ".join(f"{h:>14}" for h in head))
    for row in rows:
        cells = [f"{row[k]:>14}" if k == "status" else f"{row[k]:>14.6g}" for k in columns]
        print(f"{row['method']:<14}" + "  ".join(cells))
    if args.dynamic:
        apart = np.abs(np.asarray(curves["dynamic"]["slip"]) - np.asarray(qs["slip"])[ok])
        if np.nanmax(apart, initial=0.0) > SLIP_CURVES_APART:
            print(
                f"{sub.prog}: note: the free wheel's steady slip differs from the quasi-static one by up to "
                f"{np.nanmax(apart):.3g} under the same drawbar pull: the quasi-static law holds the wheel at one "
                "depth and averages its loads over phases, while a wheel that is not round bobs over its lobes or "
                "treads (docs/interaction.md, 'Workflow target slip_curves')",
                file=sys.stderr,
            )
    return 0 if all_ok else 1


def _bounds(text):
    """NAME=LOW:HIGH (a name ending in _deg in degrees) -> (name, low, high)."""
    name, sep, rest = text.partition("=")
    parts = rest.split(":")
    try:
        low, high = (float(v) for v in parts) if sep and len(parts) == 2 else (None, None)
    except ValueError:
        low = high = None
    if low is None:
        raise argparse.ArgumentTypeError(f"{text!r}: expected NAME=LOW:HIGH (e.g. bend_angle_deg=45:315)")
    return name.strip(), low, high


def _add_optimise_parser(sub):
    opt = sub.add_parser(
        "optimise",
        help="the best design for one objective, or a Pareto front of two, within bounds on its parameters",
        description="Search continuous design parameters (docs/design.md): one objective with SciPy (an initial "
        "grid, then bounded Brent or Nelder-Mead), or with --pareto a front of two with pymoo's NSGA-II (seeded). "
        "Design flags not bounded fix the other parameters (defaults: the thesis' studies). Averaging defaults to "
        "exact, as in the workflow's cubes. A design whose status is not ok is infeasible.",
    )
    _add_run_arguments(opt)
    _add_rft3d_arguments(opt)
    opt.set_defaults(averaging="exact")
    o = opt.add_argument_group("optimisation")
    o.add_argument("--objective", choices=tuple(dopt.OBJECTIVES), default="v", help="what to optimise (default v)")
    o.add_argument(
        "--bounds",
        type=_bounds,
        action="append",
        required=True,
        metavar="NAME=LOW:HIGH",
        help="a variable and its bounds (SI; a name ending in _deg in degrees); repeat for several: "
        + "; ".join(f"{d}: {', '.join(v)}" for d, v in dopt.DESIGN_VARIABLES.items())
        + "; polar: the parameters of --r (a, b in 'a*(1 + b*cos(8*phi))'), each bounded",
    )
    o.add_argument(
        "--budget",
        type=int,
        default=None,
        help="most simulations of a single-objective search (default 20 for one variable; the initial grid + 39 for "
        "more: 60 for two; with n_grousers, at each of its values)",
    )
    o.add_argument(
        "--pareto",
        choices=tuple(dopt.OBJECTIVES),
        default=None,
        help="second objective: print the Pareto front of --objective against it",
    )
    o.add_argument("--population", type=int, default=20, help="NSGA-II population (--pareto; default 20)")
    o.add_argument("--generations", type=int, default=10, help="NSGA-II generations (--pareto; default 10)")
    o.add_argument("--seed", type=int, default=0, help="NSGA-II seed (--pareto; default 0)")
    o.add_argument("--max-sinkage", type=float, default=None, help="constraint: mean sinkage at most this, m")
    o.add_argument("--slip-bounds", type=_slip_pair, default=None, metavar="LOW:HIGH", help="constraint on the slip")
    o.add_argument("--drawbar-slip", type=float, default=0.2, help="slip of --objective drawbar_pull (default 0.2)")
    o.add_argument("--threads", type=int, default=1, help="threads per batch of simulations (default 1)")
    o.add_argument("--quiet", action="store_true", help="no simulation counter on stderr")
    o.add_argument(
        "--bands",
        action="store_true",
        help="how sure the optimum is: the same search at the sand's scale-factor nodes (eq. 1.5, chi = 1.26 +- "
        "0.14: 2.5, 16, 50, 84, 97.5%%; five searches) and each variable's and the objective's 68%% and 95%% bands",
    )
    opt.add_argument("--json", action="store_true", help="print the result as JSON (SI; NaN as null)")


def _slip_pair(text):
    try:
        low, high = (float(v) for v in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected LOW:HIGH (e.g. 0:0.5)") from None
    return (low, high)


#: Optimisation variable -> (the design flag's dest that carries it, factor from the variable to the flag).
_VARIABLE_FLAGS = {
    "bend_angle": "bend_angle",
    "length": "length",
    "chi": "chi",
    "radius": "radius",
    "vertex_depth_fraction": "vertex_depth",
    "width": "triangle_width",
    "grouser_height": "grouser_height",
    "grouser_thickness": "grouser_thickness",
    "n_grousers": "grousers",
}


def _optimise_problem(sub, args):
    """The DesignProblem of the flags (exit 2 naming the flag)."""
    if args.design not in dopt.DESIGNS:
        sub.error(f"design = {args.design!r}: optimise supports {', '.join(dopt.DESIGNS)}")
    if args.design == "polar":
        return _polar_problem(sub, args)
    variables = dopt.DESIGN_VARIABLES[args.design]
    bounds = {}
    for name, low, high in args.bounds:
        key, factor = (name[:-4], DEG) if name.endswith("_deg") else (name, 1.0)
        if key not in variables or (factor != 1.0 and variables[key][0] != "rad"):
            names = [f"{v}_deg" if u == "rad" else v for v, (u, _) in variables.items()]
            sub.error(f"--bounds {name}: must be one of {', '.join(names)} for design {args.design!r}")
        _check_bound(sub, name, low, high, key in bounds)
        units = "deg" if factor != 1.0 else variables[key][0]
        try:
            dopt.check_in_domain(f"--bounds {name}", key, (low, high), units, scale=factor)
        except ValueError as exc:
            sub.error(str(exc))
        flags = [f for f in (_VARIABLE_FLAGS[key], f"{key}_deg") if getattr(args, f, None) is not None]
        if flags:
            sub.error(f"{_flag_name(sub, flags[0])}: not allowed with --bounds {name} (the search varies {key})")
        bounds[key] = (low * factor, high * factor)
    # The shared flags' checks, on the design at the centre of the bounds (the others from their flags or defaults)
    probe = copy.copy(args)
    defaults = {**dopt.DESIGN_DEFAULTS[args.design]}
    if args.design == "four-spoke" and args.bend_angle_deg is not None:
        probe.bend_angle = args.bend_angle_deg * DEG
    probe.bend_angle_deg = None
    height = args.height if args.height is not None else defaults.get("height", 1.0)
    for var, dest in _VARIABLE_FLAGS.items():
        if var not in variables:
            continue
        value = 0.5 * sum(bounds[var]) if var in bounds else None
        if var in dopt.INTEGER_VARIABLES.get(args.design, ()) and value is not None:
            value = round(value)
        given = getattr(probe, dest)
        if var == "vertex_depth_fraction":
            value = value * height if value is not None else given
            value = value if value is not None else defaults[var] * height
        elif value is None:
            value = given if given is not None else defaults[var]
        setattr(probe, dest, value)
    if args.design == "triangle":
        probe.height = height
    geometry, conditions, solver = _inputs(sub, probe)
    p = geometry.parameters
    fixed = {k: p[k] for k in dopt.DESIGN_DEFAULTS[args.design] if k in p and k not in bounds}
    if args.design == "triangle" and "vertex_depth_fraction" not in bounds:
        fixed["vertex_depth_fraction"] = p["vertex_depth"] / p["height"]
    if args.design == "grousered":  # every design at the centre design's segment length (counts vary smoothly)
        fixed.update({f"grouser_{k}": p[k] for k in ("height", "thickness") if f"grouser_{k}" not in bounds})
        fixed["segment_length"] = p["segment_length"]
    return _design_problem(sub, args, bounds, conditions, fixed, solver)


def _polar_problem(sub, args):
    """A polar wheel's problem: its variables are the parameters of --r, each with --bounds."""
    _require(sub, args, "r")
    try:
        names = parameter_names(args.r, what="--r")
    except ValueError as exc:
        sub.error(str(exc))
    bounds = {}
    for name, low, high in args.bounds:
        if name not in names:
            known = ", ".join(names) if names else "none: write a letter for each number to optimise"
            sub.error(f"--bounds {name}: not a parameter of --r {args.r!r} (its parameters: {known})")
        _check_bound(sub, name, low, high, name in bounds)
        bounds[name] = (low, high)
    unset = [n for n in names if n not in bounds]
    if unset:
        sub.error(f"--r {args.r!r}: parameters {unset} need --bounds (or write their values into the formula)")
    # The shared flags' checks on one wheel within the bounds: the centre, else an end (a design where the
    # formula gives no wheel is infeasible, not an error: docs/design.md)
    probe = copy.copy(args)
    for where in (0.5, 0.0, 1.0):
        probe.r_values = {n: low + where * (high - low) for n, (low, high) in bounds.items()}
        try:
            _user_geometry(sub, probe)
            break
        except ValueError:
            continue
    geometry, conditions, solver = _inputs(sub, probe)
    fixed = {"r": args.r, "segment_length": args.segment_length}
    if args.segment_length is None:
        fixed["n_segments"] = geometry.parameters["n_segments"]
    return _design_problem(sub, args, bounds, conditions, fixed, solver)


def _check_bound(sub, name, low, high, repeated):
    """One --bounds NAME=LOW:HIGH in the units typed (exit 2 naming it)."""
    if repeated:
        sub.error(f"--bounds {name}: given twice (one range per variable)")
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        sub.error(f"--bounds {name}={low:g}:{high:g}: must be two finite numbers, low < high")


def _design_problem(sub, args, bounds, conditions, fixed, solver):
    """The DesignProblem with the search flags checked (exit 2 naming the flag)."""
    for flag, value, ok in (
        ("--budget", args.budget, args.budget is None or args.budget >= 2),
        ("--threads", args.threads, args.threads >= 1),
        ("--population", args.population, args.population >= 4),
        ("--generations", args.generations, args.generations >= 1),
    ):
        if not ok:
            sub.error(f"{flag} = {value}: must be a larger integer (see --help)")
    if args.pareto == args.objective:
        sub.error(f"--pareto {args.pareto}: must differ from --objective {args.objective}")
    if args.bands and args.pareto is not None:
        sub.error("--bands: applies to one objective, not to a --pareto front")
    if args.budget is not None and args.pareto is not None:
        sub.error("--budget: applies to one objective; a --pareto front takes --population and --generations")
    _check_model_flags(sub, args)
    law3d = {}
    if args.model == "rft3d":  # each design extruded and run under the 3D law (docs/design.md)
        angle = _slip_angle(sub, args) * DEG
        try:
            law3d = dict(force_law="rft3d", medium3d=_medium3d(sub, args), slip_angle=angle)
        except ValueError as exc:
            _flag_error(sub, exc)
        law3d["plate_thickness"] = args.plate_thickness
    try:
        problem = dopt.DesignProblem(
            args.design,
            bounds,
            conditions,
            fixed,
            solver,
            max_sinkage=args.max_sinkage,
            slip_bounds=args.slip_bounds,
            drawbar_slip=args.drawbar_slip,
            threads=args.threads,
            **law3d,
        ).validate()
        dopt.check_objectives(problem, (args.objective,) + ((args.pareto,) if args.pareto else ()))
    except ValueError as exc:
        message = str(exc)
        named = ("max_sinkage", "slip_bounds", "drawbar_slip", "plate_thickness", "objective")
        flag = next((f for f in named if message.startswith(f)), "bounds")
        sub.error(f"--{flag.replace('_', '-')}: {message}")
    if args.pareto is not None and problem.integer_names:
        sub.error(
            f"--pareto: {', '.join(problem.integer_names)} takes whole numbers, which the Pareto search does not: "
            "fix it with its flag (a front per value), or drop --pareto"
        )
    return problem


def _float(value) -> float:
    """A JSON-ready number (None for NaN) back as a float."""
    return math.nan if value is None else float(value)


def _json_value(value):
    if isinstance(value, (np.floating, float)):
        return _finite_or_none(float(value))
    if isinstance(value, np.integer):
        return int(value)
    return value


def _design_json(problem, name, value):
    """``_json_value``, with a value of an integer variable (``n_grousers``: a count) as an int."""
    value = _json_value(value)
    return int(value) if name in problem.integer_names and isinstance(value, float) else value


def _pareto_table(problem, args, rows) -> list[str]:
    """The printed Pareto front: each variable in the units its --bounds was typed in (a name ending in _deg in
    degrees), each objective's field, units in the headers, 6 significant digits; a row that prints as one above
    it is left out (the JSON keeps every point)."""
    degrees = {n[:-4] for n, _, _ in args.bounds if args.design != "polar" and n.endswith("_deg")}
    columns = []  # (header, key of the row, factor from the row's SI value to the printed one)
    for n in problem.names:
        units = "deg" if n in degrees else problem.variables[n][0]
        columns.append((f"{n} ({units})" if units else n, n, 1.0 / DEG if n in degrees else 1.0))
    for o in (args.objective, args.pareto):
        field, _, units, _ = dopt.OBJECTIVES[o]
        columns.append((f"{field} ({units})", field, 1.0))
    widths = [max(18, len(header)) for header, _, _ in columns]
    lines = ["  ".join(f"{header:>{w}}" for (header, _, _), w in zip(columns, widths))]
    shown = dict.fromkeys(
        "  ".join(f"{_float(r[k]) * f:>{w}.6g}" for (_, k, f), w in zip(columns, widths)) for r in rows
    )
    lines += shown
    if len(shown) < len(rows):
        lines.append(
            f"({len(rows) - len(shown)} of the {len(rows)} points print as a row above at 6 significant digits: not "
            "repeated; --json gives every point)"
        )
    return lines


def _optimise(sub, args) -> int:
    problem = _optimise_problem(sub, args)
    if args.pareto is not None:
        front = dopt.pareto_front(
            problem,
            (args.objective, args.pareto),
            args.population,
            args.generations,
            seed=args.seed,
            progress=not args.quiet,
        )
        rows = [{k: _json_value(front[k].values[i]) for k in front.data_vars} for i in range(front.sizes["front"])]
        doc = {"front": rows, **{k: _json_value(v) for k, v in front.attrs.items()}}
        ok = bool(rows)
    else:
        budget = args.budget or dopt.default_budget(len(problem.continuous_names))
        if problem.continuous_names:
            try:
                dopt.search_grid(len(problem.continuous_names), budget)
            except ValueError as exc:
                sub.error(f"--budget: {exc}")
        found = dopt.optimise(problem, args.objective, budget, progress=not args.quiet)
        doc = {
            "objective": args.objective,
            "x": {n: _design_json(problem, n, v) for n, v in found.x.items()} if found.x is not None else None,
            "value": _json_value(found.value),
            "result": {k: _design_json(problem, k, v) for k, v in (found.row or {}).items()},
            "n_evaluations": found.n_evaluations,
            "n_infeasible": found.n_infeasible,
        }
        ok = found.x is not None
        if args.bands:
            bands = optimum_bands(problem, args.objective, budget, progress=not args.quiet)
            doc["bands"] = {  # a count's band in whole counts (every node's value is one)
                k: {f: _design_json(problem, k, v) if f != "monotone" else v for f, v in b.items()}
                for k, b in bands["bands"].items()
            }
            doc["nodes"] = [
                {
                    k: _json_value(v) if k != "x" else {n: _design_json(problem, n, x) for n, x in v.items()}
                    for k, v in node.items()
                }
                for node in bands["nodes"]
            ]
    if args.json:
        print(json.dumps(doc, allow_nan=False))
        return 0 if ok else 1
    if args.pareto is not None:
        print(f"Pareto front: {len(rows)} points, {doc['n_evaluations']} simulations ({doc['algorithm']})")
        print("\n".join(_pareto_table(problem, args, rows)))
        return 0 if ok else 1
    if not ok:
        print(f"no feasible design in {found.n_evaluations} simulations")
        return 1
    for name, value in found.x.items():
        deg = f" ({value / DEG:.4f} deg)" if problem.variables[name][0] == "rad" else ""
        print(f"{name:<22}{value:.6g}{deg}")
    print(f"{args.objective:<22}{found.value:.6g} {dopt.OBJECTIVES[args.objective][2]}")
    print(f"simulations           {found.n_evaluations} ({found.n_infeasible} infeasible)")
    if args.bands:
        print("bands from the sand's scale factor (chi = 1.26 +- 0.14, eq. 1.5; the search at five chi quantiles):")
        print(f"{'':<22}{'nominal':>12}{'68% low':>12}{'68% high':>12}{'95% low':>12}{'95% high':>12}  monotone")
        for name, b in doc["bands"].items():
            cells = "".join(f"{_float(b[k]):>12.6g}" for k in ("nominal", "low_68", "high_68", "low_95", "high_95"))
            print(f"{args.objective if name == 'value' else name:<22}{cells}  {b['monotone']}")
        print(f"simulations           {sum(n['n_evaluations'] for n in doc['nodes'])} (the five searches)")
        empty = [n for n in doc["nodes"] if n["value"] is None]
        if empty:
            chis = ", ".join(format(n["chi"], ".3g") for n in empty)
            print(
                f"{sub.prog}: note: {len(empty)} of {len(doc['nodes'])} sand nodes (chi = {chis}) had no feasible "
                "design: the bands are NaN",
                file=sys.stderr,
            )
            return 1
    return 0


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
    args.argv = argv  # the command as given, for the provenance of what it writes
    sub = parser._subparsers._group_actions[0].choices[args.command]
    try:
        return _run(sub, args)
    except KeyboardInterrupt:  # Ctrl-C: nothing half-written is left (atomic writes), one line instead of a traceback
        print(f"\n{sub.prog}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # stdout closed early (rft ... | head): no traceback, files already written
        try:  # Python's advice: point stdout at devnull so that the flush at exit does not fail again
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 1


def _sweep(sub, args) -> int:
    """``rft sweep``: the cube of one wheel over condition grids (api.cubes.condition_cube)."""
    _check_output_path(sub, "--output", args.output, ".nc")
    _check_threads(sub, args)
    _check_model_flags(sub, args)
    omega = args.omega if args.omega is not None else [w * DEG for w in args.omega_deg_per_s]
    grids = {"omega": omega, "mass": args.mass, "drawbar": args.drawbar, "gravity": args.gravity}
    probe = copy.copy(args)  # the shared flags' checks at the grids' first values
    probe.omega, probe.omega_deg_per_s = omega[0], None
    probe.mass, probe.drawbar, probe.gravity = args.mass[0], args.drawbar[0], args.gravity[0]
    geometry, conditions, solver = _inputs(sub, probe)
    law3d = {}
    if args.model == "rft3d":  # each point a free run under the 3D law, as rft simulate --model rft3d
        for angle in args.slip_angle_deg or ():
            probe.slip_angle_deg = angle
            _slip_angle(sub, probe)
        law3d = dict(zip(("mesh", "medium3d"), _mesh_and_medium(sub, probe, geometry)))
        if args.slip_angle_deg is not None:
            grids["slip_angle"] = [a * DEG for a in args.slip_angle_deg]
        solver = replace(solver, averaging="exact")
    given = {"omega": "--omega" if args.omega is not None else "--omega-deg-per-s"}
    try:
        auto = args.periods == "auto" and not law3d
        cube = condition_cube(
            geometry,
            conditions,
            solver,
            grids,
            threads=args.threads,
            progress=not args.quiet,
            whole_periods=auto,
            **law3d,
        )
    except ValueError as exc:
        _flag_error(sub, exc, given)
    record = {"command": ["rft", *args.argv], "design": geometry.design, "medium": cube.attrs["medium"]}
    attrs = provenance(None)
    attrs["config_json"] = json.dumps(record)
    write_netcdf(cube, args.output, attrs)
    codes = cube["status"].values
    dims = ", ".join(f"{d} {n}" for d, n in cube.sizes.items())
    print(f"wrote {args.output}: {dims}; {status_summary(codes)}")
    if auto and np.any(cube["periods"].values != solver.periods):
        widened = cube["periods"].values != solver.periods
        print(
            f"{sub.prog}: note: {int(widened.sum())} of {widened.size} points averaged over windows of "
            f"{', '.join(map(str, np.unique(cube['periods'].values[widened])))} crossings, whole periods of this wheel "
            f"where {solver.periods} are not (--periods auto; the cube's variable periods)",
            file=sys.stderr,
        )
    # the 3D runs average whole tread periods, never windows of --periods crossings; auto has widened the windows
    failed = zip(*np.nonzero(codes == Status.NO_STEADY_STATE)) if not (law3d or auto) else ()
    for index in failed:  # the first failed point that a window explains
        point = cube.isel(dict(zip(cube["status"].dims, index)))
        hint = _periods_hint(
            geometry,
            solver,
            float(point["omega"]),
            Status.NO_STEADY_STATE,
            int(point["n_markers"]),
            float(point["t_reached"]),
        )
        if hint:
            print(
                f"{sub.prog}: note: {', '.join(f'{d} {float(point[d]):g}' for d in cube['status'].dims)}: {hint}",
                file=sys.stderr,
            )
            break
    return 0 if bool(np.all(codes == Status.OK)) else 1


def _run(sub, args) -> int:
    if args.command == "simulate":
        return _simulate(sub, args)
    if args.command == "animate":
        return _animate(sub, args)
    if args.command == "forces":
        return _forces(sub, args)
    if args.command == "slip-curve":
        return _slip_curve(sub, args)
    if args.command == "optimise":
        return _optimise(sub, args)
    if args.command == "sweep":
        return _sweep(sub, args)
    if args.command == "verify-archive":
        return _verify_archive(args)
    return _open_archive(args)


if __name__ == "__main__":
    sys.exit(main())
