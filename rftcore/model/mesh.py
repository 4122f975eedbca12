"""Triangle meshes of wheels for the 3D law (docs/rft3d.md): extruded 2D designs, grousered cylinders, STL files.

Frame: the axle along y through the origin, x forward, z up (the 2D frame of :mod:`rftcore.model.geometry` with
y added), the wheel at rest (phase 0).  Every mesh is closed (watertight, consistently wound, normals outward):

- a solid 2D outline (superball, cylinder, :func:`rftcore.model.outlines.grousered`, any solid
  :class:`~rftcore.model.geometry.WheelGeometry`) becomes a
  prism of the given width: its rim subdivided across the width, its two sidewalls in rings about the axle (the
  outline must be star-shaped about the axle, as every wheel outline is);
- an open design (four-spoke, triangle: polylines of bars) becomes one closed thin box per bar, of a stated plate
  thickness (the plate's two faces are what the 2D law's one segment stands for);
- an STL file is read with ``trimesh`` in stated units and must be watertight.

Each quadrilateral of the surface is split into four triangles about its centre, so that a symmetric wheel's
facets are symmetric about the mid-plane y = 0 (a diagonal split would bias the moments about x and z).
:meth:`WheelMesh.kernel_arrays` gives the facet centroids, outward unit normals and areas.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from rftcore.model.geometry import WheelGeometry
from rftcore.model.validation import check_count, check_positive

if TYPE_CHECKING:  # trimesh is imported where a mesh is built (it costs every workflow job otherwise)
    import trimesh

#: Length units accepted for STL files, in metres.
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254}


@dataclass(frozen=True)
class WheelMesh:
    """A closed triangle mesh of a wheel in the wheel frame at rest (m).  ``symmetry`` as
    :attr:`WheelGeometry.symmetry` (0: round, None: unknown)."""

    design: str
    mesh: trimesh.Trimesh
    width: float
    outer_radius: float
    symmetry: int | None = None
    n_outline_edges: int = 0
    parameters: dict = field(default_factory=dict)
    #: Faces inside another part of the wheel (an open design's plates where they meet): no sand reaches them, so
    #: they carry no load (``kernel_arrays`` leaves them out).  None: every face is on the surface.
    covered: np.ndarray | None = None

    @property
    def n_facets(self) -> int:
        return int(len(self.mesh.faces))

    def kernel_arrays(self) -> tuple:
        """(cx, cy, cz, nx, ny, nz, area) of the faces that meet sand (not :attr:`covered`): contiguous float64
        arrays (m, unit normal, m^2), each a writable copy: trimesh's cached arrays are read-only, and Numba compiles
        a kernel once more for a read-only argument."""
        keep = slice(None) if self.covered is None else ~self.covered
        c = np.asarray(self.mesh.triangles_center, dtype=np.float64)[keep]
        n = np.asarray(self.mesh.face_normals, dtype=np.float64)[keep]
        a = np.asarray(self.mesh.area_faces, dtype=np.float64)[keep]
        return tuple(np.array(v, order="C") for v in (c[:, 0], c[:, 1], c[:, 2], n[:, 0], n[:, 1], n[:, 2], a))

    def tread_period(self) -> float:
        """The turn (rad) after which the wheel looks the same (as :func:`rftcore.api.interaction.tread_period`)."""
        if self.symmetry is None:
            return 2.0 * math.pi
        if self.symmetry == 0:
            return 2.0 * math.pi / max(self.n_outline_edges, 1)
        return 2.0 * math.pi / self.symmetry

    def scaled(self, factor: float) -> "WheelMesh":
        """Every length times ``factor``."""
        check_positive("factor", factor)
        m = self.mesh.copy()
        m.apply_scale(factor)
        return WheelMesh(
            self.design,
            m,
            self.width * factor,
            self.outer_radius * factor,
            self.symmetry,
            self.n_outline_edges,
            dict(self.parameters),
            self.covered,
        )


def _subdivided(points: np.ndarray, closed: bool, max_edge: float) -> np.ndarray:
    """The polyline's points with each edge split into equal pieces no longer than ``max_edge``."""
    pts = np.vstack([points, points[:1]]) if closed else points
    out = []
    for p, q in zip(pts[:-1], pts[1:]):
        k = max(1, math.ceil(np.hypot(*(q - p)) / max_edge - 1e-9))
        out.append(p + np.outer(np.arange(k) / k, q - p))
    if not closed:
        out.append(pts[-1:])
    return np.vstack(out)


def _quad_triangles(p00, p10, p11, p01, outward):
    """Four triangles of the quad p00-p10-p11-p01 about its centre, wound so their normals point along
    ``outward`` (float64[3])."""
    centre = 0.25 * (p00 + p10 + p11 + p01)
    tris = [(p00, p10, centre), (p10, p11, centre), (p11, p01, centre), (p01, p00, centre)]
    return [_oriented(t, outward) for t in tris]


def _oriented(tri, outward):
    a, b, c = tri
    return (a, b, c) if np.dot(np.cross(b - a, c - a), outward) >= 0.0 else (a, c, b)


def _patch(origin, along_a, along_b, na, nb, outward):
    """Triangles of the parallelogram origin + s along_a + t along_b (s, t in [0, 1]) in na x nb quads."""
    tris = []
    for i in range(na):
        for j in range(nb):
            p = [origin + (i + di) / na * along_a + (j + dj) / nb * along_b for di, dj in ((0, 0), (1, 0), (1, 1))]
            p.append(origin + i / na * along_a + (j + 1) / nb * along_b)
            tris.extend(_quad_triangles(p[0], p[1], p[2], p[3], outward))
    return tris


def _closed_mesh(triangles, design) -> trimesh.Trimesh:
    """A trimesh from a triangle soup (coincident vertices merged); ValueError unless it is watertight."""
    import trimesh

    soup = np.asarray(triangles, dtype=np.float64).reshape(-1, 3)
    mesh = trimesh.Trimesh(vertices=soup, faces=np.arange(soup.shape[0]).reshape(-1, 3), process=True)
    check_watertight(mesh, design)
    return mesh


def check_watertight(mesh: trimesh.Trimesh, name: str) -> None:
    """ValueError naming ``name`` unless the mesh is watertight and consistently wound with outward normals."""
    if not mesh.is_watertight:
        raise ValueError(
            f"mesh {name!r}: not watertight (every edge must be shared by exactly two facets; "
            f"{len(mesh.faces)} facets); a solid wheel's surface must be closed for the leading-facet rule"
        )
    if not mesh.is_winding_consistent:
        raise ValueError(f"mesh {name!r}: facet winding is inconsistent (normals must all point outward)")
    if mesh.volume <= 0.0:
        mesh.invert()  # wound inside out: normals turned outward


def _prism(outline: np.ndarray, width: float, n_width: int, n_radial: int):
    """Triangles of a solid outline (x, z) (closed polygon, star-shaped about the origin) extruded along y."""
    x, z = outline[:, 0], outline[:, 1]
    if 0.5 * np.sum(x * np.roll(z, -1) - np.roll(x, -1) * z) < 0.0:
        outline = outline[::-1]  # counter-clockwise in (x, z)
    nxt = np.roll(outline, -1, axis=0)
    cross = outline[:, 0] * nxt[:, 1] - nxt[:, 0] * outline[:, 1]
    if np.any(cross <= 0.0):
        raise ValueError(
            "outline: a solid outline must be star-shaped about the axle (every edge seen from the axle "
            f"turning counter-clockwise; {int(np.count_nonzero(cross <= 0.0))} edges are not)"
        )
    half = 0.5 * width
    tris = []
    ey = np.array([0.0, 1.0, 0.0])
    for p, q in zip(outline, nxt):
        p3 = np.array([p[0], -half, p[1]])
        d = np.array([q[0] - p[0], 0.0, q[1] - p[1]])
        outward = np.array([d[2], 0.0, -d[0]])
        tris.extend(_patch(p3, d, width * ey, 1, n_width, outward))
    fractions = np.linspace(0.0, 1.0, n_radial + 1)
    for sign in (-1.0, 1.0):
        outward = sign * ey
        for k in range(n_radial):
            f0, f1 = fractions[k], fractions[k + 1]
            for p, q in zip(outline, nxt):
                a = np.array([f0 * p[0], sign * half, f0 * p[1]])
                b = np.array([f0 * q[0], sign * half, f0 * q[1]])
                c = np.array([f1 * q[0], sign * half, f1 * q[1]])
                d = np.array([f1 * p[0], sign * half, f1 * p[1]])
                if k > 0:
                    tris.append(_oriented((a, b, c), outward))
                tris.append(_oriented((a, c, d), outward))
    return tris


def _box_frame(p: np.ndarray, q: np.ndarray, width: float, thickness: float):
    """The box about the bar p-q (x, z): its corner o, its edges (a along the bar, t its thickness in the plane,
    w its width along y) and the unit vectors u along the bar and m across it."""
    d2 = q - p
    length = float(np.hypot(*d2))
    u = np.array([d2[0], 0.0, d2[1]]) / length  # along the bar
    m = np.array([u[2], 0.0, -u[0]])  # in-plane normal
    o = np.array([p[0], -0.5 * width, p[1]]) - 0.5 * thickness * m
    return o, (length * u, thickness * m, width * np.array([0.0, 1.0, 0.0])), (u, m)


def _inside_box(points: np.ndarray, frame, tol: float) -> np.ndarray:
    """Which points lie inside the box ``frame`` (:func:`_box_frame`) by more than ``tol`` (m) from every face."""
    o, edges, _ = frame
    inside = np.ones(len(points), dtype=bool)
    for e in edges:
        size = float(np.linalg.norm(e))
        s = (points - o) @ (e / size)
        inside &= (s > tol) & (s < size - tol)
    return inside


def _bar_box(p: np.ndarray, q: np.ndarray, width: float, thickness: float, n_along: int, n_width: int):
    """Triangles of a closed box about the bar p-q (x, z): thickness across it in the plane, width along y."""
    o, (a, t, w), (u, m) = _box_frame(p, q, width, thickness)
    ey = np.array([0.0, 1.0, 0.0])
    tris = []
    tris += _patch(o, a, w, n_along, n_width, -m)  # back face
    tris += _patch(o + t, a, w, n_along, n_width, m)  # front face
    tris += _patch(o, a, t, n_along, 1, -ey)  # sidewall y = -W/2
    tris += _patch(o + w, a, t, n_along, 1, ey)  # sidewall y = +W/2
    tris += _patch(o, t, w, 1, n_width, -u)  # end at p
    tris += _patch(o + a, t, w, 1, n_width, u)  # end at q
    return tris


def extruded(
    geometry: WheelGeometry,
    width: float,
    *,
    plate_thickness: float | None = None,
    max_edge: float | None = None,
    n_width: int = 1,
    n_radial: int = 6,
) -> WheelMesh:
    """The closed mesh of a 2D design extruded over ``width`` (m), centred on y = 0.

    Solid designs: the outline as a prism (rim edges no longer than ``max_edge``, default the longest 2D
    segment, so the rim has the 2D segments' resolution; ``n_radial`` rings on each sidewall).  Open designs:
    each bar a closed box of ``plate_thickness`` (m, required), split along its length into pieces no longer
    than ``max_edge`` (default: the 2D segment length).  ``n_width`` strips across the width.
    """
    import trimesh

    if not isinstance(geometry, WheelGeometry):
        raise TypeError(f"geometry = {geometry!r}: must be a rftcore.WheelGeometry")
    check_positive("width", width)
    check_count("n_width", n_width, 1)
    check_count("n_radial", n_radial, 1)
    if max_edge is not None:
        check_positive("max_edge", max_edge)
    params = {"width": float(width), "n_width": n_width, **geometry.parameters}
    if geometry.solid:
        if len(geometry.outline) != 1:
            raise ValueError(f"geometry {geometry.design!r}: a solid design needs one closed outline")
        outline = np.asarray(geometry.outline[0], dtype=np.float64)
        if np.allclose(outline[0], outline[-1]):
            outline = outline[:-1]
        # the 2D segments' resolution by default: an outline of corners (a grousered rim) is split as its segments
        step = max_edge if max_edge is not None else float(np.max(geometry.length)) * (1.0 + 1e-9)
        outline = _subdivided(outline, True, step)
        tris = _prism(outline, float(width), n_width, n_radial)
        n_edges = outline.shape[0]
        params["n_radial"] = n_radial
    else:
        if plate_thickness is None:
            raise ValueError(
                f"plate_thickness = None: the open design {geometry.design!r} is meshed as plates of a stated "
                "thickness; give plate_thickness > 0 m"
            )
        check_positive("plate_thickness", plate_thickness)
        step = max_edge if max_edge is not None else float(np.min(geometry.length))
        boxes, frames = [], []
        n_edges = 0
        for line in geometry.outline:
            line = np.asarray(line, dtype=np.float64)
            for p, q in zip(line[:-1], line[1:]):
                n_along = max(1, math.ceil(float(np.hypot(*(q - p))) / step - 1e-9))
                box = _bar_box(p, q, float(width), float(plate_thickness), n_along, n_width)
                boxes.append(_closed_mesh(box, geometry.design))  # each box closed on its own: bars may touch
                frames.append(_box_frame(p, q, float(width), float(plate_thickness)))
                n_edges += n_along
        params["plate_thickness"] = float(plate_thickness)
        mesh = trimesh.util.concatenate(boxes)
        check_watertight(mesh, geometry.design)
        # where plates meet (the hub, a spoke's bend), the faces of one inside another carry no load (Newton's
        # 3D-RFT removes such covered patches): a face counts as covered when its centroid is inside another box
        owner = np.repeat(np.arange(len(boxes)), [len(b.faces) for b in boxes])
        centres = np.asarray(mesh.triangles_center)
        covered = np.zeros(len(centres), dtype=bool)
        for i, frame in enumerate(frames):
            covered |= (owner != i) & _inside_box(centres, frame, 1e-9 * float(plate_thickness))
    if geometry.solid:
        mesh = _closed_mesh(tris, geometry.design)
        covered = None
    radius = float(np.max(np.hypot(mesh.vertices[:, 0], mesh.vertices[:, 2])))
    return WheelMesh(geometry.design, mesh, float(width), radius, geometry.symmetry, n_edges, params, covered)


def from_stl(path, units: str, *, design: str = "stl", symmetry: int | None = None) -> WheelMesh:
    """A wheel from an STL file in ``units`` (one of :data:`UNITS`): the axle along y through the file's origin.

    ValueError for unknown units or a mesh that is not watertight."""
    import trimesh

    if units not in UNITS:
        raise ValueError(f"units = {units!r}: must be one of {sorted(UNITS)}")
    mesh = trimesh.load_mesh(str(path), file_type="stl")
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ValueError(f"STL file {str(path)!r}: holds no triangle mesh")
    mesh.apply_scale(UNITS[units])
    check_watertight(mesh, str(path))
    v = mesh.vertices
    width = float(np.ptp(v[:, 1]))
    radius = float(np.max(np.hypot(v[:, 0], v[:, 2])))
    return WheelMesh(design, mesh, width, radius, symmetry, 0, {"source": str(path), "units": units})
