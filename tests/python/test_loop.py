"""Closed loops from Python: the one of examples/python/closed_loop.py
(render, step, integrate) converges on paper-6dof and follows runScenario's
trajectory bit for bit;
run_servo drives a plant written in Python and the C++ simulated plant."""

import numpy as np
import pytest

import histvs
from conftest import load_example


def assert_same_trajectory(steps, records):
    assert len(steps) == len(records)
    for i, (s, r) in enumerate(zip(steps, records)):
        assert np.array_equal(s.velocity, r.velocity), f"iteration {i}"
        assert s.feature_error == r.feature_error, f"iteration {i}"
        assert (s.stage, s.status) == (r.stage, r.status), f"iteration {i}"


@pytest.fixture(scope="module")
def reference(paper6dof):
    run = histvs.run_scenario(paper6dof)
    assert run.summary.success, run.summary.brief_report()
    return run


def test_a_python_loop_converges_and_follows_run_scenario_bit_for_bit(paper6dof, reference):
    steps, errors = load_example("closed_loop").servo_loop(paper6dof)
    translation_m, rotation_deg = errors[-1]
    assert translation_m < 1e-3 and rotation_deg < 0.1, errors[-1]
    assert steps[-1].status in ("converged", "stalled")
    assert steps[-1].message == reference.summary.message
    assert_same_trajectory(steps, reference.summary.records)
    assert translation_m == reference.summary.final_error.translation_m
    assert [r.translation_error_m for r in reference.summary.records] == list(errors[:, 0])


def test_the_simulated_plant_from_python_and_through_run_servo(paper6dof, reference):
    s = paper6dof
    plant = histvs.SimulatedPlant.from_scenario(s)
    servo = histvs.Servo(s.method, s.scene.camera, s.scene.width, s.scene.height, s.stop)
    desired, depth = plant.render_at(s.scene.desired_pose)
    servo.set_desired(desired, depth, s.scene.constant_z)
    steps = []
    while not steps or not steps[-1].finished:
        steps.append(servo.step(*plant.observe()))
        if not steps[-1].finished:
            plant.actuate(steps[-1].velocity, s.loop.dt)
    assert_same_trajectory(steps, reference.summary.records)

    plant = histvs.SimulatedPlant.from_scenario(s)
    servo.set_desired(desired, depth, s.scene.constant_z)
    seen = []
    summary = histvs.run_servo(plant, servo, s.loop, progress=seen.append)
    assert summary.success and summary.pose_known
    assert len(seen) == summary.iterations == reference.summary.iterations
    assert_same_trajectory(steps, summary.records)
    assert summary.trajectory()["velocity"].shape == (summary.iterations, 6)


class RenderingPlant(histvs.Plant):
    """A plant in Python: a renderer, and the camera pose integrated with the
    library's pose arithmetic."""

    def __init__(self, scenario):
        self.renderer = histvs.make_renderer(scenario.scene)
        self.cdMo = scenario.scene.desired_pose
        self.z = scenario.scene.constant_z
        self.wMc = histvs.inverse(histvs.compose(histvs.inverse(histvs.pose_from_vector(scenario.init)), self.cdMo))

    def observe(self):
        image, depth = self.renderer.render(histvs.inverse(self.wMc))
        depth[depth <= 0] = self.z
        return image, depth, self.z

    def actuate(self, velocity, dt):
        self.wMc = histvs.compose(self.wMc, histvs.exp_se3(velocity * dt))

    def pose_error(self):
        e = histvs.pose_error(histvs.compose(self.cdMo, self.wMc))
        return e.translation_m, e.rotation_deg


def test_run_servo_drives_a_python_plant(paper6dof, reference):
    s = paper6dof
    plant = RenderingPlant(s)
    servo = histvs.Servo(s.method, s.scene.camera, s.scene.width, s.scene.height, s.stop)
    desired, depth = plant.renderer.render(s.scene.desired_pose)
    servo.set_desired(desired, depth, s.scene.constant_z)
    summary = histvs.run_servo(plant, servo, s.loop)
    assert summary.success and summary.pose_known, summary.brief_report()
    assert summary.termination == reference.summary.termination
    assert summary.final_error.translation_m == reference.summary.final_error.translation_m
    for a, b in zip(summary.records, reference.summary.records):
        assert np.array_equal(a.velocity, b.velocity) and a.translation_error_m == b.translation_error_m


def test_a_plant_without_pose_error_and_errors_from_the_plant(paper6dof, views):
    class Still:
        def __init__(self, image):
            self.image = image

        def observe(self):
            return self.image, None, 0.8

        def actuate(self, velocity, dt):
            pass

    servo = histvs.Servo(stop=histvs.StopRules())
    servo.set_desired(views["desired"], z=0.8)
    summary = histvs.run_servo(Still(views["desired"]), servo)
    assert not summary.pose_known and summary.success and summary.termination in ("converged", "stalled")

    class Failing(Still):
        def actuate(self, velocity, dt):
            raise RuntimeError("the robot's controller refused")

    servo.set_desired(views["desired"], z=0.8)
    with pytest.raises(RuntimeError, match="refused"):
        histvs.run_servo(Failing(views["current"]), servo)

    class WrongSize(Still):
        def observe(self):
            return self.image[:100], None, 0.8

    servo.set_desired(views["desired"], z=0.8)
    with pytest.raises(ValueError, match=r"expected \(240, 320\)"):
        histvs.run_servo(WrongSize(views["current"]), servo)

    class NotATuple(Still):
        def observe(self):
            return self.image

    servo.set_desired(views["desired"], z=0.8)
    with pytest.raises(ValueError, match=r"must return a tuple \(image, depth or None, z\)"):
        histvs.run_servo(NotATuple(views["current"]), servo)
    with pytest.raises(ValueError, match="must have observe"):
        histvs.run_servo(object(), servo)

    class BadDepthValue(Still):
        def observe(self):
            return self.image, None, "0.8"

    with pytest.raises(ValueError, match="z as a number"):
        histvs.run_servo(BadDepthValue(views["current"]), servo)

    class BadPoseError(Still):
        def pose_error(self):
            return "close"

    with pytest.raises(ValueError, match=r"pose_error\(\) must return a PoseError"):
        histvs.run_servo(BadPoseError(views["current"]), servo)
