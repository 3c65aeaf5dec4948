"""Benchmark of :func:`wristlib.lie.exp_se3` against a loop of ``modern_robotics.MatrixExp6``.

``run()`` times one vectorised call on 100 000 seeded twists and a Python loop of the peer. The
peer loop is timed on the first 10 000 twists and scaled by 10 (it is linear in the count, one
call per twist), which the result says. Each time is the best of a few repeats.
"""

from __future__ import annotations

import numpy as np

from bench import best_time
from wristlib.lie import exp_se3

N = 100_000
N_PEER = 10_000
REPEATS = 3


def run() -> dict:
    """Time exp_se3 on 1e5 twists; return ours, the peer's and their ratio (peer / ours)."""
    import modern_robotics as mr

    rng = np.random.default_rng(20090801)
    xi = np.concatenate([rng.uniform(-np.pi, np.pi, (N, 3)), rng.normal(0, 0.05, (N, 3))],
                        axis=1)
    ours = best_time(lambda: exp_se3(xi), REPEATS)
    subset = xi[:N_PEER]
    peer = (best_time(lambda: [mr.MatrixExp6(mr.VecTose3(x)) for x in subset], REPEATS)
            * (N / N_PEER))
    # the two must agree, or the timing compares different things
    agree = float(np.max(np.abs(exp_se3(subset[:100])
                                - np.stack([mr.MatrixExp6(mr.VecTose3(x))
                                            for x in subset[:100]]))))
    return {
        "exp_se3_1e5": {
            "ours_s": ours,
            "peer_s": peer,
            "ratio": peer / ours,
            "peer": "modern_robotics.MatrixExp6 loop",
            "n": N,
            "peer_timed_on": N_PEER,
            "note": f"peer loop timed on {N_PEER} twists and scaled by {N // N_PEER}; "
                    f"best of {REPEATS} repeats; max |difference| on 100 twists {agree:.1e}",
        }
    }


if __name__ == "__main__":
    import json

    print(json.dumps(run(), indent=2))
