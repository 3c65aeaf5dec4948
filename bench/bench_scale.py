"""Scale: a 10-minute capture at 200 Hz (120 000 frames) through ``wristlib fit`` and ``track``.

``run()`` simulates the paper's protocol (:func:`wristlib.synth.simulate_capture`) for 1 and
10 minutes at 200 Hz (12 000 and 120 000 frames), writes each as CSV and as TRC (C3D stops at
65 535 frames), and measures, each in a fresh process so that its peak memory is its own:

- ``fit_cli_*``: ``wristlib fit --json --no-figure`` (read, eq. (1), Li–Griffiths, the
  orthogonal-distance refinement, the sphere, the printed residuals);
- ``track_scale``: :func:`wristlib.ik.track` of the refined ellipsoid joint over every frame.

Each entry compares the long capture with ten times the short one: ``ours_s`` is the time for
120 000 frames, ``peer_s`` ten times the time for 12 000 (what linear growth predicts), so a
ratio near 1 is linear growth (above 1: better than linear). Peak memory (resident set size)
of both runs and its ratio are in the entry too. Process start and imports are not included:
each process reports its own time for the work.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

SHORT_S, LONG_S, RATE_HZ = 60.0, 600.0, 200.0

# The peak resident set of this process image: VmHWM of /proc (getrusage's ru_maxrss would
# include the memory of the benchmark process that forked it).
_PEAK = """
def peak_mb():
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
"""

_FIT = _PEAK + """
import json, sys, time
from wristlib import cli, fit_command, figures  # imports before the clock starts
start = time.perf_counter()
import contextlib, io
with contextlib.redirect_stdout(io.StringIO()) as out:
    code = cli.main(["fit", sys.argv[1], "--json", "--no-figure"])
elapsed = time.perf_counter() - start
refined = json.loads(out.getvalue())["refined"]
print(json.dumps({"seconds": elapsed, "code": code, "refined": refined is not None,
                  "peak_mb": peak_mb()}))
"""

_TRACK = _PEAK + """
import json, sys, time
import numpy as np
from wristlib import ik, lie
from wristlib.capture import hand_in_forearm, read_capture
from wristlib.fit import fit_ellipsoid, refine_ellipsoid
from wristlib.joints import EllipsoidJoint
points, valid = hand_in_forearm(read_capture(sys.argv[1]))
points = points[valid]
E = refine_ellipsoid(points, fit_ellipsoid(points))
wrist = EllipsoidJoint(E.radii, G0=lie.se3(E.axes, E.center))
start = time.perf_counter()
r = ik.track(wrist, points)
elapsed = time.perf_counter() - start
print(json.dumps({"seconds": elapsed, "converged": int(np.count_nonzero(r.converged)),
                  "frames": len(points), "peak_mb": peak_mb()}))
"""


def _measure(script: str, path: Path) -> dict:
    """Run ``script`` on ``path`` in a fresh interpreter; its report and its peak RSS (MB)."""
    done = subprocess.run([sys.executable, "-c", script, str(path)], stdout=subprocess.PIPE,
                          text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def _entry(short: dict, long: dict, what: str, extra: str) -> dict:
    ours, peer = long["seconds"], 10 * short["seconds"]
    return {
        "ours_s": ours, "peer_s": peer, "ratio": peer / ours,
        "peer": "10 x the 12 000-frame run (linear growth)",
        "short_s": short["seconds"], "long_s": long["seconds"],
        "short_peak_mb": short["peak_mb"], "long_peak_mb": long["peak_mb"],
        "memory_ratio": long["peak_mb"] / short["peak_mb"],
        "note": f"{what}: 12 000 frames {short['seconds']:.3g} s, {short['peak_mb']:.0f} MB; "
                f"120 000 frames {long['seconds']:.3g} s, {long['peak_mb']:.0f} MB (time x"
                f"{long['seconds'] / short['seconds']:.3g}, peak memory x"
                f"{long['peak_mb'] / short['peak_mb']:.3g}; the interpreter, NumPy and SciPy "
                f"alone take ~100 MB of both){extra}",
    }


def run() -> dict:
    from wristlib.capture import write_capture
    from wristlib.synth import simulate_capture

    results = {}
    with tempfile.TemporaryDirectory(prefix="wrist-scale-") as tmp:
        files = {}
        for seconds in (SHORT_S, LONG_S):
            capture, _ = simulate_capture(duration_s=seconds, rate_hz=RATE_HZ, seed=2009)
            for suffix in ("csv", "trc"):
                files[seconds, suffix] = write_capture(
                    Path(tmp) / f"wrist_{int(seconds)}s.{suffix}", capture)
        for suffix in ("csv", "trc"):
            short = _measure(_FIT, files[SHORT_S, suffix])
            long = _measure(_FIT, files[LONG_S, suffix])
            results[f"fit_cli_{suffix}_120000"] = _entry(
                short, long, f"wristlib fit (with refinement) of a {suffix.upper()} file",
                "" if short["refined"] and long["refined"] else "; refinement FAILED")
        short = _measure(_TRACK, files[SHORT_S, "csv"])
        long = _measure(_TRACK, files[LONG_S, "csv"])
        results["track_120000"] = _entry(
            short, long, "ik.track of the refined ellipsoid joint",
            f"; converged {short['converged']}/{short['frames']} and "
            f"{long['converged']}/{long['frames']}")
    return results


if __name__ == "__main__":
    for key, entry in run().items():
        print(key, entry["note"])
