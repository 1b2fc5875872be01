"""One self-contained HTML page of a scan's results: an interactive 3D view
(drag to turn, wheel to zoom; plain canvas JavaScript, nothing loaded from the
network, so it works offline), the pictures, the measurement, shape and
landmark tables, and the drafted block."""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

import numpy as np

#: Most scan points drawn in the 3D view.
MAX_VIEW_POINTS = 8000

_JS = r"""
(function () {
  const D = JSON.parse(document.getElementById('scene').textContent);
  const cv = document.getElementById('view'), ctx = cv.getContext('2d');
  const wrap = document.getElementById('viewwrap');
  let yaw = 0.5, pitch = 0.12, zoom = 1.0, drag = null;
  const c = D.centre, R = D.radius;
  const labels = {};
  for (const [id, p] of Object.entries(D.landmarks)) {
    const el = document.createElement('div');
    el.className = 'lm'; el.id = 'lm-' + id; el.textContent = id;
    wrap.appendChild(el); labels[id] = el;
  }
  function proj(p) {
    const x = p[0] - c[0], y = p[1] - c[1], z = p[2] - c[2];
    const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
    const x1 = cy * x + sy * y, y1 = -sy * x + cy * y;          // turn about the vertical
    const d = cp * y1 - sp * z, z1 = sp * y1 + cp * z;           // tilt
    const s = zoom * 0.48 * Math.min(cv.width, cv.height) / R;
    return [cv.width / 2 + s * x1, cv.height / 2 - s * z1, d];
  }
  function draw() {
    ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, cv.width, cv.height);
    const P = D.points.map(proj);
    const order = P.map((_, i) => i).sort((a, b) => P[b][2] - P[a][2]);
    for (const i of order) {
      const g = Math.max(60, Math.min(210, 140 + 0.35 * P[i][2]));
      ctx.fillStyle = 'rgb(' + g + ',' + g + ',' + g + ')';
      ctx.fillRect(P[i][0], P[i][1], 1.6, 1.6);
    }
    for (const cu of D.curves) {
      ctx.strokeStyle = cu.colour; ctx.lineWidth = cu.width; ctx.beginPath();
      cu.points.forEach((p, k) => { const q = proj(p); k ? ctx.lineTo(q[0], q[1]) : ctx.moveTo(q[0], q[1]); });
      ctx.stroke();
    }
    ctx.fillStyle = '#c00';
    for (const [id, p] of Object.entries(D.landmarks)) {
      const q = proj(p);
      ctx.beginPath(); ctx.arc(q[0], q[1], 3, 0, 2 * Math.PI); ctx.fill();
      labels[id].style.left = (q[0] + 5) + 'px'; labels[id].style.top = (q[1] - 7) + 'px';
      labels[id].style.opacity = q[2] > 40 ? 0.35 : 1.0;
    }
  }
  cv.addEventListener('mousedown', e => { drag = [e.clientX, e.clientY]; });
  window.addEventListener('mouseup', () => { drag = null; });
  window.addEventListener('mousemove', e => {
    if (!drag) return;
    yaw += 0.01 * (e.clientX - drag[0]); pitch += 0.01 * (e.clientY - drag[1]);
    pitch = Math.max(-1.4, Math.min(1.4, pitch)); drag = [e.clientX, e.clientY]; draw();
  });
  cv.addEventListener('wheel', e => { e.preventDefault(); zoom *= e.deltaY > 0 ? 0.9 : 1.1; draw(); });
  document.querySelectorAll('button[data-yaw]').forEach(b => b.addEventListener('click', () => {
    yaw = parseFloat(b.dataset.yaw); pitch = 0.05; draw(); }));
  draw();
  const px = ctx.getImageData(0, 0, cv.width, cv.height).data;
  let inked = 0;
  for (let i = 0; i < px.length; i += 4) if (px[i] < 245 || px[i + 1] < 245 || px[i + 2] < 245) inked++;
  document.body.dataset.inked = String(inked);
  document.body.dataset.rendered = 'ok';
})();
"""

_CSS = """body{font-family:sans-serif;margin:1.5em;color:#222}h1{font-size:1.4em}table{border-collapse:collapse;
margin:0.5em 0 1.5em}td,th{border:1px solid #ccc;padding:2px 7px;font-size:0.85em}td.n{text-align:right}
#viewwrap{position:relative;display:inline-block;border:1px solid #999}#view{display:block;cursor:grab}
.lm{position:absolute;font-size:10px;color:#a00;white-space:nowrap;pointer-events:none}
img{max-width:100%}.svg{max-width:100%;overflow:auto;border:1px solid #ddd}"""


def scene(result, sections_every: int = 10, max_points: int = MAX_VIEW_POINTS) -> dict:
    """The 3D view's data: scan points (subsampled), curves, landmarks."""
    from .pictures import CURVE_COLOURS

    v = result.scan.vertices
    step = max(1, int(np.ceil(len(v) / max_points)))
    pts = v[::step]
    curves = []
    body = result.body
    if body is not None:
        for i in range(0, len(body.heights), sections_every):
            c = body.torso(i)
            if c is not None:
                curves.append({"name": f"section {body.heights[i]:.0f}", "colour": "#e8902a", "width": 0.6,
                               "points": np.round(c.points3d(np.linspace(0, 1, 90)), 1).tolist()})
    for name, c in result.curves.items():
        curves.append({"name": name, "colour": _hex(CURVE_COLOURS.get(name, "k")), "width": 2.0,
                       "points": np.round(c.points3d(np.linspace(0, 1, 200)), 1).tolist()})
    lo, hi = v.min(axis=0), v.max(axis=0)
    return {"points": np.round(pts, 1).tolist(), "curves": curves,
            "landmarks": {k: [round(float(x), 2) for x in l.position] for k, l in result.landmarks.items() if l.found},
            "centre": ((lo + hi) / 2).tolist(), "radius": float(np.max(hi - lo) / 2)}


def _hex(name: str) -> str:
    from matplotlib.colors import to_hex

    return to_hex(name)


def _img(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode()
    return f'<img alt="{html.escape(path.stem)}" src="data:image/png;base64,{data}">'


def _table(head: list[str], rows: list[list], numeric: set[int] = frozenset()) -> str:
    h = "".join(f"<th>{html.escape(x)}</th>" for x in head)
    body = "".join("<tr>" + "".join(f'<td{" class=n" if i in numeric else ""}>{html.escape(str(x))}</td>'
                                    for i, x in enumerate(r)) + "</tr>" for r in rows)
    return f"<table><tr>{h}</tr>{body}</table>"


def page(result, ms, block, pictures: list[Path], block_svg: str | None, warnings: list[str] = ()) -> str:
    """The report page (HTML text)."""
    from landmarks import CATALOGUE

    f = result.factors
    src = html.escape(Path(result.scan.source).name)
    info = _table(["item", "value"], [
        ["source", result.scan.source], ["units of the scan", result.scan.frame.units],
        ["stature (mm)", f"{result.scan.stature:.1f}"], ["BMI", f"{f.bmi:.1f} ({f.bmi_source})"],
        ["neck slope", "-" if f.neck_slope is None else f"{f.neck_slope:.3f}"],
        ["shoulder slope (deg)", "-" if f.shoulder_slope_deg is None else f"{f.shoulder_slope_deg:.1f}"],
        ["upper-body slope (deg)", "-" if f.upper_body_slope_deg is None else f"{f.upper_body_slope_deg:.1f}"],
        ["arm gap (mm)", "-" if f.arm_gap_mm is None else f"{f.arm_gap_mm:.1f}"],
        *[[f"group: {k}", "-" if v is None else v] for k, v in f.groups.items()], ["correction profile", result.profile]])
    meas = _table(["measurement", "value", "unit", "type", "ISO tol. (mm)", "Seamly2D", "FreeSewing", "note"],
                  [[k, "-" if m.value is None else f"{m.value:.1f}", CATALOGUE[k].unit, CATALOGUE[k].kind,
                    CATALOGUE[k].tolerance_mm or "-", CATALOGUE[k].seamly2d or "", CATALOGUE[k].freesewing or "",
                    m.missing_reason or "; ".join(m.warnings)] for k, m in ms.measurements.items()], {1})
    lms = _table(["landmark", "x", "y", "z", "method"],
                 [[k, *(f"{x:.1f}" for x in l.position), l.method] if l.found else [k, "-", "-", "-", l.missing_reason]
                  for k, l in result.landmarks.items()], {1, 2, 3})
    pics = "".join(f"<h3>{html.escape(p.stem)}</h3>{_img(p)}" for p in pictures)
    svg = f'<h2>Bodice block</h2><div class="svg">{block_svg}</div>' if block_svg else ""
    missing = [f"{k}: {l.missing_reason}" for k, l in result.landmarks.items() if not l.found]
    notes = "".join(f"<li>{html.escape(w)}</li>" for w in [*warnings, *missing])
    notes = f"<h2>Warnings</h2><ul>{notes}</ul>" if notes else ""
    buttons = "".join(f'<button data-yaw="{y}">{n}</button> ' for n, y in
                      (("front", 0.0), ("left side", 1.5708), ("back", 3.1416), ("right side", -1.5708)))
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>scanblock report: {src}</title>"
            f"<style>{_CSS}</style></head><body><h1>scanblock report: {src}</h1>{info}{notes}"
            f"<h2>3D view</h2><p>Drag to turn, wheel to zoom. {buttons}</p>"
            f"<div id='viewwrap'><canvas id='view' width='900' height='760'></canvas></div>"
            f"<script type='application/json' id='scene'>{json.dumps(scene(result))}</script>"
            f"<script>window.addEventListener('error', e => {{ document.body.dataset.error = e.message; }});"
            f"</script><script>{_JS}</script>"
            f"<h2>Measurements</h2>{meas}<h2>Landmarks (canonical frame, mm)</h2>{lms}"
            f"<h2>Pictures</h2>{pics}{svg}</body></html>\n")
