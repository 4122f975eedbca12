"""User outlines (model/outlines.py, outline_files.py, expressions.py): sources, checks, equivalences, examples."""

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rftcore.api import interaction
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import simulate
from rftcore.model.expressions import ExpressionError, parameter_names, parse
from rftcore.model.geometry import cylinder, four_spoke
from rftcore.model.outlines import OutlineError, from_points, grousered, load_outline, polar, subdivide


def _polygon_area(points):
    x, z = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(z, -1) - np.roll(x, -1) * z))


def _grousered_area(radius, n, height, thickness):
    """Disc plus n rectangles, less each rectangle's overlap with the disc (the circular segment under it)."""
    foot = math.sqrt(radius**2 - thickness**2 / 4)
    alpha = 2 * math.asin(thickness / (2 * radius))
    return math.pi * radius**2 + n * (thickness * (radius + height - foot) - radius**2 * (alpha - math.sin(alpha)) / 2)


def test_grousered_outline_is_a_counter_clockwise_rim_with_rectangular_grousers():
    radius, n, height, thickness = 0.1, 12, 0.01, 0.004
    g = grousered(radius, n, height, thickness=thickness, segment_length=2e-4)
    assert g.solid and g.design == "grousered" and g.symmetry == n
    shape = g.outline[0][:-1]
    np.testing.assert_array_equal(g.outline[0][0], g.outline[0][-1])  # closed
    # area of the exact shape; the rim polygon's chords lose O(segment^2 / R^2) of the disc
    assert _polygon_area(shape) == pytest.approx(_grousered_area(radius, n, height, thickness), rel=1e-5)
    assert g.outer_radius == pytest.approx(math.hypot(radius + height, thickness / 2), rel=1e-15)
    # every vertex on the rim circle or on a grouser (outside the rim, within the outer radius)
    r = np.hypot(shape[:, 0], shape[:, 1])
    assert np.all(r >= radius * (1 - 1e-12)) and np.all(r <= g.outer_radius * (1 + 1e-12))
    assert np.sum(r > radius * (1 + 1e-9)) == 2 * n  # two top corners per grouser
    # grouser 0 along +x: its sides at z = -+ t/2 from the rim to the top
    top = shape[np.isclose(shape[:, 0], radius + height)]
    np.testing.assert_allclose(np.sort(top[:, 1]), [-thickness / 2, thickness / 2], atol=1e-15)


def test_grousered_segments_normals_and_lengths():
    g = grousered(0.1, 8, 0.012, thickness=0.006, segment_length=1e-3)
    assert np.all(g.length <= 1e-3 * (1 + 1e-12)) and np.all(g.length > 0)
    np.testing.assert_allclose(np.hypot(g.normal_x, g.normal_z), 1.0, rtol=1e-14)
    # normals perpendicular to the segment (beta is minus its direction angle) and outward (a star-shaped body)
    np.testing.assert_allclose(g.normal_x * np.cos(-g.beta) + g.normal_z * np.sin(-g.beta), 0.0, atol=1e-12)
    assert np.all(g.normal_x * g.x + g.normal_z * g.z > 0)
    # the segments tile the outline: their lengths sum to its perimeter
    shape = g.outline[0]
    assert g.length.sum() == pytest.approx(np.hypot(*np.diff(shape, axis=0).T).sum(), rel=1e-13)
    # consecutive segments join: each one's end is the next one's start (a closed chain)
    mid = np.column_stack([g.x, g.z])
    half = 0.5 * g.length[:, None] * np.column_stack([np.cos(-g.beta), np.sin(-g.beta)])
    np.testing.assert_allclose(mid + half, np.roll(mid - half, -1, axis=0), atol=1e-15)


def test_grousered_turned_by_one_pitch_is_itself():
    n = 6
    g = grousered(0.15, n, 0.02, angle=0.1, segment_length=2e-3)
    a = 2 * math.pi / n
    x = math.cos(a) * g.x - math.sin(a) * g.z
    z = math.sin(a) * g.x + math.cos(a) * g.z
    per = g.n_segments // n
    assert g.n_segments == per * n
    np.testing.assert_allclose(np.roll(x, per), g.x, atol=1e-15)
    np.testing.assert_allclose(np.roll(z, per), g.z, atol=1e-15)
    np.testing.assert_allclose(
        np.cos(2 * (g.beta - np.roll(g.beta, per) + a)), 1.0, atol=1e-12
    )  # beta: minus direction


def test_grouser_angle_is_the_thickness_at_the_rim():
    by_angle = grousered(0.1, 10, 0.01, angle=0.08)
    by_thickness = grousered(0.1, 10, 0.01, thickness=2 * 0.1 * math.sin(0.04))
    assert by_angle.parameters["thickness"] == pytest.approx(by_thickness.parameters["thickness"], rel=1e-15)
    assert by_thickness.parameters["angle"] == pytest.approx(0.08, rel=1e-14)
    np.testing.assert_allclose(by_angle.x, by_thickness.x, atol=1e-15)
    # the default segment length: the cylinder's 200-edge rim or a fifth of the height, the shorter
    assert by_angle.parameters["segment_length"] == pytest.approx(min(2 * math.pi * 0.1 / 200, 0.01 / 5))
    assert set(by_angle.parameters) >= {"radius", "n_grousers", "height", "thickness", "angle", "segment_length"}


def test_grousers_that_vanish_leave_the_cylinder_polygon():
    # tiny grousers on a 200-edge rim: the rim vertices are the cylinder's, the area the disc's polygon
    g = grousered(0.2, 4, 1e-9, thickness=1e-9, segment_length=2 * math.pi * 0.2 / 200)
    polygon = 0.5 * 200 * 0.2**2 * math.sin(2 * math.pi / 200)
    assert _polygon_area(g.outline[0][:-1]) == pytest.approx(polygon, rel=1e-6)
    # and the sand pushes on it as on the cylinder (quasi-static loads at a slipping, sunk state; solid-wheel rule)
    state = dict(sinkage=0.02, slip=0.2, omega=1.0, vz=-0.01, width=0.1)
    rim, round_ = interaction.loads(g, **state), interaction.loads(cylinder(0.2, 200), **state)
    for key in ("fx", "fz", "torque"):
        assert abs(round_[key]) > 1.0 and rim[key] == pytest.approx(round_[key], rel=1e-6), key


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(radius=0.1, n_grousers=8, height=0.01), "exactly one of thickness"),
        (dict(radius=0.1, n_grousers=8, height=0.01, thickness=0.01, angle=0.1), "exactly one of thickness"),
        (dict(radius=0.1, n_grousers=8, height=0.01, thickness=0.08), "thickness = 0.08 m"),  # grousers overlap
        (dict(radius=0.1, n_grousers=8, height=0.01, angle=math.pi / 4), "angle = 0.785"),
        (dict(radius=0.1, n_grousers=8, height=-0.01, thickness=0.01), "height = -0.01"),
        (dict(radius=0.0, n_grousers=8, height=0.01, thickness=0.01), "radius = 0.0"),
        (dict(radius=0.1, n_grousers=0, height=0.01, thickness=0.01), "n_grousers = 0"),
        (dict(radius=0.1, n_grousers=8, height=0.01, thickness=0.01, segment_length=0.0), "segment_length = 0.0"),
    ],
)
def test_grousered_rejects_bad_parameters_naming_them(kwargs, field):
    with pytest.raises(ValueError, match=field.replace("(", r"\(")):
        grousered(**kwargs)


def test_subdivide_keeps_corners_and_splits_evenly():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    closed = subdivide(square, 0.25, closed=True)
    assert closed.shape == (16, 2)
    np.testing.assert_allclose(closed[::4], square)
    open_ = subdivide(square[:3], 0.3, closed=False)  # ceil(1 / 0.3) = 4 pieces per edge, last vertex kept
    assert open_.shape == (9, 2)
    np.testing.assert_allclose(open_[[0, 4, 8]], square[:3])


# --- equivalences with the built-in designs (issue 17)

MARS = dict(omega=25 * math.pi / 180, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5)  # Table 2.3, Mars wheel
TIGHT = SolverSettings(rtol=1e-8, atol=1e-11, contact_smoothing=1e-4)  # the CLI's solid-wheel ramp
ROUND = dict(omega=5.0, mass=68.0, width=0.01)


def _write_csv(path, rows, header="id,x,z"):
    path.write_text(header + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n")
    return path


def test_csv_of_the_four_spoke_points_is_the_four_spoke(tmp_path):
    g = four_spoke(150 * math.pi / 180, 0.1)
    csv = _write_csv(tmp_path / "four_spoke.csv", [(j, x, z) for j, tread in enumerate(g.outline) for x, z in tread])
    u = load_outline(csv, segment_length=0.1 / 45)
    assert (u.n_segments, u.symmetry, u.solid) == (g.n_segments, g.symmetry, False)
    for name in ("x", "z", "beta", "length"):
        np.testing.assert_array_equal(getattr(u, name), getattr(g, name), err_msg=name)
    a, b = simulate(g, Conditions(**MARS)), simulate(u, Conditions(**MARS))
    assert a.status == b.status == 0
    assert b.v_avg == pytest.approx(a.v_avg, rel=1e-12, abs=0) and b.power_avg == pytest.approx(a.power_avg, rel=1e-12)
    assert a.v_avg == pytest.approx(0.07331, abs=5e-6)  # Table 2.4, Mars


def test_polar_circle_is_the_cylinder():
    p, c = polar("0.25", 200), cylinder(0.25, 200)
    assert (p.solid, p.symmetry, p.n_segments, p.outer_radius) == (True, 0, 200, 0.25)
    for name in ("x", "z", "length", "normal_x", "normal_z"):
        np.testing.assert_allclose(getattr(p, name), getattr(c, name), rtol=0, atol=1e-14, err_msg=name)
    np.testing.assert_allclose(np.cos(2 * (p.beta - c.beta)), 1.0, atol=1e-14)
    # the cylinder's own vertices carry rounding of eq. 2.1 (1e-17 m): the discontinuous contact rule turns such
    # differences into differences of order rtol, so the runs are compared at a tight tolerance
    a, b = simulate(c, Conditions(**ROUND), TIGHT), simulate(p, Conditions(**ROUND), TIGHT)
    assert a.status == b.status == 0
    assert b.v_avg == pytest.approx(a.v_avg, rel=1e-7) and b.power_avg == pytest.approx(a.power_avg, rel=1e-7)


def _stl_cylinder(path, radius, sections):
    import trimesh

    mesh = trimesh.creation.cylinder(radius=radius, height=0.1, sections=sections)
    mesh.apply_transform(trimesh.transformations.rotation_matrix(math.pi / 2, [1, 0, 0]))  # axle along y
    path.write_bytes(mesh.export(file_type="stl"))
    return path


def test_stl_of_a_cylinder_is_the_cylinder_to_float32(tmp_path):
    """A binary STL stores float32: the section's vertices are the cylinder's to 6e-8 R (2^-24); its facets are the
    cylinder polygon's edges when the mesh has as many sections; a coarser mesh differs by its faceting."""
    stl = load_outline(_stl_cylinder(tmp_path / "c200.stl", 0.25, 200), segment_length=math.inf)
    c = cylinder(0.25, 200)
    assert (stl.solid, stl.symmetry, stl.n_segments) == (True, 0, 200)
    np.testing.assert_allclose(stl.vertices, c.vertices, rtol=0, atol=0.25 * 2.0**-23)
    np.testing.assert_allclose(stl.length, c.length, rtol=1e-6)
    a, b = simulate(c, Conditions(**ROUND), TIGHT), simulate(stl, Conditions(**ROUND), TIGHT)
    assert a.status == b.status == 0
    assert b.v_avg == pytest.approx(a.v_avg, rel=1e-5) and b.power_avg == pytest.approx(a.power_avg, rel=1e-5)
    # a 64-facet mesh is the 64-gon: its loads differ from the 200-gon's by the faceting, not by the reader
    coarse = load_outline(_stl_cylinder(tmp_path / "c64.stl", 0.25, 64), segment_length=math.inf)
    state = dict(sinkage=0.02, slip=0.2, omega=1.0, vz=-0.01, width=0.01)
    on_64, on_200 = interaction.loads(coarse, **state), interaction.loads(cylinder(0.25, 64), **state)
    assert on_64["fz"] == pytest.approx(on_200["fz"], rel=1e-5)


def test_svg_circle_is_the_cylinder(tmp_path):
    svg = tmp_path / "circle.svg"
    svg.write_text('<svg xmlns="http://www.w3.org/2000/svg"><circle cx="0" cy="0" r="250"/></svg>')
    s = load_outline(svg, scale=1e-3, segment_length=2 * math.pi * 0.25 / 200)
    c = cylinder(0.25, 200)
    assert (s.solid, s.symmetry, s.n_segments) == (True, 0, 200)
    # the same vertices (SVG's circle starts at (cx - r, cy) and runs the other way: reordered, reoriented)
    key = lambda v: np.lexsort(np.round(v.T, 12))  # noqa: E731
    np.testing.assert_allclose(s.vertices[:-1][key(s.vertices[:-1])], c.vertices[:-1][key(c.vertices[:-1])], atol=1e-15)
    state = dict(sinkage=0.02, slip=0.2, omega=1.0, vz=-0.01, width=0.01)
    on_svg, on_cylinder = interaction.loads(s, **state), interaction.loads(c, **state)
    for key_ in ("fx", "fz", "torque"):
        assert on_svg[key_] == pytest.approx(on_cylinder[key_], rel=1e-12), key_
    a, b = simulate(c, Conditions(**ROUND), TIGHT), simulate(s, Conditions(**ROUND), TIGHT)
    assert b.v_avg == pytest.approx(a.v_avg, rel=1e-7) and b.power_avg == pytest.approx(a.power_avg, rel=1e-7)


# --- the sources: points, polar formulas, files


def test_open_polylines_are_treads_and_their_symmetry_is_found():
    spoke = np.array([[0.0, 0.0], [0.1, 0.0], [0.15, 0.03]])
    rows = []
    for j in range(3):  # three treads, turned clockwise by 120 deg, as four_spoke's
        a = -2 * math.pi * j / 3
        turned = spoke @ np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
        rows += [(j, x, z) for x, z in turned]
    g = from_points(np.array(rows), segment_length=0.01)
    assert not g.solid and g.symmetry == 3 and len(g.outline) == 3
    assert g.n_segments == 3 * (10 + math.ceil(math.hypot(0.05, 0.03) / 0.01))
    assert np.all(g.length <= 0.01 + 1e-15) and np.all(g.normal_x == 0)
    assert g.outer_radius == pytest.approx(math.hypot(0.15, 0.03))
    one = from_points(spoke, segment_length=0.01)  # one spoke: nothing repeats
    assert one.symmetry == 1


def test_a_clockwise_outline_is_turned_counter_clockwise():
    square = np.array([[0.1, 0.1], [0.1, -0.1], [-0.1, -0.1], [-0.1, 0.1], [0.1, 0.1]])  # clockwise, closed
    g = from_points(square, segment_length=0.05)
    assert g.solid and g.symmetry == 4 and g.n_segments == 16
    assert np.all(g.normal_x * g.x + g.normal_z * g.z > 0)  # outward
    np.testing.assert_array_equal(g.outline[0][0], [0.1, 0.1])  # the first point kept


def test_collinear_points_are_merged_before_resampling():
    fine = np.column_stack([np.linspace(0, 0.2, 41), np.zeros(41)])  # 40 collinear pieces of 5 mm
    g = from_points(fine, segment_length=0.02)
    assert g.n_segments == 10 and len(g.outline[0]) == 2


def test_polar_formula_and_segment_length():
    g = polar("0.1*(1 + 0.05*cos(8*phi))", 400)
    r = np.hypot(*g.vertices[:-1].T)
    phi = 2 * math.pi * np.arange(400) / 400
    np.testing.assert_allclose(r, 0.1 * (1 + 0.05 * np.cos(8 * phi)), rtol=1e-15)
    assert g.symmetry == 8 and g.parameters["formula"] == "0.1*(1 + 0.05*cos(8*phi))"
    by_length = polar("0.1", segment_length=2 * math.pi * 0.1 / 100)
    assert by_length.n_segments in (100, 101)  # the perimeter from 4096 chords, within a segment


def test_polar_parameters_are_the_formula_with_their_values_written_in():
    assert parameter_names("a*(1 + b*cos(8*phi)) + max(a, 0.1)*pi - e") == ("a", "b")
    assert parameter_names("0.1*(1 + 0.05*cos(8*phi))") == ()
    assert parameter_names("r0 + h*sin(n*phi)", ("phi", "n")) == ("r0", "h")
    g = polar("a*(1 + b*cos(8*phi))", 200, values={"a": 0.1, "b": 0.05})
    literal = polar("0.1*(1 + 0.05*cos(8*phi))", 200)
    np.testing.assert_array_equal(g.x, literal.x)
    np.testing.assert_array_equal(g.beta, literal.beta)
    assert g.symmetry == 8 and g.parameters["a"] == 0.1 and g.parameters["b"] == 0.05
    with pytest.raises(OutlineError, match=r"a = 0\.1, b = 1\.5: r\(0\.\d+ rad\) = -0\.\d+ m"):
        polar("a*(1 + b*cos(8*phi))", 200, values={"a": 0.1, "b": 1.5})
    with pytest.raises(ExpressionError, match="unknown name 'b'"):
        polar("a*(1 + b*cos(8*phi))", 200, values={"a": 0.1})
    with pytest.raises(OutlineError, match=r"parameter names \['n_segments'\] are reserved"):
        polar("n_segments*0.01", values={"n_segments": 10})


@pytest.mark.parametrize(
    "text, value",
    [
        ("1 + 2*3", 7.0),
        ("-2^2", -4.0),
        ("2^3^2", 512.0),
        ("2**-1", 0.5),
        ("(1 + 2)*3", 9.0),
        ("8/4/2", 1.0),
        ("sqrt(16) + abs(-2) + max(1, 3) + min(1, 3)", 10.0),
        ("2 * pi + e", 2 * math.pi + math.e),
        ("1.5e-1 + .5", 0.65),
        ("atan2(1, 1)", math.pi / 4),
    ],
)
def test_expression_grammar_against_python(text, value):
    assert float(parse("x*0 + " + text, ("x",))(x=1.0)) == pytest.approx(value, rel=1e-15)


def test_expressions_broadcast_over_arrays():
    phi = np.linspace(0, 2 * math.pi, 7)
    np.testing.assert_allclose(parse("0.1*(1 + 0.05*cos(8*phi))")(phi=phi), 0.1 * (1 + 0.05 * np.cos(8 * phi)))


@pytest.mark.parametrize(
    "text, message",
    [
        ("0.1*(1 + 0.05*cos(8*phi)", "expected ')' at column 25"),
        ("0.1 * x", "unknown name 'x' at column 7"),
        ("0.1 $ 2", "unexpected character '$' at column 5"),
        ("__import__(os)", "unknown name '__import__' at column 1"),
        ("__import__('os')", 'unexpected character "\'" at column 12'),
        ("0.1 0.2", "expected an operator or the end at column 5"),
        ("cos(1, 2)", "cos() takes 1 argument, got 2"),
        ("0.1 +", "expected a number, a name or '(' at column 6"),
        ("", "must be a non-empty formula"),
    ],
)
def test_bad_formulas_name_the_token_and_its_column(text, message):
    with pytest.raises(ExpressionError, match=re.escape(message)):
        polar(text, what="--r")


@pytest.mark.parametrize(
    "formula, message",
    [
        ("0.1*cos(phi)", "the radius must be a finite number > 0"),
        ("0.1 + 0.01*phi", "the outline would not close"),
        ("0.1/(phi - pi)", "must be a finite number > 0"),
        ("100", "look like millimetres; give them in metres"),
    ],
)
def test_bad_polar_wheels_are_refused(formula, message):
    with pytest.raises(OutlineError, match=re.escape(message)):
        polar(formula, 200)


def _csv_error(tmp_path, text, match):
    path = tmp_path / "wheel.csv"
    path.write_text(text)
    with pytest.raises(OutlineError, match=match) as exc:
        load_outline(path)
    assert str(path) in str(exc.value)
    return str(exc.value)


def test_bad_outline_files_are_refused_naming_file_and_segment(tmp_path):
    _csv_error(tmp_path, "x,z\n0.1,0\n0.1,nan\n0.2,0.1\n", r"line 3: point \(0\.1, nan\): must be finite")
    _csv_error(tmp_path, "x,z\n0.1,0\nabc,0\n", r"line 3: x = 'abc': not a number")
    _csv_error(tmp_path, "x,z\n0,0\n0.1,0\n0.1,0\n0.2,0.1\n", r"segment 1 \(line 3 to line 4\) has zero length")
    bow_tie = "x,z\n-0.1,-0.1\n0.1,0.1\n0.1,-0.1\n-0.1,0.1\n-0.1,-0.1\n"
    _csv_error(tmp_path, bow_tie, r"segment 0 \(line 2 to line 3\) crosses segment 2 \(line 4 to line 5\) at \(0, 0\)")
    sliver = "x,z\n-0.1,0\n0.1,0\n0.3,1e-14\n-0.1,0\n"
    _csv_error(tmp_path, sliver, r"orientation, hence which side is outside, cannot be decided")
    off_axle = "x,z\n0.2,-0.1\n0.4,-0.1\n0.4,0.1\n0.2,0.1\n0.2,-0.1\n"
    _csv_error(tmp_path, off_axle, r"the axle \(0, 0\) lies outside the solid outline")
    millimetres = "x,z\n-100,-100\n100,-100\n100,100\n-100,100\n-100,-100\n"
    text = _csv_error(tmp_path, millimetres, r"outer radius 141\.421 m > 10 m: the points look like millimetres")
    assert "give scale 0.001" in text
    mixed = "id,x,z\na,-0.1,-0.1\na,0.1,-0.1\na,0,0.1\na,-0.1,-0.1\nb,0,0\nb,0.2,0\n"
    _csv_error(tmp_path, mixed, r"1 closed and 1 open polylines")
    _csv_error(tmp_path, "x,y\n0,0\n", r"needs columns x and z")
    _csv_error(tmp_path, "x,z\n", r"wheel.csv: no points \(a header only")  # names the file
    with pytest.raises(OutlineError, match="unknown outline file type '.dxf'"):
        load_outline(tmp_path / "wheel.dxf")
    with pytest.raises(OutlineError, match="no such file"):
        load_outline(tmp_path / "missing.csv")


def test_a_closed_outline_missing_its_closing_point_is_refused(tmp_path):
    angle = 2 * math.pi * np.arange(120) / 120
    radius = 0.1 + 0.015 * np.cos(6 * angle)  # a six-lobed rim
    points = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
    rows = "".join(f"{x:.17g},{z:.17g}\n" for x, z in points)
    text = _csv_error(tmp_path, "x,z\n" + rows, r"open polyline ends 0\.00\d+ m from its start \(line 121 to line 2\)")
    assert "repeat its first point at its end" in text
    closed = tmp_path / "closed.csv"
    closed.write_text("x,z\n" + rows + rows.splitlines()[0] + "\n")
    assert load_outline(closed).solid
    # an open tread whose ends lie far apart stays a tread however finely it is sampled; so does a hook whose
    # ends are more than two point spacings apart
    arm = np.linspace(0.0, 1.0, 40)[:, None]
    v_spoke = np.vstack([arm * [0.1, 0.0], [0.1, 0.0] + arm[1:] * [-0.09, 0.02]])
    assert not from_points(v_spoke).solid
    hook = points[:-3]
    assert not from_points(hook).solid


def test_bad_meshes_and_drawings_are_refused(tmp_path):
    import trimesh

    stl = _stl_cylinder(tmp_path / "c.stl", 0.1, 32)
    with pytest.raises(OutlineError, match=r"section y = 0\.2: must lie inside the mesh's y extent \(-0\.05, 0\.05\)"):
        load_outline(stl, section_y=0.2)
    two = trimesh.util.concatenate(
        [trimesh.creation.box([0.1, 0.1, 0.1]), trimesh.creation.box([0.1, 0.1, 0.1]).apply_translation([0.3, 0, 0])]
    )
    (tmp_path / "two.stl").write_bytes(two.export(file_type="stl"))
    with pytest.raises(OutlineError, match=r"two.stl: section y = 0: 2 separate loops"):
        load_outline(tmp_path / "two.stl")
    box = trimesh.creation.box([0.1, 0.1, 0.1])
    side = int(np.flatnonzero(np.isclose(box.triangles_center[:, 0], -0.05))[0])  # one the mid-plane cuts
    holed = trimesh.Trimesh(box.vertices, np.delete(box.faces, side, axis=0), process=False)
    (tmp_path / "holed.stl").write_bytes(holed.export(file_type="stl"))
    with pytest.raises(OutlineError, match=r"holed.stl: section y = 0: .* joins 1 edges: the mesh is not closed"):
        load_outline(tmp_path / "holed.stl")
    (tmp_path / "bad.svg").write_text("<svg><path d='M 0 0 L'")
    with pytest.raises(OutlineError, match=r"bad.svg: not a readable SVG"):
        load_outline(tmp_path / "bad.svg")


def test_stl_section_keeps_the_outer_loop_and_takes_a_given_plane(tmp_path):
    import trimesh

    ring = trimesh.creation.annulus(r_min=0.02, r_max=0.1, height=0.1, sections=64)  # a rim with a hub bore
    ring.apply_transform(trimesh.transformations.rotation_matrix(math.pi / 2, [1, 0, 0]))
    (tmp_path / "ring.stl").write_bytes(ring.export(file_type="stl"))
    g = load_outline(tmp_path / "ring.stl", segment_length=math.inf, section_y=0.01)
    assert g.solid and g.n_segments == 64 and g.symmetry == 0
    assert g.outer_radius == pytest.approx(0.1, rel=1e-6) and g.parameters["section_y"] == 0.01


def test_numpy_points_file(tmp_path):
    g = grousered(0.1, 6, 0.01, thickness=0.005)
    np.save(tmp_path / "rim.npy", g.outline[0])
    u = load_outline(tmp_path / "rim.npy", segment_length=g.parameters["segment_length"])
    np.testing.assert_array_equal(u.x, g.x)
    assert u.symmetry == 6 and u.parameters["source"] == str(tmp_path / "rim.npy")


# --- the shipped examples (data/wheels/)

WHEELS = Path(__file__).parent.parent / "data" / "wheels"


def test_the_examples_are_what_their_script_writes(tmp_path):
    subprocess.run([sys.executable, str(WHEELS / "make_wheels.py"), str(tmp_path)], check=True)
    for name in ("grousered_rim.csv", "crowned_lugged_wheel.stl"):
        assert (tmp_path / name).read_bytes() == (WHEELS / name).read_bytes(), name


def test_the_grousered_example_is_the_grousered_rim():
    g = grousered(0.125, 16, 0.01, thickness=0.006)
    u = load_outline(WHEELS / "grousered_rim.csv", segment_length=g.parameters["segment_length"])
    np.testing.assert_array_equal(u.x, g.x)
    np.testing.assert_array_equal(u.normal_z, g.normal_z)
    assert u.symmetry == 16 and u.solid


def test_the_stl_example_is_its_formula_in_the_mid_plane():
    sys.path.insert(0, str(WHEELS))
    import make_wheels

    g = load_outline(WHEELS / "crowned_lugged_wheel.stl", segment_length=math.inf)
    ys = np.linspace(-make_wheels.WIDTH / 2, make_wheels.WIDTH / 2, make_wheels.N_Y)
    crown = make_wheels.crown(ys[make_wheels.N_Y // 2])  # the rings either side of the mid-plane, alike
    p = polar(f"({make_wheels.LUGGED_FORMULA})*{float(crown)!r}", make_wheels.N_PHI)
    np.testing.assert_allclose(g.vertices, p.vertices, rtol=0, atol=0.14 * 2.0**-23)  # float32 in the STL
    assert g.symmetry == make_wheels.N_LUGS


def test_config_entries_name_any_design():
    from rftcore.model.outlines import design_geometry
    from rftcore.studies.slip_curves import design_geometry as slip_curves_design

    csv = {"design": "outline", "file": str(WHEELS / "grousered_rim.csv"), "segment_length": 0.002}
    np.testing.assert_array_equal(design_geometry(csv).x, load_outline(WHEELS / "grousered_rim.csv", 1.0, 0.002).x)
    np.testing.assert_array_equal(
        slip_curves_design({**csv, "name": "rim", "tread_width": 0.1}).x, design_geometry(csv).x
    )
    assert design_geometry({"design": "polar", "r": "0.1", "n_segments": 64}).n_segments == 64
    rim = {"design": "grousered", "radius": 0.1, "n_grousers": 8, "grouser_height": 0.01, "grouser_thickness": 0.004}
    np.testing.assert_array_equal(design_geometry(rim).x, grousered(0.1, 8, 0.01, thickness=0.004).x)
    spoke = {"design": "four-spoke", "bend_angle_deg": 150.0, "length": 0.1}
    np.testing.assert_array_equal(design_geometry(spoke).x, four_spoke(150 * math.pi / 180, 0.1).x)
    with pytest.raises(ValueError, match=r"slip_curves.designs: design 'grousered' needs key 'n_grousers'"):
        slip_curves_design({"design": "grousered", "radius": 0.1})
    with pytest.raises(ExpressionError, match=r"convergence.wheels\[0\].r: unknown name 'x'"):
        design_geometry({"design": "polar", "r": "x"}, "convergence.wheels[0]")
    with pytest.raises(ValueError, match="design = 'hexagon': must be one of"):
        design_geometry({"design": "hexagon"})
