"""Benchmarks of the book and of wristlib: ratios against a peer or a lower bound, in one run."""

import time


def best_time(f, repeats: int = 3) -> float:
    """The shortest of ``repeats`` wall times of ``f()``, s: the least disturbed run."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - start)
    return best
