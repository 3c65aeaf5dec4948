"""``wristlib compare CAPTURE``: the fair test of :mod:`wristlib.evaluate` from the command line.

Reads a capture, takes the markers by name or from a named marker set (``--markerset
plugingait --side R``, ``--units`` for a file without a known unit: the options and the reading
of ``wristlib fit``, :func:`wristlib.fit_command.read_wrist`), expresses the hand marker in the
forearm frame of eq. (1) (a left side mirrored), and scores the
sphere, the ellipsoid (``k = 4`` and refined) and the two-axis wrist on held-out frames:
``--folds segments`` leaves one movement segment out (it needs the capture's truth file,
``<stem>_truth.json``, beside it), ``--folds K`` one of K contiguous blocks. Without
``--folds`` the segments are used when the truth file with segments is there, else 5 blocks.
Prints a table, or with ``--json`` one object, lengths in metres as in ``wristlib fit --json``.
:mod:`wristlib.cli` calls :func:`add_arguments` and :func:`run`.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from ._checks import require
from .cli import arg_type, print_warnings, truth_path_for
from .errors import WristlibError
from .fit_command import add_marker_arguments, marker_fields, read_wrist

__all__ = ["add_arguments", "add_marker_arguments", "run", "compare_capture", "DEFAULT_BLOCKS"]

#: Contiguous blocks when the capture carries no segments.
DEFAULT_BLOCKS = 5
#: The models of :data:`wristlib.evaluate.MODELS`, named here so that building the parser
#: imports no fit (``tests/test_compare_command.py`` checks they agree).
MODEL_NAMES = ("sphere", "ellipsoid_k4", "ellipsoid", "two_axis")


def _fold_choice(text: str):
    return text if text == "segments" else (int(text) if int(text) >= 2 else None)


def _model_names(text: str) -> tuple[str, ...] | None:
    names = tuple(part.strip() for part in text.split(",") if part.strip())
    return names if names and set(names) <= set(MODEL_NAMES) else None


# The options' argparse types: the value, or the message when the text is not one.
_folds = arg_type(_fold_choice, "--folds must be 'segments' or a number of blocks >= 2, got {!r}")
_models = arg_type(_model_names, f"--models takes a comma-separated list of "
                                 f"{', '.join(MODEL_NAMES)}; got {{!r}}")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``wristlib compare`` to its sub-parser."""
    add_marker_arguments(parser)
    parser.add_argument("--folds", type=_folds, default=None, metavar="segments|K",
                        help="leave one movement segment out, or one of K contiguous blocks "
                             f"(default: segments when CAPTURE's truth file is beside it, "
                             f"else {DEFAULT_BLOCKS} blocks)")
    parser.add_argument("--models", type=_models, default=MODEL_NAMES, metavar="M,...",
                        help=f"models to score (default {','.join(MODEL_NAMES)})")
    parser.add_argument("--json", action="store_true", help="print the results as JSON")


def _segments_beside(path: Path):
    """The segments of the truth file beside the capture, or None."""
    from .synth import _read_json

    try:
        data = _read_json(truth_path_for(path), "truth file")
    except (OSError, WristlibError):
        return None
    return (data.get("segments") if isinstance(data, dict) else None) or None


def compare_capture(path, forearm=None, hand=None, folds=None, models=None, *, markerset=None,
                    side=None, units=None) -> dict:
    """Read a capture and score the models on held-out frames: the JSON of ``compare``.

    The markers are chosen as in :func:`wristlib.fit_command.fit_capture` (``forearm`` and
    ``hand``, by default ``q1, q2, q3`` and ``p``, or a ``markerset`` for ``side``); ``units``
    is passed to the reader. The reader's and the rigidity check's warnings are in
    ``"warnings"``.
    """
    from .evaluate import MODELS, N_RESAMPLES, block_folds, cross_validate, segment_folds

    path = Path(path)
    capture, markers, points, valid, messages = read_wrist(path, forearm, hand, markerset, side,
                                                           units)
    segments = _segments_beside(path)
    require(folds != "segments" or segments is not None, f"--folds segments needs the movement "
            f"segments, from a truth file {path.stem}_truth.json beside {path.name}; there is "
            f"none (or it has no segments): use --folds K for K contiguous blocks")
    if folds is None:
        folds = "segments" if segments is not None else DEFAULT_BLOCKS
    chosen = (segment_folds(segments, capture.time) if folds == "segments"
              else block_folds(capture.n_frames, folds))
    # Sub-blocks of one second whatever the rate: frames closer than that move together.
    block_frames = max(1, int(round(capture.rate_hz)))
    scores = cross_validate(points, chosen, tuple(models or MODELS), block_frames=block_frames)
    return {
        "capture": str(path), **marker_fields(markers), "markers": markers.describe(),
        "warnings": messages, "frames": int(capture.n_frames),
        "frames_used": int(np.count_nonzero(valid)),
        "folds": [{"name": f.name, "frames": int(np.count_nonzero(f.test & valid))}
                  for f in chosen],
        "resampling": {"what": "contiguous sub-blocks of held-out frames, with replacement",
                       "block_frames": block_frames, "n_resamples": N_RESAMPLES, "level": 0.95},
        "models": {name: _model_json(score) for name, score in scores.items()},
    }


def _model_json(score) -> dict:
    return {"fit_rms": score.fit_rms, "heldout_rms": score.heldout_rms,
            "heldout_rms_ci": list(score.heldout_rms_ci) if score.heldout_rms_ci else None,
            "n_parameters": score.n_parameters, "unidentified_folds": score.unidentified_folds,
            "fit_error": score.fit_error, "folds": list(score.folds)}


def _mm(value) -> str:
    return "   -   " if value is None else f"{value * 1000:7.3f}"


def run(args) -> int:
    """Run ``wristlib compare`` with parsed ``args``; returns the exit status."""
    result = compare_capture(args.capture, args.forearm, args.hand, args.folds, args.models,
                             markerset=args.markerset, side=args.side, units=args.units)
    print_warnings(result["warnings"])
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"capture: {args.capture} ({result['frames_used']} of {result['frames']} frames)")
    print(f"markers: {result['markers']}")
    print("folds: " + ", ".join(f"{f['name']} ({f['frames']})" for f in result["folds"]))
    print(f"{'model':<14}{'params':>7}{'fit RMS mm':>12}{'held-out mm':>13}  95 % interval")
    for name, model in result["models"].items():
        ci = model["heldout_rms_ci"]
        interval = f"[{ci[0] * 1000:.3f}, {ci[1] * 1000:.3f}]" if ci else "-"
        print(f"{name:<14}{model['n_parameters']:>7}{_mm(model['fit_rms']):>12}"
              f"{_mm(model['heldout_rms']):>13}  {interval}")
        for fold in model["folds"]:
            if not fold["identified"]:
                print(f"    {fold['name']}: unidentified ({fold['reason']})")
    resampling = result["resampling"]
    print(f"interval: {resampling['n_resamples']} resamples of 1 s sub-blocks "
          f"({resampling['block_frames']} frames) of the held-out frames (the fitted surfaces "
          "fixed)")
    return 0
