#!/usr/bin/env python3
"""A closed loop written in Python: render the current view, step the
servo, move the camera, until the servo stops; then plot the errors.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/closed_loop.py --out out/py

The camera starts at the scenario's offset from the desired pose; the loop
uses only the images to decide (the true pose error is recorded for the
figure, as a simulator can). Writes OUT/closed_loop.png.
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import histvs  # noqa: E402


def servo_loop(scenario, max_iterations=None):
    """Servo a simulated camera from scenario.init; returns the steps and, per
    step, the true translation (m) and rotation (deg) errors."""
    s = scenario
    renderer = histvs.make_renderer(s.scene)
    servo = histvs.Servo(s.method, s.scene.camera, s.scene.width, s.scene.height, s.stop)

    cdMo = s.scene.desired_pose  # the desired camera sees the scene from here
    image, depth = renderer.render(cdMo)
    servo.set_desired(image, depth, z=s.scene.constant_z)  # the servo keeps a copy

    # The camera in the world (= scene) frame; the library's pose arithmetic
    # makes this loop follow histvs.run_scenario's trajectory bit for bit.
    wMc = histvs.inverse(histvs.compose(histvs.inverse(histvs.pose_from_vector(s.init)), cdMo))
    steps, errors = [], []
    for _ in range(max_iterations or s.stop.max_iterations):
        image, depth = renderer.render(histvs.inverse(wMc))  # what the camera sees now
        depth[depth <= 0] = s.scene.constant_z  # where nothing is seen, as the simulated plant does
        step = servo.step(image, depth, z=s.scene.constant_z)
        e = histvs.pose_error(histvs.compose(cdMo, wMc))
        steps.append(step)
        errors.append((e.translation_m, e.rotation_deg))
        if step.finished:  # converged, stalled, scene lost, ...
            break
        wMc = histvs.compose(wMc, histvs.exp_se3(step.velocity * s.loop.dt))  # the robot moves
    return steps, np.array(errors)


def plot(steps, errors, path, title):
    it = np.arange(len(steps))
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    axes[0].semilogy(it, [s.feature_error for s in steps])
    axes[0].set_title("feature error")
    axes[1].semilogy(it, np.maximum(errors[:, 0] * 1e3, 1e-6), label="translation (mm)")
    axes[1].semilogy(it, np.maximum(errors[:, 1], 1e-6), label="rotation (deg)")
    axes[1].axhline(1.0, color="grey", lw=0.5)
    axes[1].axhline(0.1, color="grey", lw=0.5, ls="--")
    axes[1].legend()
    axes[1].set_title("true pose error")
    axes[2].plot(it, np.array([s.velocity for s in steps]), label=["vx", "vy", "vz", "wx", "wy", "wz"])
    axes[2].legend(ncol=2, fontsize="small")
    axes[2].set_title("velocity (m/s, rad/s)")
    for a in axes:
        a.set_xlabel("iteration")
    for k in sorted({s.stage for s in steps})[1:]:
        first = next(i for i, s in enumerate(steps) if s.stage == k)
        for a in axes:
            a.axvline(first, color="k", lw=0.5, ls=":")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="folder for closed_loop.png")
    p.add_argument("--scenario", default="paper-6dof", help="a preset (histvs.scenario_names())")
    p.add_argument("--method", help="a method name (default: the scenario's)")
    p.add_argument("--max-iterations", type=int, help="stop after this many steps")
    a = p.parse_args()

    s = histvs.scenario(a.scenario)
    if a.method:
        s.method = histvs.method(a.method)
    steps, errors = servo_loop(s, a.max_iterations)
    last = steps[-1]
    print(f"{a.scenario} ({s.method.name}): {last.status} after {len(steps)} iterations: "
          f"{errors[-1, 0] * 1e3:.4f} mm, {errors[-1, 1]:.4f} deg. {last.message}")
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    plot(steps, errors, out / "closed_loop.png", f"{a.scenario}, {s.method.name}: {last.status}")
    print(f"figure: {out / 'closed_loop.png'}")


if __name__ == "__main__":
    main()
