#!/usr/bin/env python3
"""Two methods from the same random offsets, notebook style: draw the
offsets, run each method from each, tabulate and plot.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/compare_methods.py \
        --out out/py --draws 8 --methods photometric,kernel-photometric

The offsets are the study's (histvs.draw_offset), so draw k here is draw k of
`histvs study compare` with the same seed and bounds. Writes
OUT/compare_methods.png.
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import histvs  # noqa: E402

p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("--out", required=True, help="folder for compare_methods.png")
p.add_argument("--scenario", default="paper-6dof")
p.add_argument("--methods", default="photometric,kernel-photometric", help="two method names, comma-separated")
p.add_argument("--draws", type=int, default=8)
p.add_argument("--seed", type=int, default=1)
p.add_argument("--max-translation", type=float, default=0.05, help="m")
p.add_argument("--max-rotation", type=float, default=5.0, help="deg")
p.add_argument("--max-iterations", type=int, default=800)
a = p.parse_args()
methods = a.methods.split(",")

# %% The same offsets for every method.
offsets = [histvs.draw_offset(a.seed, k, a.max_translation, a.max_rotation) for k in range(a.draws)]

# %% Each method from each offset: the scenario's scene, the method changed.
runs = {}
for name in methods:
    runs[name] = []
    for init in offsets:
        s = histvs.scenario(a.scenario)
        s.method = histvs.method(name)
        s.init = init
        s.stop.max_iterations = a.max_iterations
        runs[name].append(histvs.run_scenario(s).summary)

# %% A table: successes (below 1 mm and 0.1 deg) and median iterations.
print(f"{'method':<22} {'success':>8} {'median it':>10}")
for name in methods:
    ok = [r for r in runs[name] if r.success]
    median = int(np.median([r.iterations for r in ok])) if ok else "-"
    print(f"{name:<22} {len(ok):>4}/{a.draws:<3} {median:>10}")

# %% A figure: each run's true translation error over the iterations.
fig, axes = plt.subplots(1, len(methods), figsize=(6 * len(methods), 4), sharey=True)
for ax, name in zip(np.atleast_1d(axes), methods):
    for r in runs[name]:
        t = r.trajectory()
        ax.semilogy(t["iteration"], np.maximum(t["translation_error_m"] * 1e3, 1e-5),
                    color="tab:green" if r.success else "tab:red", lw=0.8)
    ax.axhline(1.0, color="grey", lw=0.5)
    ax.set_title(f"{name}: {sum(r.success for r in runs[name])}/{a.draws} below 1 mm, 0.1 deg")
    ax.set_xlabel("iteration")
np.atleast_1d(axes)[0].set_ylabel("translation error (mm)")
fig.suptitle(f"{a.scenario}: offsets up to {a.max_translation * 100:g} cm and {a.max_rotation:g} deg")
fig.tight_layout()
out = pathlib.Path(a.out)
out.mkdir(parents=True, exist_ok=True)
fig.savefig(out / "compare_methods.png", dpi=110)
print(f"figure: {out / 'compare_methods.png'}")
