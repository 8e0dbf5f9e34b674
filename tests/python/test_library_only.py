"""The Python module without the simulator (the library preset: no OpenCV,
Embree, CLI11 or yaml-cpp): the library's names are there, the simulator's
are not, and a servo closes its loop around a plant written in NumPy.

    PYTHONPATH=build/library/python /usr/bin/python3 -m pytest tests/python/test_library_only.py

In a build with the simulator the tests of the library-only module skip, and
one checks that the simulator's part is there.
"""

import numpy as np
import pytest

import histvs

library_only = pytest.mark.skipif(histvs.has_simulator, reason="this module is built with the simulator")

SIMULATOR_NAMES = ["PlanarRenderer", "Scenario", "SimulatedPlant", "RecordedSequence", "LoadedFrame",
                   "load_method_file", "save_method_file", "RobotSetup", "run_compare"]


def test_the_simulator_part_is_there_when_built():
    if not histvs.has_simulator:
        pytest.skip("this module is built without the simulator")
    for name in SIMULATOR_NAMES:
        assert hasattr(histvs, name), name


@library_only
def test_the_library_is_there_and_the_simulator_is_not():
    for name in ["Servo", "run_servo", "replay", "method", "method_names", "Method", "make_feature", "HistogramGrid",
                 "RobotModel", "VelocityLimits", "pose_from_vector", "exp_se3", "spellings"]:
        assert hasattr(histvs, name), name
    for name in SIMULATOR_NAMES:
        assert not hasattr(histvs, name), name
    assert histvs.method(histvs.method_names()[0]).name == histvs.method_names()[0]


def texture(size=512):
    """A smooth texture with detail at several scales, as the servo needs."""
    v, u = np.mgrid[0:size, 0:size].astype(np.float64)
    t = (128 + 60 * np.sin(u / 23.0) * np.cos(v / 31.0) + 35 * np.sin((u + 2 * v) / 11.0)
         + 20 * np.cos((3 * u - v) / 7.0))
    return np.clip(t, 0, 255)


class PlanePlant(histvs.Plant):
    """A camera over a textured plane z = 0 of the world (0.6 x 0.6 m),
    rendered by ray-plane intersection and bilinear sampling in NumPy; the
    camera moves by exp(v dt) and knows its true pose error."""

    def __init__(self, camera, width, height, wMc, wMd, tex):
        self.cam, self.w, self.h, self.wMc, self.wMd, self.tex = camera, width, height, wMc, wMd, tex
        v, u = np.mgrid[0:height, 0:width].astype(np.float64)
        self.rays = np.stack([(u - camera.u0) / camera.px, (v - camera.v0) / camera.py, np.ones_like(u)], axis=-1)

    def render(self, wMc):
        R, t = wMc[:3, :3], wMc[:3, 3]
        d = self.rays @ R.T  # ray directions in the world
        s = -t[2] / d[..., 2]  # the plane z = 0
        p = t[:2] + s[..., None] * d[..., :2]
        n = self.tex.shape[0]
        x = np.clip((p[..., 0] + 0.3) / 0.6 * (n - 1), 0, n - 1.001)
        y = np.clip((p[..., 1] + 0.3) / 0.6 * (n - 1), 0, n - 1.001)
        x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
        a, b = x - x0, y - y0
        g = ((1 - a) * (1 - b) * self.tex[y0, x0] + a * (1 - b) * self.tex[y0, x0 + 1]
             + (1 - a) * b * self.tex[y0 + 1, x0] + a * b * self.tex[y0 + 1, x0 + 1])
        return np.ascontiguousarray(np.clip(np.rint(g), 0, 255).astype(np.uint8))

    def observe(self):
        self.image = self.render(self.wMc)
        return self.image, None, 0.6

    def actuate(self, velocity, dt):
        self.wMc = histvs.compose(self.wMc, histvs.exp_se3(np.asarray(velocity) * dt))

    def pose_error(self):
        return histvs.pose_error(histvs.compose(histvs.inverse(self.wMd), self.wMc))


def looking_down(x, y, z):
    """The camera at (x, y, z) looking down the world's -z axis."""
    M = np.eye(4)
    M[:3, :3] = np.diag([1.0, -1.0, -1.0])
    M[:3, 3] = [x, y, z]
    return M


@library_only
def test_a_servo_converges_around_a_numpy_plant():
    cam = histvs.Camera(300, 300, 80, 60)
    wMd = looking_down(0.0, 0.0, 0.6)
    start = histvs.compose(wMd, histvs.pose_from_vector([0.02, -0.015, 0.03, 0.02, -0.03, 0.04]))
    plant = PlanePlant(cam, 160, 120, start, wMd, texture())
    desired = plant.render(wMd)
    servo = histvs.Servo(histvs.Method(), cam, 160, 120)  # the default method
    servo.set_desired(desired, z=0.6)
    before = plant.pose_error()
    summary = histvs.run_servo(plant, servo)
    after = plant.pose_error()
    assert before.translation_m > 0.02
    assert after.translation_m < 0.002 and after.rotation_deg < 0.2, summary.brief_report()
    assert summary.success, summary.brief_report()


@library_only
def test_replay_takes_tuples_and_refuses_what_it_cannot_read():
    cam = histvs.Camera(300, 300, 80, 60)
    wMd = looking_down(0.0, 0.0, 0.6)
    plant = PlanePlant(cam, 160, 120, wMd, wMd, texture())
    desired = (plant.render(wMd), None, None)
    frames = [(plant.render(histvs.compose(wMd, histvs.pose_from_vector([0.01 * k, 0, 0, 0, 0, 0]))), None, None)
              for k in range(1, 4)]
    result = histvs.replay(desired, frames, cam, z=0.6)
    assert len(result.records) == 3
    assert all(np.all(np.isfinite(r.velocity)) for r in result.records)
    with pytest.raises(ValueError, match="LoadedFrame or a tuple"):
        histvs.replay("not a frame", frames, cam, z=0.6)
    with pytest.raises(ValueError, match="depth"):
        histvs.replay(desired, frames, cam)
