"""The report's interactive 3D view (plotly): the scan as a shaded mesh,
decimated to a size a browser turns smoothly, the section and landmark curves
as lines, and the landmarks as markers whose hover label gives the ID and the
canonical coordinates.  Embedded in the page with plotly.js inline, so the page
works offline."""

from __future__ import annotations

import numpy as np

#: Most triangles of the scan drawn in the 3D view.
MAX_VIEW_FACES = 30_000
#: Most points drawn for a scan without faces (a point cloud).
MAX_VIEW_POINTS = 20_000
#: The plot's element id (fixed, so the page is the same bytes for the same scan).
DIV_ID = "scanblock-3d"
#: How far the curves and the landmark markers are drawn off the surface, along its normal (mm),
#: so the mesh does not hide them (the hover labels give the landmarks' own coordinates).
CURVE_LIFT_MM = 2.0
MARKER_LIFT_MM = 6.0
#: Landmark families (legend entries), in legend order: the IDs each holds, without _left/_right.
FAMILIES = {"neck": ("back_neck", "front_neck", "side_neck"), "shoulder": ("shoulder",),
            "armpit": ("axilla", "front_axilla_fold", "back_axilla_fold", "front_mid_axilla", "back_mid_axilla"),
            "bust": ("bust",), "back": ("scapular", "back_protrusion"),
            "waist": ("back_waist", "front_waist", "side_waist")}
FAMILY_COLOURS = {"neck": "#d62728", "shoulder": "#9467bd", "armpit": "#8c564b", "bust": "#e377c2",
                  "back": "#17becf", "waist": "#1f77b4", "other": "#444444"}
SECTION_COLOUR = "#e8902a"
MESH_COLOUR = "#d9cbbd"
#: Camera eyes (plotly scene units) of the view buttons; the subject faces -Y, her left is +X.
CAMERAS = {"front": (0.0, -3.0, 0.3), "left side": (3.0, 0.0, 0.3), "back": (0.0, 3.0, 0.3),
           "right side": (-3.0, 0.0, 0.3)}


def family(landmark_id: str) -> str:
    """The legend family of a landmark ID (``other`` for an unknown one)."""
    base = landmark_id.removesuffix("_left").removesuffix("_right")
    for fam, bases in FAMILIES.items():
        if base in bases:
            return fam
    return "other"


def _cluster(vertices: np.ndarray, faces: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertex clustering on a grid of ``cell`` mm: each occupied cell keeps the
    scan vertex nearest the mean of its vertices; faces that collapse are dropped."""
    g = np.floor((vertices - vertices.min(axis=0)) / cell).astype(np.int64)
    size = g.max(axis=0) + 1
    _, cid = np.unique((g[:, 0] * size[1] + g[:, 1]) * size[2] + g[:, 2], return_inverse=True)
    cid = cid.ravel()
    n = cid.max() + 1
    counts = np.bincount(cid, minlength=n)[:, None]
    mean = np.column_stack([np.bincount(cid, vertices[:, a], minlength=n) for a in range(3)]) / counts
    dist = np.einsum("ij,ij->i", vertices - mean[cid], vertices - mean[cid])
    order = np.lexsort((np.arange(len(vertices)), dist, cid))  # by cell, then distance, then index
    first = np.ones(len(order), bool)
    first[1:] = cid[order][1:] != cid[order][:-1]
    rep = np.empty(n, np.int64)
    rep[cid[order][first]] = order[first]
    f = cid[faces]
    f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
    sf = np.sort(f, axis=1)
    key = (sf[:, 0] * n + sf[:, 1]) * n + sf[:, 2] if n < 2_000_000 else sf  # n**3 fits in int64
    _, keep = np.unique(key, axis=0, return_index=True)
    f = f[np.sort(keep)]
    used, f = np.unique(f, return_inverse=True)
    return vertices[rep[used]], f.reshape(-1, 3)


def _area(vertices: np.ndarray, faces: np.ndarray, chunk: int = 250_000) -> float:
    """Total area of the faces, a chunk of faces at a time (bounded memory)."""
    total = 0.0
    for i in range(0, len(faces), chunk):
        a, b, c = (vertices[faces[i:i + chunk, k]] for k in range(3))
        total += 0.5 * float(np.linalg.norm(np.cross(b - a, c - a), axis=1).sum())
    return total


def decimate(vertices: np.ndarray, faces: np.ndarray, max_faces: int = MAX_VIEW_FACES
             ) -> tuple[np.ndarray, np.ndarray]:
    """(vertices, faces) of at most ``max_faces`` triangles, by vertex clustering on
    a grid coarsened until the mesh is small enough, each coarser grid clustering
    the last one's mesh (deterministic; the vertices kept are scan vertices).
    A mesh already small enough is returned as it is."""
    vertices = np.asarray(vertices, float)
    faces = np.asarray(faces, np.int64)
    if len(faces) <= max_faces:
        return vertices, faces
    area = _area(vertices, faces)
    cell = np.sqrt(2.0 * area / max_faces)  # a grid of cell h meshes a surface of area A in ~2A/h^2 triangles
    v, f = _cluster(vertices, faces, cell)
    while len(f) > max_faces:  # coarser, from the clustered mesh (its vertices are scan vertices)
        cell *= 1.1
        v, f = _cluster(v, f, cell)
    return v, f


def _vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    cross = np.cross(b - a, c - a)
    n = np.zeros_like(vertices)
    for k in range(3):
        np.add.at(n, faces[:, k], cross)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)


def _lift(points: np.ndarray, normals: np.ndarray | None, tree, mm: float = CURVE_LIFT_MM) -> np.ndarray:
    """Points moved ``mm`` off the surface along the normal at the nearest vertex."""
    if normals is None:
        return points
    _, i = tree.query(points)
    return points + mm * normals[i]


def _line(points: np.ndarray) -> dict:
    return {"x": points[:, 0].astype(np.float32), "y": points[:, 1].astype(np.float32),
            "z": points[:, 2].astype(np.float32)}


def figure(result, max_faces: int = MAX_VIEW_FACES, sections_every: int = 10):
    """The 3D view of a :class:`landmarks.LandmarkResult` as a plotly Figure.

    Traces, in order: the scan (``mesh3d``, at most ``max_faces`` triangles; a
    ``scatter3d`` of points for a point cloud), the torso sections (one
    ``scatter3d`` line trace, hidden until its legend entry is clicked), one
    line trace per landmark curve (named as in ``result.curves``), and one
    marker trace per landmark family whose ``text`` are the landmark IDs.
    """
    import plotly.graph_objects as go
    from matplotlib.colors import to_hex
    from scipy.spatial import cKDTree

    from .pictures import CURVE_COLOURS

    scan = result.scan
    traces = []
    if scan.faces is not None and len(scan.faces):
        v, f = decimate(scan.vertices, scan.faces, max_faces)
        normals = _vertex_normals(v, f)
        idx = np.uint16 if len(v) < 2 ** 16 else np.uint32
        traces.append(go.Mesh3d(
            name="scan", **_line(v), i=f[:, 0].astype(idx), j=f[:, 1].astype(idx), k=f[:, 2].astype(idx),
            color=MESH_COLOUR, flatshading=False, showlegend=True, hoverinfo="skip",
            lighting={"ambient": 0.45, "diffuse": 0.8, "specular": 0.15, "roughness": 0.6, "fresnel": 0.1},
            lightposition={"x": -1500, "y": -3000, "z": 3000}))
    else:
        v = scan.vertices[::max(1, int(np.ceil(len(scan.vertices) / MAX_VIEW_POINTS)))]
        normals = None
        traces.append(go.Scatter3d(name="scan", mode="markers", **_line(v), hoverinfo="skip",
                                   marker={"size": 1.5, "color": "#999999"}))
    tree = cKDTree(v)
    body = result.body
    if body is not None:
        parts = []
        every = range(0, len(body.heights), sections_every)
        for c in body.torsos(every):
            if c is not None:
                parts += [_lift(c.points3d(np.linspace(0, 1, 90)), normals, tree), np.full((1, 3), np.nan)]
        if parts:
            traces.append(go.Scatter3d(name="sections", mode="lines", **_line(np.vstack(parts)),
                                       line={"color": SECTION_COLOUR, "width": 1.5}, visible="legendonly",
                                       hoverinfo="skip", connectgaps=False))
    for name, c in result.curves.items():
        pts = _lift(c.points3d(np.linspace(0, 1, 200)), normals, tree)
        traces.append(go.Scatter3d(name=name, mode="lines", **_line(pts),
                                   line={"color": to_hex(CURVE_COLOURS.get(name, "k")), "width": 6},
                                   hovertemplate=f"{name}<extra></extra>"))
    found = {k: l.position for k, l in result.landmarks.items() if l.found}
    for fam in [*FAMILIES, "other"]:
        ids = [k for k in found if family(k) == fam]
        if not ids:
            continue
        p = np.array([found[k] for k in ids], float)
        traces.append(go.Scatter3d(
            name=f"{fam} landmarks", mode="markers", **_line(_lift(p, normals, tree, MARKER_LIFT_MM)), text=ids,
            customdata=np.round(p, 2), marker={"size": 5, "color": FAMILY_COLOURS[fam],
                                               "line": {"color": "#222222", "width": 1}},
            hovertemplate="<b>%{text}</b><br>x %{customdata[0]:.1f} mm<br>y %{customdata[1]:.1f} mm"
                          "<br>z %{customdata[2]:.1f} mm<extra></extra>"))
    axis = {"showbackground": False, "gridcolor": "#e4e4e4", "zerolinecolor": "#cccccc", "ticksuffix": " "}
    buttons = [{"label": n, "method": "relayout",
                "args": [{"scene.camera": {"eye": dict(zip("xyz", e)), "up": {"x": 0, "y": 0, "z": 1},
                                           "center": {"x": 0, "y": 0, "z": 0}}}]} for n, e in CAMERAS.items()]
    front = CAMERAS["front"]
    return go.Figure(traces, layout={
        "width": 1000, "height": 900, "margin": {"l": 0, "r": 0, "t": 30, "b": 0}, "paper_bgcolor": "white",
        "hoverlabel": {"font": {"size": 12}}, "legend": {"itemsizing": "constant", "x": 0.0, "y": 0.98},
        "scene": {"aspectmode": "data", "xaxis": {**axis, "title": {"text": "x (mm)"}},
                  "yaxis": {**axis, "title": {"text": "y (mm)"}}, "zaxis": {**axis, "title": {"text": "z (mm)"}},
                  "camera": {"eye": dict(zip("xyz", front)), "up": {"x": 0, "y": 0, "z": 1},
                             "projection": {"type": "perspective"}}},
        "updatemenus": [{"type": "buttons", "direction": "right", "x": 0.5, "xanchor": "center", "y": 1.0,
                         "yanchor": "bottom", "pad": {"t": 0, "b": 0}, "showactive": False, "buttons": buttons}]})


#: Run once the plot is drawn: marks the page for the tests (the trace types drawn, whether there is
#: a WebGL canvas, where the plot and its legend are on the page, in CSS pixels).
_POST_SCRIPT = """var gd = document.getElementById('{plot_id}'), d = document.body.dataset;
function box(el) {
  var r = el.getBoundingClientRect();
  return [r.left, r.top, r.right, r.bottom].map(Math.round).join(',');
}
d.traces = gd._fullData.map(function (t) { return t.type; }).join(',');
d.webgl = String(!!gd.querySelector('.gl-container canvas'));
d.plotBox = box(gd); d.legendBox = box(gd.querySelector('.legend'));
d.rendered = 'ok';"""


def view_html(result, **kwargs) -> str:
    """The 3D view as an HTML fragment with plotly.js inline (works offline)."""
    import plotly.io as pio

    return pio.to_html(figure(result, **kwargs), full_html=False, include_plotlyjs=True, div_id=DIV_ID,
                       include_mathjax=False, post_script=_POST_SCRIPT, validate=True,
                       config={"displaylogo": False, "responsive": False, "scrollZoom": True})
