#!/usr/bin/env python3
"""A robot that applies each velocity a frame late and saturates it, written
in Python, driven by the servo three ways: the servo told nothing, the servo
told the delay and the limits, and the paper's deadbeat gain (lambda dt = 1)
told nothing. Writes OUT/delayed_robot.png (docs/real-robot.md).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/delayed_robot.py --out out/py

The plant renders with the simulator and keeps the velocities it was sent in
a queue: the one it applies during a period is the one computed from the
frame before, saturated as vpRobot does (the twist scaled as a whole so that
each component is within 0.2 m/s or 0.7 rad/s). Only the images steer the
servo; the true pose error is recorded for the figure.
"""

import argparse
import collections
import copy
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import histvs  # noqa: E402


class DelayedRobot(histvs.Plant):
    """A camera on a robot that starts to apply each velocity `delay` periods
    after the frame it was computed from, within vpRobot's default limits."""

    def __init__(self, scenario, delay):
        s = scenario
        self.renderer = histvs.make_renderer(s.scene)
        self.cdMo = s.scene.desired_pose
        self.z = s.scene.constant_z
        self.wMc = histvs.inverse(histvs.compose(histvs.inverse(histvs.pose_from_vector(s.init)), self.cdMo))
        self.limits = histvs.VelocityLimits.visp()
        self.pending = collections.deque([np.zeros(6)] * delay)

    def observe(self):
        image, depth = self.renderer.render(histvs.inverse(self.wMc))
        return image, None, self.z

    def actuate(self, velocity, dt):
        self.pending.append(np.array(velocity))
        applied = histvs.saturate_velocity(self.pending.popleft(), self.limits.velocity)
        self.wMc = histvs.compose(self.wMc, histvs.exp_se3(applied * dt))

    def pose_error(self):
        return histvs.pose_error(histvs.compose(self.cdMo, self.wMc))


def run(scenario, delay, robot_model, method, stop):
    """The servo, told `robot_model`, from the scenario's offset on the delayed robot."""
    s = scenario
    plant = DelayedRobot(s, delay)
    servo = histvs.Servo(method, s.scene.camera, s.scene.width, s.scene.height, stop, robot_model)
    image, _ = histvs.make_renderer(s.scene).render(s.scene.desired_pose)
    servo.set_desired(image, z=s.scene.constant_z)
    return histvs.run_servo(plant, servo, s.loop)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="folder for delayed_robot.png")
    p.add_argument("--scenario", default="paper-6dof", help="a preset (histvs.scenario_names())")
    p.add_argument("--delay", type=int, default=1, help="periods between a frame and its velocity")
    p.add_argument("--max-iterations", type=int, default=600)
    a = p.parse_args()

    s = histvs.scenario(a.scenario)
    stop = histvs.StopRules()
    stop.max_iterations = a.max_iterations
    # The deadbeat run reports its oscillation instead of halving its gain.
    reporting = histvs.StopRules()
    reporting.max_iterations = a.max_iterations
    reporting.oscillation.max_reductions = 0
    # A robot program knows how far from the goal it starts: a workspace
    # radius of 1.5 times that holds the camera in a ball about its start,
    # and a run that fails ends on its sphere instead of flying away
    # (docs/real-robot.md, "A workspace radius").
    bounded = copy.copy(stop)
    bounded.workspace_radius = 1.5 * float(np.linalg.norm(np.asarray(s.init)[:3]))
    told = histvs.RobotModel()
    told.period_s = s.loop.dt
    told.delay_frames = a.delay
    told.limits = histvs.VelocityLimits.visp()
    deadbeat = histvs.method("kernel-photometric")

    def paper_gain(c):
        c.lambda_ = 1.0 / s.loop.dt

    histvs.edit_laws(deadbeat, paper_gain)
    variants = {
        "told nothing": (histvs.RobotModel(), "kernel-photometric", stop),
        f"told the delay ({a.delay}), the limits and a workspace": (told, "kernel-photometric", bounded),
        "lambda dt = 1, told nothing": (histvs.RobotModel(), deadbeat, reporting),
    }
    runs = {}
    for name, (model, method, rules) in variants.items():
        r = run(s, a.delay, model, method, rules)
        runs[name] = r
        print(f"{name}: {r.termination} after {r.iterations} iterations, {r.final_error.translation_m * 1e3:.4f} mm "
              f"{r.final_error.rotation_deg:.4f} deg. {r.message}")

    fig, axes = plt.subplots(1, 2, figsize=(12, 3.8))
    for name, r in runs.items():
        t = r.trajectory()
        axes[0].semilogy(t["iteration"], np.maximum(t["translation_error_m"] * 1e3, 1e-6),
                         label=f"{name}: {r.termination}")
        axes[1].plot(t["iteration"], np.linalg.norm(t["velocity"][:, :3], axis=1), label=name)
    axes[0].axhline(1.0, color="grey", lw=0.5)
    axes[0].set_title(f"true translation error (mm), {a.delay} period(s) late, vpRobot's limits")
    axes[1].set_title("|v| sent (m/s)")
    for ax in axes:
        ax.set_xlabel("iteration")
        ax.legend(fontsize="small")
    fig.tight_layout()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "delayed_robot.png", dpi=110)
    print(f"figure: {out / 'delayed_robot.png'}")
    if not all(runs[n].success for n in list(runs)[:2]):
        raise SystemExit("the default servo should converge on the delayed robot, told or not")


if __name__ == "__main__":
    main()
