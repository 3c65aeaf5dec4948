"""Run every benchmark and write ``bench/results.json``: ``python -m bench [name ...]``.

Every entry has ``ours_s``, ``peer_s`` (a peer library, or a lower bound such as the time to
form the scatter matrix), both in seconds of the same run, and ``ratio = peer_s / ours_s``.
"""

from __future__ import annotations

import importlib
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

BENCHES = ["bench_lie", "bench_fit", "bench_ik", "bench_scale", "bench_chapters", "bench_evaluate",
           "bench_build"]
RESULTS = Path(__file__).with_name("results.json")


def describe(entry: dict) -> str:
    """One line for a benchmark: both times and the ratio ``peer_s / ours_s``, read both ways.

    The ratio is above 1 when ours is faster than the peer; against a lower bound it is below
    1 and its inverse says how many times the bound ours takes.
    """
    ratio = entry["ratio"]
    reading = (f"ours {ratio:.3g}x faster" if ratio >= 1
               else f"ours takes {1 / ratio:.3g}x as long")
    note = f" ({entry['note']})" if entry.get("note") else ""
    return (f"ours {entry['ours_s']:.4g} s, {entry['peer']} {entry['peer_s']:.4g} s, "
            f"ratio {ratio:.3g}: {reading}{note}")


def main(argv: list[str]) -> int:
    names = argv or BENCHES
    results: dict = {
        "machine": {
            "python": platform.python_version(),
            "numpy": np.__version__,
            "cpus": os.cpu_count(),
            "platform": platform.platform(),
        },
        "when": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "benchmarks": {},
    }
    for name in names:
        module = importlib.import_module(f"bench.{name}")
        print(f"== {name}", flush=True)
        entries = module.run()
        for key, entry in entries.items():
            print(f"  {key}: {describe(entry)}", flush=True)
        results["benchmarks"].update(entries)
    if argv and RESULTS.exists():
        # A partial run updates its own entries and keeps the others of the last full run.
        kept = json.loads(RESULTS.read_text(encoding="utf-8")).get("benchmarks", {})
        results["benchmarks"] = {**kept, **results["benchmarks"]}
    RESULTS.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    print(f"written {RESULTS}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
