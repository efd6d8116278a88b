"""Nothing leaks across many runs, and the loop stays in C++ (its time is the C++ run's)."""

import gc
import os
import statistics
import time
import tracemalloc

import pytest

import quadctl


def _rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs /proc (Linux)")
def test_no_leak_over_200_simulate_calls():
    circle = quadctl.AscendingCircle.from_degrees(2160.0)
    plant = quadctl.RigidBodyModel()
    faults = quadctl.FaultConfig(sensor={"position_sigma": [0.01] * 3, "seed": 3})

    def run():
        controller = quadctl.StateTransformationController(config={"torque_mapping": "rigid_body"})
        r = quadctl.simulate(plant, controller, circle, faults=faults)
        out = controller.step(r.final_state, circle.sample(20.0))
        return r.summary.steady_rms_error_m + float(r.position.sum()) + float(out.rotor_speed[0])

    for _ in range(20):  # warm-up: allocator and interpreter caches
        run()
    gc.collect()
    tracemalloc.start()
    rss0 = _rss_bytes()
    traced0, _ = tracemalloc.get_traced_memory()
    for _ in range(200):
        run()
    gc.collect()
    traced1, _ = tracemalloc.get_traced_memory()
    rss1 = _rss_bytes()
    tracemalloc.stop()
    # One run records about 0.9 MB of arrays: a leak of one run's arrays per call would show as
    # 180 MB; the bounds leave room for allocator noise only.
    assert traced1 - traced0 < 256 * 1024, f"traced Python memory grew by {traced1 - traced0} B"
    assert rss1 - rss0 < 16 * 2**20, f"RSS grew by {(rss1 - rss0) / 2**20:.1f} MiB"


def test_no_leak_over_many_steps_and_errors():
    controller = quadctl.GeometricController()
    ref = quadctl.AscendingCircle.from_degrees(2160.0).sample(0.0)
    state = [0.0, 1.0, 0.0] + [0.0] * 9
    for _ in range(1000):
        controller.step(state, ref)
    gc.collect()
    tracemalloc.start()
    before, _ = tracemalloc.get_traced_memory()
    for _ in range(20000):
        controller.step(state, ref)
    for _ in range(2000):
        try:
            quadctl.ControllerConfig(gains={"k1": -1.0}).validate()
        except ValueError:
            pass
    gc.collect()
    after, _ = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert after - before < 128 * 1024


def _median_seconds(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), statistics.median(times)


def test_circle2160_costs_about_the_cpp_run(reference_run):
    """Measured, reported, and only loosely bounded (timings must not make the suite flaky):
    python/benchmarks/time_ratio.py reports the same figures with more repeats."""
    repeats = 30
    cpp = reference_run("time", "st-backstepping", "paper", repeats)
    plant = quadctl.PaperModel()
    controller = quadctl.StateTransformationController()
    circle = quadctl.AscendingCircle.from_degrees(2160.0)
    metrics_min, metrics_median = _median_seconds(
        lambda: quadctl.simulate(plant, controller, circle, record=False), repeats)
    recorded_min, recorded_median = _median_seconds(
        lambda: quadctl.simulate(plant, controller, circle), repeats)
    print(
        f"\ncircle2160, st-backstepping, paper model: C++ {cpp['median_s'] * 1e3:.3f} ms, "
        f"Python metrics only {metrics_median * 1e3:.3f} ms "
        f"(x{metrics_median / cpp['median_s']:.2f}), every channel recorded "
        f"{recorded_median * 1e3:.3f} ms (x{recorded_median / cpp['median_s']:.2f})"
    )
    assert metrics_min < 3.0 * cpp["min_s"]
    assert recorded_min < 3.0 * cpp["min_s"]
