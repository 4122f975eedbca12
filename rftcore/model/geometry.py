"""Wheel geometries as segment sets in the wheel frame (axle at the origin, x right, z up).

Each factory returns a :class:`WheelGeometry` of segment midpoints, lengths,
attack angles beta and (for solid wheels) outward normals, at t = 0.  The
attack angle is minus the segment's direction angle (A.1: a bar bent up by
pi - theta has beta = -(pi - theta)); only 2 beta matters, so a segment's
direction sign is irrelevant.  Treads are copied by clockwise rotations of
2 pi / n_treads, as the wheel turns (A.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rftcore.model.validation import check_count, check_positive


@dataclass(frozen=True)
class WheelGeometry:
    """Segments of a wheel at t = 0. Lengths in m, angles in rad."""

    design: str
    x: np.ndarray
    z: np.ndarray
    beta: np.ndarray
    length: np.ndarray
    normal_x: np.ndarray
    normal_z: np.ndarray
    solid: bool
    characteristic_length: float  # L (four-spoke, triangle height) or R (superball)
    outer_radius: float  # largest distance of the body from the axle
    outline: tuple = ()  # polylines (k, 2) of the body, for drawing
    parameters: dict = field(default_factory=dict)  # design parameters, SI
    # Rotational symmetry order: the wheel looks the same after 2 pi / symmetry of turn (four-spoke and triangle:
    # n_treads, superball: 4); 0: no rotational period (a round wheel); None: unknown.  It sets the shortest
    # interval between period markers (docs/model.md, "Statuses and what ok means").
    symmetry: int | None = None

    @property
    def n_segments(self) -> int:
        return int(self.x.shape[0])

    @property
    def vertices(self) -> np.ndarray:
        """(k, 2) corner points of the body: its lowest point is one of them."""
        return np.concatenate(self.outline) if self.outline else np.column_stack([self.x, self.z])

    def scaled(self, factor: float) -> "WheelGeometry":
        """The same design with every length multiplied by ``factor`` (eq. 2.12: L -> B L)."""
        check_positive("factor", factor)
        params = {k: (v * factor if k in LENGTH_PARAMETERS else v) for k, v in self.parameters.items()}
        return WheelGeometry(
            self.design,
            self.x * factor,
            self.z * factor,
            self.beta,
            self.length * factor,
            self.normal_x,
            self.normal_z,
            self.solid,
            self.characteristic_length * factor,
            self.outer_radius * factor,
            tuple(p * factor for p in self.outline),
            params,
            self.symmetry,
        )


#: Design parameters that are lengths (scaled by :meth:`WheelGeometry.scaled`, divided out by the similarity transform).
LENGTH_PARAMETERS = {"length", "radius", "height", "width", "vertex_depth", "thickness", "segment_length", "section_y"}


def _polyline_segments(vertices: np.ndarray, segments_per_bar: int):
    """Split each bar of a polyline into equal segments: midpoints, beta, lengths (A.1)."""
    xs, zs, betas, lengths = [], [], [], []
    fractions = (2.0 * np.arange(1, segments_per_bar + 1) - 1.0) / (2.0 * segments_per_bar)
    for (x0, z0), (x1, z1) in zip(vertices[:-1], vertices[1:]):
        dx, dz = x1 - x0, z1 - z0
        bar = math.hypot(dx, dz)
        xs.append(x0 + fractions * dx)
        zs.append(z0 + fractions * dz)
        betas.append(np.full(segments_per_bar, -math.atan2(dz, dx)))
        lengths.append(np.full(segments_per_bar, bar / segments_per_bar))
    return np.concatenate(xs), np.concatenate(zs), np.concatenate(betas), np.concatenate(lengths)


def _rotate_clockwise(x, z, angle):
    c, s = math.cos(angle), math.sin(angle)
    return c * x + s * z, -s * x + c * z


def _treaded(design, tread_vertices, segments_per_bar, n_treads, characteristic_length, parameters):
    """A wheel of n_treads copies of one tread polyline, tread 0 pointing along +x."""
    x0, z0, beta0, len0 = _polyline_segments(tread_vertices, segments_per_bar)
    xs, zs, betas, outline = [], [], [], []
    for j in range(n_treads):
        angle = j * 2.0 * math.pi / n_treads
        x, z = _rotate_clockwise(x0, z0, angle)
        xs.append(x)
        zs.append(z)
        betas.append(beta0 + angle)
        vx, vz = _rotate_clockwise(tread_vertices[:, 0], tread_vertices[:, 1], angle)
        outline.append(np.column_stack([vx, vz]))
    n = n_treads * x0.shape[0]
    outer = float(np.max(np.hypot(tread_vertices[:, 0], tread_vertices[:, 1])))
    return WheelGeometry(
        design,
        np.concatenate(xs),
        np.concatenate(zs),
        np.concatenate(betas),
        np.tile(len0, n_treads),
        np.zeros(n),
        np.zeros(n),
        False,
        characteristic_length,
        outer,
        tuple(outline),
        parameters,
        n_treads,
    )


def four_spoke(bend_angle: float, length: float, segments_per_bar: int = 45, n_treads: int = 4) -> WheelGeometry:
    """Four-spoke wheel (Fig. 2-1, A.1): bars of length L from the axle, bent at the hinge by theta.

    Tread 0 runs from the axle along +x to the hinge at (L, 0), then on to
    (L + L cos(pi - theta), L sin(pi - theta)); theta = pi is a straight spoke,
    theta < pi bends the outer bar back against the clockwise rotation.
    """
    if not (isinstance(bend_angle, (int, float, np.floating)) and 0.0 < bend_angle < 2.0 * math.pi):
        raise ValueError(f"bend_angle = {bend_angle!r} rad: must be in (0, 2 pi) (0 to 360 deg, exclusive)")
    check_positive("length", length)
    check_count("segments_per_bar", segments_per_bar, 1)
    check_count("n_treads", n_treads, 1)
    bend = math.pi - bend_angle
    vertices = np.array([[0.0, 0.0], [length, 0.0], [length + length * math.cos(bend), length * math.sin(bend)]])
    params = {
        "bend_angle": float(bend_angle),
        "length": float(length),
        "segments_per_bar": segments_per_bar,
        "n_treads": n_treads,
    }
    return _treaded("four-spoke", vertices, segments_per_bar, n_treads, float(length), params)


def triangle_wheel(
    vertex_depth: float, height: float, width: float, segments_per_bar: int = 45, n_treads: int = 4
) -> WheelGeometry:
    """Triangle-tread wheel (section 2.4.3, Fig. 2-21): each tread two bars meeting at a vertex.

    Tread 0 runs from the axle to the vertex at (vertex_depth, width) and on to
    the tip at (height, 0): the tread's height and width are fixed, the vertex
    depth (distance from the axle along the tread) is the design parameter.
    A positive width puts the vertex on the trailing side, as a four-spoke
    wheel with theta < 180 deg bends.
    """
    check_positive("height", height)
    if not (isinstance(vertex_depth, (int, float, np.floating)) and 0.0 < vertex_depth < height):
        raise ValueError(f"vertex_depth = {vertex_depth!r} m: must be in (0, height = {height})")
    if not (isinstance(width, (int, float, np.floating)) and math.isfinite(width)):
        raise ValueError(f"width = {width!r} m: must be a finite number")
    check_count("segments_per_bar", segments_per_bar, 1)
    check_count("n_treads", n_treads, 1)
    vertices = np.array([[0.0, 0.0], [vertex_depth, width], [height, 0.0]])
    params = {
        "vertex_depth": float(vertex_depth),
        "height": float(height),
        "width": float(width),
        "segments_per_bar": segments_per_bar,
        "n_treads": n_treads,
    }
    return _treaded("triangle", vertices, segments_per_bar, n_treads, float(height), params)


def solid_from_polygon(
    design: str,
    polygon: np.ndarray,
    characteristic_length: float,
    parameters: dict,
    symmetry: int | None,
    outer_radius: float | None = None,
) -> WheelGeometry:
    """A solid wheel whose segments are the edges of a counter-clockwise polygon (k, 2), first vertex not repeated.

    Midpoints, beta = minus the edge's direction angle and outward normals (dz, -dx) / |d| (eq. 2.1's superball,
    A.3, and every solid outline).  ``outer_radius`` (m) where the curve gives it exactly (the superball's R on the
    axes); default the farthest vertex.
    """
    following = np.roll(polygon, -1, axis=0)
    dx, dz = (following - polygon).T
    length = np.hypot(dx, dz)
    if outer_radius is None:
        outer_radius = np.max(np.hypot(polygon[:, 0], polygon[:, 1]))
    return WheelGeometry(
        design,
        0.5 * (polygon[:, 0] + following[:, 0]),
        0.5 * (polygon[:, 1] + following[:, 1]),
        -np.arctan2(dz, dx),
        length,
        dz / length,
        -dx / length,
        True,
        float(characteristic_length),
        float(outer_radius),
        (np.vstack([polygon, polygon[:1]]),),
        parameters,
        symmetry,
    )


def superball_radius(polar_angle, chi: float, radius: float):
    """r(phi) of |x/R|^(2 chi) + |z/R|^(2 chi) = 1 (eq. 2.1) along polar angle phi."""
    c = np.abs(np.cos(polar_angle))
    s = np.abs(np.sin(polar_angle))
    return radius * (c ** (2.0 * chi) + s ** (2.0 * chi)) ** (-1.0 / (2.0 * chi))


def superball(chi: float, radius: float, n_segments: int = 200, design: str = "superball") -> WheelGeometry:
    """Solid superball wheel (eq. 2.1, A.3): a polygon with vertices on the curve.

    Vertices sit at equally spaced polar angles from (R, 0), counter-clockwise,
    as in A.3; segments are the polygon's edges, with outward normals
    (dz, -dx)/|d|.  n_segments must be a multiple of 4 so that the polygon
    keeps the shape's four-fold symmetry.  (A.3 pairs edge-midpoint chords with
    the lengths of the neighbouring edges, off by half a segment; we use the
    edges themselves: see docs/model.md.)
    """
    check_positive("chi", chi)
    check_positive("radius", radius)
    check_count("n_segments", n_segments, 8, multiple=4)
    phi = np.arange(n_segments) * (2.0 * math.pi / n_segments)
    r = superball_radius(phi, chi, radius)
    vx = r * np.cos(phi)
    vz = r * np.sin(phi)
    # The vertices on the axes exactly (cos(pi/2) is 6e-17, not 0, and |6e-17|^(2 chi) is not negligible).
    quarter = n_segments // 4
    r[::quarter] = radius
    vx[::quarter] = radius * np.array([1.0, 0.0, -1.0, 0.0])
    vz[::quarter] = radius * np.array([0.0, 1.0, 0.0, -1.0])
    params = {"chi": float(chi), "radius": float(radius), "n_segments": n_segments}
    symmetry = 0 if design == "cylinder" else 4
    return solid_from_polygon(design, np.column_stack([vx, vz]), radius, params, symmetry, np.max(r))


def cylinder(radius: float, n_segments: int = 200) -> WheelGeometry:
    """Round solid wheel: a superball with chi = 1."""
    return superball(1.0, radius, n_segments, design="cylinder")


DESIGNS = ("four-spoke", "superball", "triangle", "cylinder")


def open_rim_cylinder(radius: float, n_segments: int = 200) -> WheelGeometry:
    """A cylinder whose buried rim segments all feel RFT stresses (no n.v > 0 rule).

    Under the thesis' solid-wheel rule a polygon turning about its centre has
    n.v independent of the rotation at every edge midpoint, so the spinning
    cylinder gets no drive and stays put; a smoothed rule only leaks force in
    proportion to its ramp width (docs/experiments.md).  While the axle is above
    the surface every buried rim segment faces down into the bed (n_z < 0): the
    arc a loaded wheel presses on whatever its velocity.  Counting all of it is
    the treatment; it over-counts the arc behind the lowest point, which a real
    wheel partly leaves.
    """
    g = cylinder(radius, n_segments)
    return WheelGeometry(
        g.design,
        g.x,
        g.z,
        g.beta,
        g.length,
        g.normal_x,
        g.normal_z,
        False,
        g.characteristic_length,
        g.outer_radius,
        g.outline,
        {**g.parameters, "contact": "open rim"},
        n_segments,  # no solid-wheel chatter: the rim polygon's own order, as a superball's crossings are kept
    )
