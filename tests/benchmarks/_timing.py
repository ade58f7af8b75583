"""Timing shared by the benchmark scripts (run as scripts: this folder is on sys.path)."""
import statistics
import time


def timed(f, repeat=3):
    """(result, median wall time s, median process CPU time s) of ``f()`` after one warm-up.

    The CPU time shows how much of the wall time was this process's own work on a shared
    machine (a wall time far above it means the machine was busy).
    """
    f()
    out, wall, cpu = None, [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        out = f()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return out, statistics.median(wall), statistics.median(cpu)
