"""Interactive 3-D figures of the book, drawn with plotly from wristlib's figure data.

The static figures (Matplotlib, from :mod:`wristlib.figures`) are what nbval, the student
edition and a printed copy show. In the rendered book the same numbers — the dicts that
:func:`wristlib.figures.fitting.figure3_data` and :func:`wristlib.figures.joints.figure8_data`
return — are drawn again here, rotatable and zoomable, with hover values.

Offline: :func:`show` writes the figure's ``<div>``, its JSON and the call that draws it
once the page has loaded, but not plotly.js. The Sphinx extension in this module (``setup``,
listed under ``local_extensions`` in ``_config.yml``) copies the ``plotly.min.js`` that ships
inside the plotly wheel into the build's ``_static`` and adds it, deferred, to the pages that
hold a plotly figure, and only to them, as MathJax is served from the build: nothing is
requested from outside.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

_AXIS_COLOURS = ("#d62728", "#2ca02c", "#1f77b4")  # x red, y green, z blue, as in the PNGs
_FIT_AXIS_COLOURS = ("#d62728", "#2ca02c", "#9467bd")  # Figure 3's axes
_JS = "plotly.min.js"
_MARKER = "plotly-graph-div"  # the class of every div that plotly's to_html writes


def _go():
    import plotly.graph_objects as go

    return go


def _mesh(surface, colour, opacity, name):
    v, f = surface["vertices"], surface["faces"]
    return _go().Mesh3d(x=v[:, 0], y=v[:, 1], z=v[:, 2], i=f[:, 0], j=f[:, 1], k=f[:, 2],
                        color=colour, opacity=opacity, name=name, showlegend=True,
                        hoverinfo="skip", flatshading=False)


def _segment(a, b, colour, name, width=6, hover=None, legend=True, group=None):
    line = np.stack([a, b])
    return _go().Scatter3d(x=line[:, 0], y=line[:, 1], z=line[:, 2], mode="lines",
                           line={"color": colour, "width": width}, name=name,
                           showlegend=legend, legendgroup=group, hovertext=hover,
                           hoverinfo="text" if hover else "skip")


def _layout(fig, labels, unit, height=620):
    axes = {f"{axis}axis": {"title": {"text": f"{label} ({unit})"}}
            for axis, label in zip("xyz", labels, strict=True)}
    fig.update_layout(height=height, margin={"l": 0, "r": 0, "t": 30, "b": 0},
                      scene={"aspectmode": "data", **axes},
                      legend={"x": 0, "y": 1, "bgcolor": "rgba(255,255,255,0.7)"})
    return fig


def figure3(data: dict, title: str = "Figure 3, interactive: drag to turn, scroll to zoom"):
    """Figure 3 from :func:`~wristlib.figures.fitting.figure3_data`: a plotly Figure."""
    go = _go()
    unit = data["unit"]
    traces = [_mesh(data["ellipsoid"], "orange", 0.3, "fitted ellipsoid")]
    if data["sphere"] is not None:
        traces.append(_mesh(data["sphere"], "gray", 0.12, "least-squares sphere"))
    p = data["points"]
    traces.append(go.Scatter3d(
        x=p[:, 0], y=p[:, 1], z=p[:, 2], mode="markers", marker={"size": 2, "color": "#1f77b4"},
        name=f"hand trajectory ({len(p)} frames shown)",
        hovertemplate=(f"x' %{{x:.2f}} {unit}<br>y' %{{y:.2f}} {unit}<br>z' %{{z:.2f}} {unit}"
                       "<extra>hand</extra>")))
    centre = data["center"]
    for (name, tip, radius), colour in zip(data["axes"], _FIT_AXIS_COLOURS, strict=True):
        label = f"{name}: r = {radius:.3g} {unit}"
        traces.append(_segment(centre, tip, colour, label, hover=label))
    traces.append(go.Scatter3d(x=[centre[0]], y=[centre[1]], z=[centre[2]], mode="markers",
                               marker={"size": 4, "color": "black"}, name="ellipsoid centre",
                               hovertemplate="centre<extra></extra>"))
    fig = go.Figure(traces)
    fig.update_layout(title={"text": title, "font": {"size": 13}})
    return _layout(fig, ("x'", "y'", "z'"), unit)


def _grid_lines(x, y, z):
    """The meridians and parallels of a wireframe grid as one polyline broken by NaN."""
    lines = [np.column_stack([x[:, j], y[:, j], z[:, j]]) for j in range(x.shape[1])]
    lines += [np.column_stack([x[i], y[i], z[i]]) for i in range(x.shape[0])]
    gap = np.full((1, 3), np.nan)
    return np.vstack([np.vstack([line, gap]) for line in lines])


def figure8(data: dict, title: str | None = None):
    """Figure 8 from :func:`~wristlib.figures.joints.figure8_data`: a plotly Figure."""
    go = _go()
    grid = _grid_lines(*data["wireframe"])
    traces = [go.Scatter3d(x=grid[:, 0], y=grid[:, 1], z=grid[:, 2], mode="lines",
                           line={"color": "lightgray", "width": 1}, name="ellipsoid",
                           hoverinfo="skip")]
    path = data["path"]
    traces.append(go.Scatter3d(x=path[:, 0], y=path[:, 1], z=path[:, 2], mode="lines",
                               line={"color": "black", "width": 3}, name="circumduction",
                               hovertemplate="x %{x:.2f} cm<br>y %{y:.2f} cm<br>"
                                             "z %{z:.2f} cm<extra>path</extra>"))
    length = data["length"]
    for k, name in enumerate("xyz"):
        traces.append(_segment(np.zeros(3), 1.5 * length * np.eye(3)[k], _AXIS_COLOURS[k],
                               "joint frame (centre)", width=4, legend=k == 0, group="centre",
                               hover=f"joint frame, {name} axis"))
    for n, (G, q) in enumerate(zip(data["frames"], data["q"], strict=True)):
        theta, phi = np.degrees(q)
        for k, name in enumerate("xyz"):
            hover = (f"child frame {n + 1}, {name} axis<br>θ = {theta:.1f}°, φ = {phi:.1f}°"
                     f"<br>origin ({G[0, 3]:.2f}, {G[1, 3]:.2f}, {G[2, 3]:.2f}) cm")
            traces.append(_segment(G[:3, 3], G[:3, 3] + length * G[:3, k], _AXIS_COLOURS[k],
                                   f"child frames ({data['orientation']})", width=5,
                                   legend=n == 0 and k == 0, group="child", hover=hover))
    r = data["radii"]
    fig = go.Figure(traces)
    fig.update_layout(title={"text": title or (
        f"Figure 8, interactive: radii ({r[0]:.2f}, {r[1]:.2f}, {r[2]:.2f}) cm, child frames "
        f"\"{data['orientation']}\" (x red, y green, z blue)"), "font": {"size": 13}})
    return _layout(fig, ("x", "y", "z"), "cm")


def show(fig, name: str):
    """The figure as HTML for a notebook cell: its div, its JSON and a drawing call.

    plotly.js is not included (the build serves it, deferred). The figure is drawn once the
    page has loaded, so a page with 3-D figures opens, and MathJax typesets it, before the
    figures take the main thread. ``name`` gives the div a fixed id, so every build writes
    the same page.
    """
    from IPython.display import HTML

    div = f"wrist-{name}"
    spec = fig.to_json().replace("</", "<\\/")  # nothing in the JSON may close the script
    config = json.dumps({"displaylogo": False, "responsive": True})
    height = fig.layout.height or 600
    return HTML(
        f'<div id="{div}" class="{_MARKER}" style="height:{height}px; width:100%;"></div>\n'
        f'<script type="application/json" id="{div}-figure">{spec}</script>\n'
        f'<script>window.addEventListener("load", function () {{\n'
        f'  var figure = JSON.parse(document.getElementById("{div}-figure").textContent);\n'
        f'  Plotly.newPlot("{div}", figure.data, figure.layout, {config});\n'
        f'}});</script>')


# ---------------------------------------------------------------------------------------------
# the Sphinx extension: plotly.js from the wheel, served from the build


def _plotly_js() -> Path:
    import plotly

    return Path(plotly.__file__).parent / "package_data" / _JS


def _add_static(app, config) -> None:
    folder = Path(app.doctreedir) / "plotly_static"
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(_plotly_js(), folder / _JS)
    config.html_static_path.append(str(folder))


def _add_script(app, pagename, templatename, context, doctree) -> None:
    if _MARKER in context.get("body", ""):
        app.add_js_file(_JS, loading_method="defer")


def setup(app) -> dict:
    app.connect("config-inited", _add_static)
    app.connect("html-page-context", _add_script)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
