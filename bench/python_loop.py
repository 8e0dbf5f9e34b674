#!/usr/bin/env python3
"""Times the closed loop of examples/python/closed_loop.py (render at 320 x
240, then step, until the servo stops) written in Python against the same
loop run natively (histvs.native_loop), alternating the two, and reports the
medians, their ratio and the load average beside each timing.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_loop.py --runs 7

The machine may be shared: read the ratio with the load beside it. Both loops
follow the same trajectory (checked), so they do the same work.
"""

import argparse
import importlib.util
import os
import pathlib
import statistics
import time

import histvs

ROOT = pathlib.Path(__file__).resolve().parents[1]


def load_loop():
    spec = importlib.util.spec_from_file_location("closed_loop", ROOT / "examples" / "python" / "closed_loop.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.servo_loop


def load():
    return "load average %.2f, %.2f, %.2f" % os.getloadavg()


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="paper-6dof")
    p.add_argument("--method", help="a method name (default: the scenario's)")
    p.add_argument("--runs", type=int, default=7, help="runs of each loop, alternated")
    a = p.parse_args()

    s = histvs.scenario(a.scenario)
    if a.method:
        s.method = histvs.method(a.method)
    servo_loop = load_loop()
    python_ms, native_ms = [], []
    print(f"{a.scenario} ({s.method.name}), {s.scene.width} x {s.scene.height}, {a.runs} runs each; {load()}")
    for run in range(a.runs):
        t0 = time.perf_counter()
        steps, errors = servo_loop(s)
        python_s = time.perf_counter() - t0
        native = histvs.native_loop(s)
        assert native["iterations"] == len(steps) and native["final_error"].translation_m == errors[-1, 0], \
            "the two loops did not follow the same trajectory"
        python_ms.append(1e3 * python_s / len(steps))
        native_ms.append(1e3 * native["seconds"] / native["iterations"])
        print(f"run {run + 1}: {len(steps)} iterations; python {python_ms[-1]:.3f} ms/iteration, "
              f"native {native_ms[-1]:.3f} ms/iteration, ratio {python_ms[-1] / native_ms[-1]:.3f}; {load()}")
    mp, mn = statistics.median(python_ms), statistics.median(native_ms)
    ratios = [p_ / n for p_, n in zip(python_ms, native_ms)]
    print(f"median: python {mp:.3f} ms/iteration, native {mn:.3f} ms/iteration, ratio of medians {mp / mn:.3f}, "
          f"median of per-run ratios {statistics.median(ratios):.3f}; {load()}")


if __name__ == "__main__":
    main()
