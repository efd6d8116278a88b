#!/usr/bin/env python3
"""Times circle2160 (st-backstepping on the paper model, 2000 periods) from Python against the
same run in C++ and prints the ratio.

    python3 python/benchmarks/time_ratio.py [--reference build/py/python/quadctl_python_reference]
                                            [--repeats 300]

The C++ run is python/tests/cpp/reference_run.cpp `time` (the CLI's run_scenario(): simulate()
with the tracking metrics, as `circle_tracking --summary` runs it); Python runs quadctl.simulate()
with record=False (the same work) and with every channel recorded. Both report the minimum and
the median over the repeats, interleaved in rounds so that a busy machine affects both alike.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import quadctl


def python_times(record, repeats):
    plant = quadctl.PaperModel()
    controller = quadctl.StateTransformationController()
    circle = quadctl.AscendingCircle.from_degrees(2160.0)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        quadctl.simulate(plant, controller, circle, record=record)
        times.append(time.perf_counter() - t0)
    return times


def cpp_times(reference, repeats):
    out = subprocess.run([reference, "time", "st-backstepping", "paper", str(repeats)],
                         check=True, capture_output=True, text=True)
    r = json.loads(out.stdout)
    return r["min_s"], r["median_s"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reference", default=os.environ.get(
        "QUADCTL_REFERENCE_RUN", "build/py/python/quadctl_python_reference"))
    parser.add_argument("--repeats", type=int, default=300)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args(argv)
    if not os.access(args.reference, os.X_OK):
        print(f"time_ratio: {args.reference} is not executable (build the CMake target "
              "quadctl_python_reference, or pass --reference)", file=sys.stderr)
        return 2
    per_round = max(1, args.repeats // args.rounds)
    cpp_min, cpp_med, py_min, py_med, rec_min, rec_med = [], [], [], [], [], []
    python_times(False, 20)  # warm-up
    for _ in range(args.rounds):
        m, md = cpp_times(args.reference, per_round)
        cpp_min.append(m)
        cpp_med.append(md)
        t = python_times(False, per_round)
        py_min.append(min(t))
        py_med.append(statistics.median(t))
        t = python_times(True, per_round)
        rec_min.append(min(t))
        rec_med.append(statistics.median(t))
    c_min, c_med = min(cpp_min), statistics.median(cpp_med)
    print(f"circle2160, st-backstepping, paper model, 2000 periods ({args.rounds} rounds of "
          f"{per_round} runs)")
    print(f"  C++ (run_scenario, metrics)       min {c_min * 1e3:.3f} ms  median {c_med * 1e3:.3f} ms")
    for label, mn, md in (("Python simulate(record=False)", py_min, py_med),
                          ("Python simulate(record=True) ", rec_min, rec_med)):
        mn, md = min(mn), statistics.median(md)
        print(f"  {label}     min {mn * 1e3:.3f} ms  median {md * 1e3:.3f} ms  "
              f"ratio (median) x{md / c_med:.2f}  (min) x{mn / c_min:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
