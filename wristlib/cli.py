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
``wristlib fit ...``
    Fit the wrist ellipsoid to a capture; provided by :mod:`wristlib.fit_command`, imported only
    when this subcommand is used.

Warnings are printed as ``wristlib: warning: ...`` on stderr, before the error when there is
one (a warning often explains the error that follows). Exit status: 0 on success, 1 when the
input is wrong (the message says why), 2 for a wrong command line.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np

__all__ = ["main", "build_parser", "truth_path_for"]


def truth_path_for(out: Path) -> Path:
    """Where ``simulate`` writes the truth of ``out``: ``<stem>_truth.json`` beside it."""
    out = Path(out)
    return out.with_name(f"{out.stem}_truth.json")


def _simulate(args) -> int:
    from .capture import write_capture
    from .formats import writer_for
    from .synth import save_truth, simulate_capture

    # Every check on the two output paths comes before anything is simulated or written, so
    # that a wrong --truth never leaves a capture without its truth (or overwrites it).
    out = Path(args.out)
    writer_for(out)  # an unknown extension is refused here, naming the formats
    if not out.parent.is_dir():
        raise ValueError(f"the folder {out.parent} does not exist; create it first")
    truth_path = Path(args.truth) if args.truth else truth_path_for(out)
    if truth_path.resolve() == out.resolve():
        raise ValueError(f"--truth {truth_path} is the output capture itself; the truth would "
                         "overwrite the capture: give the truth a different file name")
    if not truth_path.parent.is_dir():
        raise ValueError(f"the folder {truth_path.parent} of --truth does not exist; create it "
                         "first")
    for path in (out, truth_path):
        if path.is_dir():
            raise ValueError(f"{path} is a folder; give a file name")
    capture, truth = simulate_capture(
        duration_s=args.duration_s,
        rate_hz=args.rate_hz,
        noise_m=args.noise_mm * 1e-3,
        soft_tissue_m=args.soft_tissue_mm * 1e-3,
        dropout_fraction=args.dropout_fraction,
        depression_depth_m=args.depression_depth_mm * 1e-3,
        depression_width_rad=np.deg2rad(args.depression_width_deg),
        forearm_motion=args.forearm_motion,
        seed=args.seed,
        **_mechanism_options(args),
    )
    write_capture(out, capture)
    save_truth(truth_path, truth)
    print(f"wrote {out} ({capture.n_frames} frames at {capture.rate_hz:g} Hz, markers "
          f"{', '.join(capture.names)}) and its truth {truth_path}")
    return 0


def _mechanism_options(args) -> dict:
    """``simulate_capture``'s mechanism keywords: the two-axis ones only for that mechanism."""
    mechanism = args.mechanism.replace("-", "_")
    if mechanism == "ellipsoid":
        if args.offset_mm is not None or args.skew_deg is not None:
            raise ValueError("--offset-mm and --skew-deg describe the two-axis wrist; add "
                             "--mechanism two-axis")
        return {}
    if args.depression_depth_mm:
        raise ValueError("--depression-depth-mm belongs to the ellipsoid; the two-axis wrist "
                         "has no hollow")
    options = {"mechanism": mechanism}
    if args.offset_mm is not None:
        options["offset_m"] = args.offset_mm * 1e-3
    if args.skew_deg is not None:
        options["skew_rad"] = float(np.deg2rad(args.skew_deg))
    return options


def _coverage(args) -> int:
    from .coverage import coverage_study, write_study

    if not Path(args.out).parent.is_dir():
        raise ValueError(f"the folder {Path(args.out).parent} does not exist; create it first")
    study = coverage_study(args.captures, args.first_seed, args.level,
                           correct_bias=not args.no_bias_correction)
    write_study(args.out, study)
    for key, values in study["coverage"].items():
        print(f"{key}: " + ", ".join(f"{r:.3f} ± {e:.3f}" for r, e in
                                     zip(values["rate"], values["standard_error"], strict=True)))
    print(f"wrote {args.out} ({study['n_captures']} captures, {study['n_failed']} failed)")
    return 0


def _design(args) -> int:
    from .design import design_chart, write_chart

    if not Path(args.out).parent.is_dir():
        raise ValueError(f"the folder {Path(args.out).parent} does not exist; create it first")
    chart = design_chart(captures=args.captures, seed=args.seed)
    options = "".join(f" --{name} {value}" for name, value, default in
                      (("captures", args.captures, 1), ("seed", args.seed, 2009))
                      if value != default)
    chart["command"] = f"wristlib design {args.out}{options}"
    write_chart(args.out, chart)
    failed = sum(row["captures"] == 0 for row in chart["rows"])
    print(f"wrote {args.out} ({len(chart['rows'])} protocols, {failed} not fitted)")
    return 0


def _info(args) -> int:
    from .capture import read_capture
    from .markersets import matching_sets

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        capture = read_capture(args.file, **({"units": args.units} if args.units else {}))
    for warning in caught:
        print(f"wristlib: warning: {warning.message}", file=sys.stderr)
    print(f"file: {args.file}")
    if capture.description:
        print(f"description: {capture.description}")
    print(capture.summary())
    sets = matching_sets(capture)
    print("marker sets: " + ("none of the known ones (plugingait, isb); name the markers with "
                             "wristlib fit --forearm A,B,C --hand P" if not sets else ""))
    for description in sets:
        print(f"  {description}")
    return 0


def _fit_missing(args) -> int:
    print("wristlib: error: the 'fit' command is not available in this installation "
          f"(wristlib.fit_command could not be imported: {args.fit_import_error})",
          file=sys.stderr)
    return 1


def build_parser(with_fit: bool = False) -> argparse.ArgumentParser:
    """The argument parser; ``with_fit`` imports :mod:`wristlib.fit_command` for its options."""
    parser = argparse.ArgumentParser(
        prog="wristlib", description="The ellipsoid wrist joint from motion capture.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    sim = commands.add_parser(
        "simulate", help="simulate a wrist capture with its ground truth",
        description="Simulate a wrist capture like the paper's (Section 3.1) and write it with "
                    "its ground truth (JSON, beside it unless --truth is given).")
    sim.add_argument("out", metavar="OUT", help="output capture: .csv, .trc or .c3d")
    sim.add_argument("--truth", metavar="PATH", help="where to write the truth JSON "
                     "(default: OUT's stem + _truth.json)")
    sim.add_argument("--seed", type=int, default=2009, help="random seed (default 2009)")
    sim.add_argument("--duration-s", type=float, default=60.0, help="seconds (default 60)")
    sim.add_argument("--rate-hz", type=float, default=60.0, help="frames/s (default 60)")
    sim.add_argument("--noise-mm", type=float, default=0.2,
                     help="measurement noise, s.d. per coordinate, mm (default 0.2)")
    sim.add_argument("--soft-tissue-mm", type=float, default=0.0,
                     help="largest soft-tissue slide of a marker, mm (default 0)")
    sim.add_argument("--dropout-fraction", type=float, default=0.0,
                     help="share of each marker's frames missing, 0..1 (default 0)")
    sim.add_argument("--depression-depth-mm", type=float, default=0.0,
                     help="depth of the central hollow of the surface, mm (default 0)")
    sim.add_argument("--depression-width-deg", type=float, default=20.0,
                     help="angular width of the hollow, degrees (default 20)")
    sim.add_argument("--forearm-motion", type=float, default=1.0,
                     help="scale of the forearm's sway in the laboratory (default 1; 0 = still)")
    sim.add_argument("--mechanism", choices=("ellipsoid", "two-axis", "two_axis"),
                     default="ellipsoid", help="the hand model: the paper's ellipsoid (default) "
                     "or two offset revolute axes")
    sim.add_argument("--offset-mm", type=float, default=None,
                     help="two-axis only: common perpendicular of the axes, mm (default 6)")
    sim.add_argument("--skew-deg", type=float, default=None,
                     help="two-axis only: how far the axes are from perpendicular, degrees "
                          "(default 5)")
    sim.set_defaults(handler=_simulate)

    info = commands.add_parser("info", help="describe a capture file",
                               description="Print markers, rate, units, frames and drop-outs "
                                           "of a CSV, TRC or C3D capture.")
    info.add_argument("file", metavar="FILE")
    info.add_argument("--units", default=None, metavar="UNIT",
                      help="length unit of the file's coordinates (m, cm, mm, um), for a file "
                           "without a known unit")
    info.set_defaults(handler=_info)

    fit = commands.add_parser("fit", help="fit the wrist ellipsoid to a capture",
                              description="Fit the wrist ellipsoid of eqs. (2)-(7) to a capture.")
    if with_fit:
        try:
            from . import fit_command
        except ImportError as err:
            fit.add_argument("rest", nargs=argparse.REMAINDER)
            fit.set_defaults(handler=_fit_missing, fit_import_error=str(err))
        else:
            fit_command.add_arguments(fit)
            fit.set_defaults(handler=fit_command.run)
    else:
        fit.add_argument("rest", nargs=argparse.REMAINDER)
        fit.set_defaults(handler=_fit_missing, fit_import_error="not requested")
    cov = commands.add_parser(
        "coverage", help="how often the fit's intervals hold the truth",
        description="The coverage study of wristlib.fit.ellipsoid_intervals over simulated "
                    "captures with known truth (slow: several seconds a capture).")
    cov.add_argument("out", metavar="OUT.json")
    cov.add_argument("--captures", type=int, default=100, help="captures (default 100)")
    cov.add_argument("--first-seed", type=int, default=10_000, help="first seed (10000)")
    cov.add_argument("--level", type=float, default=0.95, help="interval level (0.95)")
    cov.add_argument("--no-bias-correction", action="store_true",
                     help="the intervals about the uncorrected refined fit")
    cov.set_defaults(handler=_coverage)
    design = commands.add_parser(
        "design", help="interval widths of the radii against the protocol",
        description="The design chart of wristlib.design: the half-width of each radius's "
                    "95 %% interval over a grid of flexion and deviation spans, with and "
                    "without circumduction, and marker noise (slow: minutes).")
    design.add_argument("out", metavar="OUT.json")
    design.add_argument("--captures", type=int, default=1, help="captures per protocol (1)")
    design.add_argument("--seed", type=int, default=2009, help="first seed (2009)")
    design.set_defaults(handler=_design)

    compare = commands.add_parser(
        "compare", help="score the joint models on held-out frames",
        description="Blocked cross-validation of the sphere, ellipsoid and two-axis wrist.")
    from . import compare_command

    compare_command.add_arguments(compare)
    compare.set_defaults(handler=compare_command.run)
    return parser


def _wants_fit(argv: list[str]) -> bool:
    commands = [a for a in argv if not a.startswith("-")]
    return bool(commands) and commands[0] == "fit"


def main(argv=None) -> int:
    """Run the command line; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(with_fit=_wants_fit(argv))
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:
        return int(exit_.code or 0)
    # Warnings are recorded, not left to Python's default display, so that they can be shown
    # before an error: a warning (degenerate frames, a file cut short) often explains the
    # error that follows it.
    with warnings.catch_warnings(record=True) as caught:
        # wristlib's own warnings are all UserWarnings; other categories (a library's
        # DeprecationWarning) keep the filters they had, so no new noise is shown.
        warnings.simplefilter("always", UserWarning)
        try:
            status = int(args.handler(args) or 0)
        except (ValueError, OSError) as err:
            # Every bad input in wristlib is a ValueError subclass with a message for people;
            # an OSError is a file that cannot be read or written.
            _print_warnings(caught)
            print(f"wristlib: error: {err}", file=sys.stderr)
            return 1
        except MemoryError as err:
            _print_warnings(caught)
            print(f"wristlib: error: not enough memory for this request ({err}); ask for "
                  "less (fewer frames, a shorter capture)", file=sys.stderr)
            return 1
    _print_warnings(caught)
    return status


def _print_warnings(caught) -> None:
    """Each recorded warning once, in order, as ``wristlib: warning: ...`` on stderr."""
    seen = set()
    for warning in caught:
        text = str(warning.message)
        if not issubclass(warning.category, UserWarning):
            text = f"{warning.category.__name__}: {text}"
        if text not in seen:
            seen.add(text)
            print(f"wristlib: warning: {text}", file=sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
