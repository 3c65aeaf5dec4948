"""The ``wristlib`` command: ``simulate``, ``info``, ``compare`` and ``fit``.

``wristlib simulate [options] OUT.csv``
    Simulate the wrist capture of :func:`wristlib.synth.simulate_capture` (``--mechanism
    ellipsoid``, the default, or ``two-axis``) and write it (CSV, TRC
    or C3D by extension) with its ground truth as JSON beside it (``OUT_truth.json``, or
    ``--truth PATH``, which must not be ``OUT`` itself). Both paths are checked before anything
    is written. Options take the units in their names (mm, degrees, seconds, hertz); the
    library is SI.
``wristlib info FILE [--units UNIT]``
    Print the markers, rate, units, frames and drop-outs of any supported capture file, and the
    named marker sets (:mod:`wristlib.markersets`) whose markers it has. ``--units`` gives the
    length unit of a file that has none (or one wristlib does not know).
``wristlib compare CAPTURE [--folds segments|K] [--json]``
    Score the sphere, ellipsoid and two-axis wrist on held-out frames
    (:mod:`wristlib.compare_command`).
``wristlib coverage OUT.json [--captures N] [--no-bias-correction]``
    The coverage study of the refined ellipsoid's intervals (:mod:`wristlib.coverage`).
``wristlib design OUT.json [--captures N] [--seed S]``
    The design chart: the radii's interval widths against the protocol (:mod:`wristlib.design`).
``wristlib fit ...``
    Fit the wrist ellipsoid to a capture; provided by :mod:`wristlib.fit_command`, imported only
    when this subcommand is used.

Warnings are printed as ``wristlib: warning: ...`` on stderr, before the error when there is
one (a warning often explains the error that follows). Exit status: 0 on success, 1 when the
input is wrong (the message says why), 2 for a wrong command line.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings
from pathlib import Path

import numpy as np

from ._checks import require
from .errors import WristlibError

__all__ = ["main", "build_parser", "truth_path_for"]


def truth_path_for(out: Path) -> Path:
    """Where ``simulate`` writes the truth of ``out``: ``<stem>_truth.json`` beside it."""
    out = Path(out)
    return out.with_name(f"{out.stem}_truth.json")


def _folder_exists(path, what: str = "") -> None:
    """Refuse an output path whose folder is missing (``what``: which option names it)."""
    folder = Path(path).parent
    require(folder.is_dir(), f"the folder {folder}{what} does not exist; create it first")


def arg_type(parse, message: str):
    """An argparse ``type``: ``parse(text)``, or an error ``message.format(text)`` when that
    raises a ValueError or gives None (e.g. ``"--k must be ..., got {!r}"``)."""

    def convert(text: str):
        try:
            value = parse(text)
        except ValueError:
            value = None
        if value is None:
            raise argparse.ArgumentTypeError(message.format(text))
        return value

    return convert


def add_units_argument(parser) -> None:
    """``--units``, for a capture file whose length unit is missing or unknown."""
    parser.add_argument("--units", metavar="UNIT", help="length unit of the file's coordinates "
                        "(m, cm, mm, um), for a file without a known unit")


def _add_options(parser, rows) -> None:
    """``--name`` options from ``(name, default, help)`` rows: of the default's type (float for
    None), a flag for a default of False."""
    for name, default, text in rows:
        flag = "--" + name.replace("_", "-")
        if default is False:
            parser.add_argument(flag, action="store_true", help=text)
        else:
            kind = float if default is None else type(default)
            parser.add_argument(flag, type=kind, default=default, help=text)


# simulate's options: (name, default, help); the unit is in the name, converted to SI.
_SIMULATE_OPTIONS = (
    ("seed", 2009, "random seed (default 2009)"),
    ("duration_s", 60.0, "seconds (default 60)"),
    ("rate_hz", 60.0, "frames/s (default 60)"),
    ("noise_mm", 0.2, "measurement noise, s.d. per coordinate, mm (default 0.2)"),
    ("soft_tissue_mm", 0.0, "largest soft-tissue slide of a marker, mm (default 0)"),
    ("dropout_fraction", 0.0, "share of each marker's frames missing, 0..1 (default 0)"),
    ("depression_depth_mm", 0.0, "depth of the central hollow of the surface, mm (default 0)"),
    ("depression_width_deg", 20.0, "angular width of the hollow, degrees (default 20)"),
    ("forearm_motion", 1.0, "scale of the forearm's sway in the laboratory (default 1; 0 = "
                            "still)"),
    ("offset_mm", None, "two-axis only: common perpendicular of the axes, mm (default 6)"),
    ("skew_deg", None, "two-axis only: how far the axes are from perpendicular, degrees "
                       "(default 5)"),
)


def _add_simulate(sim) -> None:
    sim.add_argument("out", metavar="OUT", help="output capture: .csv, .trc or .c3d")
    sim.add_argument("--truth", metavar="PATH", help="where to write the truth JSON "
                     "(default: OUT's stem + _truth.json)")
    _add_options(sim, _SIMULATE_OPTIONS)
    sim.add_argument("--mechanism", choices=("ellipsoid", "two-axis", "two_axis"),
                     default="ellipsoid", help="the hand model: the paper's ellipsoid (default) "
                     "or two offset revolute axes")


def _simulate(args) -> int:
    from .capture import write_capture
    from .formats import format_for
    from .synth import save_truth, simulate_capture

    # Every check on the two output paths and the options comes before anything is simulated
    # or written, so that a wrong --truth never leaves a capture without its truth (or
    # overwrites it).
    out = Path(args.out)
    format_for(out)  # an unknown extension is refused here, naming the formats
    truth_path = Path(args.truth) if args.truth else truth_path_for(out)
    require(truth_path.resolve() != out.resolve(), f"--truth {truth_path} is the output capture "
            "itself; the truth would overwrite the capture: give the truth a different file name")
    for path, what in ((out, ""), (truth_path, " of --truth")):
        _folder_exists(path, what)
        require(not path.is_dir(), f"{path} is a folder; give a file name")
    if args.mechanism == "ellipsoid":
        require(args.offset_mm is None and args.skew_deg is None, "--offset-mm and --skew-deg "
                "describe the two-axis wrist; add --mechanism two-axis")
    else:
        require(not args.depression_depth_mm, "--depression-depth-mm belongs to the ellipsoid; "
                "the two-axis wrist has no hollow")
    options = {name: getattr(args, name) for name, *_ in _SIMULATE_OPTIONS}
    for name in [name for name in options if name.endswith(("_mm", "_deg"))]:
        value = options.pop(name)
        if value is not None:
            si = value * 1e-3 if name.endswith("_mm") else float(np.deg2rad(value))
            options[name.replace("_mm", "_m").replace("_deg", "_rad")] = si
    capture, truth = simulate_capture(**options, mechanism=args.mechanism)
    write_capture(out, capture)
    save_truth(truth_path, truth)
    print(f"wrote {out} ({capture.n_frames} frames at {capture.rate_hz:g} Hz, markers "
          f"{', '.join(capture.names)}) and its truth {truth_path}")
    return 0


def _add_info(info) -> None:
    info.add_argument("file", metavar="FILE")
    add_units_argument(info)


def _info(args) -> int:
    from .capture import read_capture
    from .markersets import matching_sets

    capture = read_capture(args.file, units=args.units)
    print(f"file: {args.file}")
    if capture.description:
        print(f"description: {capture.description}")
    print(capture.summary())
    sets = matching_sets(capture)
    print("marker sets: " + ("" if sets else "none of the known ones (plugingait, isb); name the "
                             "markers with wristlib fit --forearm A,B,C --hand P"))
    for description in sets:
        print(f"  {description}")
    return 0


def _add_coverage(cov) -> None:
    cov.add_argument("out", metavar="OUT.json")
    _add_options(cov, (("captures", 100, "captures (default 100)"),
                       ("first_seed", 10_000, "first seed (10000)"),
                       ("level", 0.95, "interval level (0.95)"),
                       ("no_bias_correction", False,
                        "the intervals about the uncorrected refined fit")))


def _coverage(args) -> int:
    from .coverage import coverage_study, write_study

    _folder_exists(args.out)
    study = coverage_study(args.captures, args.first_seed, args.level,
                           correct_bias=not args.no_bias_correction)
    write_study(args.out, study)
    for key, values in study["coverage"].items():
        print(f"{key}: " + ", ".join(f"{r:.3f} ± {e:.3f}" for r, e in
                                     zip(values["rate"], values["standard_error"], strict=True)))
    print(f"wrote {args.out} ({study['n_captures']} captures, {study['n_failed']} failed)")
    return 0


# design's options: (name, default, help); the chart's command names those not at the default.
_DESIGN_OPTIONS = (("captures", 1, "captures per protocol (1)"),
                   ("seed", 2009, "first seed (2009)"))


def _add_design(design) -> None:
    design.add_argument("out", metavar="OUT.json")
    _add_options(design, _DESIGN_OPTIONS)


def _design(args) -> int:
    from .design import design_chart, write_chart

    _folder_exists(args.out)
    chart = design_chart(captures=args.captures, seed=args.seed)
    options = "".join(f" --{name} {getattr(args, name)}" for name, default, _ in _DESIGN_OPTIONS
                      if getattr(args, name) != default)
    chart["command"] = f"wristlib design {args.out}{options}"
    write_chart(args.out, chart)
    failed = sum(row["captures"] == 0 for row in chart["rows"])
    print(f"wrote {args.out} ({len(chart['rows'])} protocols, {failed} not fitted)")
    return 0


def _command_module(name: str):
    """``add_arguments`` and ``run`` of :mod:`wristlib.<name>_command`.

    If the module cannot be imported, the command takes any arguments and is refused with the
    reason (exit status 1) while the others still work.
    """
    try:
        module = importlib.import_module(f".{name}_command", __package__)
    except ImportError as err:
        reason = (f"the '{name}' command is not available in this installation "
                  f"(wristlib.{name}_command could not be imported: {err})")

        def refuse(args):
            raise WristlibError(reason)
        return (lambda sub: sub.add_argument("rest", nargs=argparse.REMAINDER)), refuse
    return module.add_arguments, module.run


def build_parser() -> argparse.ArgumentParser:
    """The argument parser: every subcommand with its options and its ``handler``."""
    parser = argparse.ArgumentParser(
        prog="wristlib", description="The ellipsoid wrist joint from motion capture.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    table = (
        ("simulate", "simulate a wrist capture with its ground truth",
         "Simulate a wrist capture like the paper's (Section 3.1) and write it with its ground "
         "truth (JSON, beside it unless --truth is given).", _add_simulate, _simulate),
        ("info", "describe a capture file", "Print markers, rate, units, frames and drop-outs "
         "of a CSV, TRC or C3D capture.", _add_info, _info),
        ("fit", "fit the wrist ellipsoid to a capture",
         "Fit the wrist ellipsoid of eqs. (2)-(7) to a capture.", *_command_module("fit")),
        ("coverage", "how often the fit's intervals hold the truth",
         "The coverage study of wristlib.fit.ellipsoid_intervals over simulated captures with "
         "known truth (slow: several seconds a capture).", _add_coverage, _coverage),
        ("design", "interval widths of the radii against the protocol",
         "The design chart of wristlib.design: the half-width of each radius's 95 % interval "
         "over a grid of flexion and deviation spans, with and without circumduction, and "
         "marker noise (slow: minutes).", _add_design, _design),
        ("compare", "score the joint models on held-out frames", "Blocked cross-validation of "
         "the sphere, ellipsoid and two-axis wrist.", *_command_module("compare")),
    )
    for name, short, description, add_arguments, handler in table:
        sub = commands.add_parser(name, help=short, description=description)
        add_arguments(sub)
        sub.set_defaults(handler=handler)
    return parser


def main(argv=None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)  # None: sys.argv[1:]
    except SystemExit as exit_:
        return int(exit_.code or 0)
    # Warnings are recorded, not left to Python's default display, so that they can be shown
    # before an error: a warning (degenerate frames, a file cut short) often explains the
    # error that follows it. A command that records warnings itself, for its JSON (fit,
    # compare), prints them with print_warnings.
    with warnings.catch_warnings(record=True) as caught:
        # wristlib's own warnings are all UserWarnings; other categories (a library's
        # DeprecationWarning) keep the filters they had, so no new noise is shown.
        warnings.simplefilter("always", UserWarning)
        try:
            status = int(args.handler(args) or 0)
        except (ValueError, OSError, MemoryError) as err:
            # Every bad input in wristlib is a ValueError subclass with a message for people;
            # an OSError is a file that cannot be read or written.
            if isinstance(err, MemoryError):
                err = (f"not enough memory for this request ({err}); ask for less (fewer "
                       "frames, a shorter capture)")
            print_warnings(_texts(caught))
            print(f"wristlib: error: {err}", file=sys.stderr)
            return 1
    print_warnings(_texts(caught))
    return status


def print_warnings(texts) -> None:
    """Each warning text once, in order, as ``wristlib: warning: ...`` on stderr."""
    for text in dict.fromkeys(texts):
        print(f"wristlib: warning: {text}", file=sys.stderr)


def _texts(caught) -> list[str]:
    """The recorded warnings' messages, a category other than UserWarning named."""
    return [str(w.message) if issubclass(w.category, UserWarning)
            else f"{w.category.__name__}: {w.message}" for w in caught]


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
