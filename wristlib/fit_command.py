"""``wristlib fit CAPTURE``: the ellipsoid and sphere fits of Section 3 for any capture.

Reads a CSV, TRC or C3D capture (``--units`` for a file without a known unit), takes the
markers by name or from a named marker set (``--markerset plugingait --side R``, see
:mod:`wristlib.markersets`, which mirrors a left side and warns when the forearm markers are not
rigid), expresses the hand marker in the forearm frame of eq. (1), skips the frames where a
marker dropped out (and says how many), fits the Li–Griffiths ellipsoid of eqs. (2)–(7),
refines it by orthogonal distances (and, when that fails, says why in numbers:
:func:`wristlib.identifiability.diagnose`), fits the least-squares sphere of Section 5, prints
the results (or JSON with ``--json``) and writes Figure 3 for the capture. :mod:`wristlib.cli`
calls :func:`add_arguments` and :func:`run`.
"""

from __future__ import annotations

import argparse
import json
import warnings
from pathlib import Path

import numpy as np

from ._checks import require
from .cli import add_units_argument, arg_type, print_warnings
from .errors import FitError

__all__ = ["add_arguments", "add_marker_arguments", "run", "fit_capture", "read_wrist",
           "marker_fields"]


def _names(text: str) -> tuple[str, str, str] | None:
    names = tuple(part.strip() for part in text.split(","))
    return names if len(names) == len(set(names)) == 3 and all(names) else None


# The options' argparse types: the value, or the message when the text is not one.
_forearm = arg_type(_names, "--forearm needs three different marker names separated by commas "
                            "(q1,q2,q3: a plane needs three points), got {!r}")
_k = arg_type(lambda text: text if text == "search" else float(text),
              "--k must be a number > 3 or 'search', got {!r}")
_level = arg_type(lambda text: float(text) if 0 < float(text) < 1 else None,
                  "--ci needs a level between 0 and 1 (e.g. 0.95), got {!r}")


def _intervals(result: dict, level: float) -> tuple[dict | None, str | None]:
    """``radii_ci`` and ``center_ci`` of the refined fit, or why there are none."""
    from .fit import ellipsoid_intervals

    if result["refined"] is None:
        return None, (f"no interval: the refinement failed ({result['refine_error']}), so the "
                      f"data do not determine the ellipsoid")
    try:
        ci = ellipsoid_intervals(result["points"], result["refined"], level=level)
    except FitError as err:
        return None, f"no interval: {err}"
    return {"radii_ci": ci.radii.tolist(), "center_ci": ci.center.tolist(),
            "ci_level": level, "ci_method": ci.method}, None


def add_marker_arguments(parser: argparse.ArgumentParser) -> None:
    """Add CAPTURE and the options that pick its markers (also those of ``wristlib compare``)."""
    parser.add_argument("capture", metavar="CAPTURE", help="capture file: .csv, .trc or .c3d")
    parser.add_argument("--forearm", type=_forearm, metavar="A,B,C",
                        help="the three forearm markers playing q1, q2, q3 of eq. (1) "
                             "(default q1,q2,q3)")
    parser.add_argument("--hand", metavar="P", help="the hand marker playing p (default p)")
    parser.add_argument("--markerset", choices=("plugingait", "isb"),
                        help="take the markers from a named marker set instead of --forearm "
                             "and --hand (needs --side)")
    parser.add_argument("--side", choices=("R", "L"),
                        help="the arm for --markerset; L is mirrored so that the axes mean the "
                             "same as on a right arm")
    add_units_argument(parser)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``wristlib fit`` to its sub-parser."""
    add_marker_arguments(parser)
    parser.add_argument("--k", type=_k, default=4.0, metavar="K",
                        help="k of the constraint kJ - I^2 = 1: 4 (default, the paper) or "
                             "'search' (Li-Griffiths' search for flatter ellipsoids)")
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.add_argument("--figure", metavar="PATH",
                        help="where to write Figure 3 (default: CAPTURE's stem + "
                             "_figure3.png in the current folder)")
    parser.add_argument("--no-figure", action="store_true", help="do not write Figure 3")
    parser.add_argument("--mesh", metavar="PATH",
                        help="also export the refined joint surface as .glb or .stl")
    parser.add_argument("--ci", type=_level, metavar="LEVEL",
                        help="confidence intervals of the refined radii and centre at LEVEL "
                             "(e.g. 0.95; linearised least squares, wristlib.fit."
                             "ellipsoid_intervals)")
    parser.add_argument("--osim", metavar="PATH",
                        help="also write an OpenSim 4 model (.osim) of the fitted wrist")
    parser.add_argument("--trc", metavar="PATH",
                        help="also write the capture as a TRC for OpenSim (mm, tab-separated)")


def read_wrist(path, forearm=None, hand=None, markerset=None, side=None, units=None):
    """Read a capture and its wrist markers (shared with ``wristlib compare``).

    Returns
    -------
    capture : Capture
    markers : WristMarkers
    points : (n, 3) array
        The hand marker in the forearm frame of eq. (1), m, mirrored for a left side, NaN
        where a frame is not valid.
    valid : (n,) bool array
    messages : list of str
        The warnings of the reader and of the forearm-rigidity check.
    """
    from .capture import read_capture
    from .markersets import explicit, hand_points, resolve

    if markerset is not None:
        require(forearm is None and hand is None, "give either a marker set (--markerset) or "
                "the markers (--forearm, --hand), not both")
        require(side is not None, f"--markerset {markerset} needs --side R or --side L")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        capture = read_capture(path, units=units)
        markers = (resolve(capture, markerset, side) if markerset is not None
                   else explicit(capture, forearm or ("q1", "q2", "q3"), hand or "p", side or ""))
        require(markers.hand not in markers.forearm, f"the hand marker {markers.hand!r} is one "
                f"of the forearm markers; it does not move relative to the forearm", FitError)
        points, valid = hand_points(capture, markers)
    messages = [str(w.message) for w in caught]
    require(np.any(valid), "no frame has the four markers and a defined forearm frame"
            + (": " + "; ".join(messages) if messages else ""), FitError)
    return capture, markers, points, valid, messages


def marker_fields(markers) -> dict:
    """The markers used, as ``wristlib fit --json`` and ``wristlib compare --json`` give them."""
    return {"forearm": list(markers.forearm), "hand": markers.hand,
            "markerset": markers.markerset, "side": markers.side, "mirrored": markers.mirrored}


def fit_capture(path, forearm=None, hand=None, k=4.0, *, markerset=None, side=None,
                units=None) -> dict:
    """Read a capture and fit it: the computation behind ``wristlib fit``.

    The markers are ``forearm`` (q1, q2, q3) and ``hand`` (p), by default ``q1, q2, q3`` and
    ``p``, or those of a named ``markerset`` for ``side`` ``"R"`` or ``"L"``
    (:mod:`wristlib.markersets`); ``side="L"`` mirrors the hand's ``y'``. ``units`` is passed
    to the reader.

    Returns
    -------
    dict
        ``markers`` (:class:`~wristlib.markersets.WristMarkers`, the full names used);
        ``points`` (n, 3) hand marker in the forearm frame (m) with NaN rows where a frame is
        not valid; ``valid`` mask; ``dropouts`` per marker; ``warnings`` (messages of the
        reader and of the forearm-rigidity check, made before any fit); ``algebraic`` and
        ``refined`` :class:`~wristlib.fit.Ellipsoid` (``refined`` None with ``refine_error``
        and ``diagnosis``, an :class:`~wristlib.identifiability.Identifiability`, when the
        refinement fails); ``sphere``.
    """
    from .fit import fit_ellipsoid, fit_sphere, refine_ellipsoid
    from .identifiability import diagnose

    capture, markers, points, valid, messages = read_wrist(path, forearm, hand, markerset,
                                                           side, units)
    names = [*markers.forearm, markers.hand]
    dropouts = {name: int(np.count_nonzero(capture.missing(name))) for name in names}
    messages += _plausibility(capture, names, points[valid])
    algebraic = fit_ellipsoid(points, k=k, nan_policy="omit")
    result = {"capture": capture, "markers": markers, "points": points, "valid": valid,
              "dropouts": dropouts, "warnings": messages, "algebraic": algebraic,
              "refined": None, "refine_error": None, "diagnosis": None}
    try:
        result["refined"] = refine_ellipsoid(initial=algebraic)
    except FitError as err:
        result["refine_error"], result["diagnosis"] = str(err), diagnose(points)
    result["sphere"] = fit_sphere(points, nan_policy="omit")
    return result


# What a wrist capture looks like, in metres: forearm markers a few centimetres apart, a hand
# marker that moves over centimetres relative to them. Far outside, the file's units or the
# choice of markers is wrong, and the fit answers a question nobody asked.
_MARKER_SPACING_M = (0.005, 0.5)
_HAND_EXTENT_M = 0.005


def _plausibility(capture, names, hand_points) -> list[str]:
    """Warnings for a capture whose numbers do not look like a wrist (units, marker choice)."""
    notes = []
    q1, q2, q3 = (capture.marker(name) for name in names[:3])
    spacing = np.nanmedian(np.linalg.norm(np.stack([q2 - q1, q3 - q1, q3 - q2]), axis=-1))
    lo, hi = _MARKER_SPACING_M
    if not lo <= spacing <= hi:
        notes.append(f"the forearm markers are {spacing:.3g} m apart (median); a forearm "
                     f"cluster spans centimetres: are the file's units ({capture.source_units}) "
                     f"right?")
    extent = float(np.max(np.ptp(hand_points, axis=0)))
    if extent < _HAND_EXTENT_M:
        notes.append(f"the hand marker moves only {1000 * extent:.3g} mm relative to the "
                     f"forearm: is {names[3]!r} on the hand? An ellipsoid fitted to it "
                     f"describes noise")
    return notes


def _cm(values) -> str:
    """Lengths (m) or intervals of them as centimetres, comma-separated."""
    return ", ".join(f"[{v[0] * 100:.3f}, {v[1] * 100:.3f}]" if np.ndim(v) else f"{v * 100:.3f}"
                     for v in values)


def _describe(name: str, shape: dict) -> list[str]:
    """A fit of the report (lengths in metres) in centimetres and millimetres."""
    size = (f"  radii  (cm): {_cm(shape['radii'])}" if "radii" in shape
            else f"  radius (cm): {shape['radius'] * 100:.3f}")
    return [f"{name} ({shape['method']}):", f"  centre (cm): {_cm(shape['center'])}", size,
            f"  residual: RMS {shape['rms'] * 1000:.3f} mm, max {shape['max_abs'] * 1000:.3f} mm "
            f"over {shape['n_points']} frames"]


def _diagnosis_dict(report) -> dict | None:
    """The identifiability report as JSON (lengths in metres, angles in degrees)."""
    if report is None:
        return None
    return {"coverage": report.coverage, "spans_deg": report.spans_deg.tolist(),
            "condition": report.condition, "singular_values": report.singular_values.tolist(),
            "curvature_z": report.curvature_z.tolist(), "unidentified": report.unidentified,
            "sphere_radius": report.sphere.radius, "noise": report.noise_m}


def run(args) -> int:
    """Run ``wristlib fit`` with parsed ``args``; returns the exit status."""
    from .mesh import export_surface

    result = fit_capture(args.capture, forearm=args.forearm, hand=args.hand, k=args.k,
                         markerset=args.markerset, side=args.side, units=args.units)
    print_warnings(result["warnings"])
    best = result["refined"] if result["refined"] is not None else result["algebraic"]
    written = {"figure": _write_figure(args, result, best),
               "mesh": export_surface(best, args.mesh) if args.mesh else None}
    written["osim"], written["trc"] = _write_opensim(args, result, best)
    report = _report(args, result, best, written)
    print(json.dumps(report, indent=2) if args.json else "\n".join(_lines(report, result)))
    return 0


def _write_figure(args, result, best) -> Path | None:
    """Figure 3 of the fit, where ``--figure`` says (None with ``--no-figure``)."""
    from .figures.fitting import figure3

    if args.no_figure:
        return None
    path = Path(args.figure) if args.figure else Path(f"{Path(args.capture).stem}_figure3.png")
    require(path.parent.is_dir(), f"cannot write the figure: the folder {path.parent} does "
                                  f"not exist")
    figure3(result["points"], best, result["sphere"],
            title=f"Figure 3 for {Path(args.capture).name}").savefig(path, dpi=150)
    return path


def _report(args, result, best, written) -> dict:
    """What ``wristlib fit --json`` prints (lengths in metres); the text summary reads it."""
    refined, sphere = result["refined"], result["sphere"]
    n_frames, n_used = len(result["valid"]), int(np.count_nonzero(result["valid"]))
    intervals, ci_error = _intervals(result, args.ci) if args.ci else (None, None)
    return {
        "capture": str(args.capture), **marker_fields(result["markers"]),
        "frames": n_frames, "frames_used": n_used, "frames_skipped": n_frames - n_used,
        "dropouts": result["dropouts"], "warnings": result["warnings"],
        "algebraic": result["algebraic"].as_dict(),
        "refined": None if refined is None else refined.as_dict() | (intervals or {}),
        "refine_error": result["refine_error"],
        "diagnosis": _diagnosis_dict(result["diagnosis"]),
        **({"ci_error": ci_error} if args.ci else {}),
        "sphere": sphere.as_dict(),
        "sphere_center_offset_m": float(np.linalg.norm(sphere.center - best.center)),
        **{key: str(path) if path else None for key, path in written.items()},
    }


def _lines(report: dict, result: dict) -> list[str]:
    """The lines ``wristlib fit`` prints: markers, frames, the fits, the files written."""
    refined = report["refined"]
    lines = [f"capture: {report['capture']}", f"markers: {result['markers'].describe()}",
             f"frames: {report['frames']}, used {report['frames_used']}, skipped "
             f"{report['frames_skipped']} (a marker missing or the forearm frame undefined)"]
    missing = [f"{name} {count}" for name, count in report["dropouts"].items() if count]
    if missing:
        lines.append("drop-outs: " + ", ".join(missing))
    lines += _describe("ellipsoid, algebraic", report["algebraic"])
    if refined is not None:
        lines += _describe("ellipsoid, refined", refined)
    else:
        lines += [f"ellipsoid, refined: failed ({report['refine_error']})",
                  "why the data do not determine a refined ellipsoid:",
                  *("  " + line for line in result["diagnosis"].summary().splitlines())]
    if refined is not None and "radii_ci" in refined:
        lines.append(f"  {100 * refined['ci_level']:g} % intervals (cm): radii "
                     f"{_cm(refined['radii_ci'])}; centre {_cm(refined['center_ci'])}")
    elif report.get("ci_error"):
        lines.append(f"  {report['ci_error']}")
    lines += _describe("sphere", report["sphere"])
    lines.append(f"sphere centre is {report['sphere_center_offset_m'] * 100:.3f} cm from the "
                 f"{'refined' if refined is not None else 'algebraic'} ellipsoid's centre")
    return lines + _written(report)


def _written(report: dict) -> list[str]:
    """One line per file written."""
    where = " in the left arm's own forearm frame, unmirrored" if report["mirrored"] else ""
    says = {"figure": ("Figure 3", ""), "mesh": ("the joint surface", ""),
            "osim": ("the OpenSim model", f"{where} (masses and inertias are placeholders)"),
            "trc": ("the capture as TRC", "")}
    return [f"wrote {what} to {report[key]}{note}" for key, (what, note) in says.items()
            if report[key]]


# A left arm is fitted mirrored, y' -> -y' (wristlib.markersets).
_MIRROR = np.array([1.0, -1.0, 1.0])


def _unmirrored(ellipsoid):
    """A left arm's fit, reflected back into the arm's own forearm frame of eq. (1).

    OpenSim's bodies are right-handed frames, so the model lives in the unmirrored frame. The
    reflection maps the fitted surface onto itself there (the fits are equivariant under it);
    an axis changes sign so that the axes stay a rotation, which leaves the ellipsoid the same.
    """
    axes = _MIRROR[:, None] * ellipsoid.axes
    axes[:, 2] = -axes[:, 2]
    return ellipsoid.replace(center=ellipsoid.center * _MIRROR, axes=axes)


def _write_opensim(args, result, best):
    """``--osim`` and ``--trc``: the OpenSim model of the fit and the capture beside it."""
    from .osim import wrist_model, write_osim, write_trc

    markers, points = result["markers"], result["points"]
    osim_path = trc_path = None
    if args.osim:
        if markers.mirrored:
            best, points = _unmirrored(best), points * _MIRROR
        model = wrist_model(best, result["capture"], points, markers.forearm, markers.hand)
        osim_path = write_osim(args.osim, model)
    if args.trc:
        # The markers the model carries, not the whole capture: a capture's other markers
        # (a stick, a puck) may have names that OpenSim refuses.
        trc_path = write_trc(args.trc, result["capture"].select([*markers.forearm, markers.hand]))
    return osim_path, trc_path
