"""The long calls release the GIL: a second Python thread runs while one of
them is in progress. Progress is counted, never timed: on a loaded machine
the second thread may not be scheduled during a short call, so a call gets a
few tries, while one that kept the GIL would let it run in none."""

import random
import threading
import time

import pytest

import histvs


def ticks_during(call):
    """How many times a Python thread ran its loop while `call` ran, in the
    middle 80% of the call (a call that held the GIL would allow none)."""
    stamps = []
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            stamps.append(time.perf_counter())

    t = threading.Thread(target=spin)
    t.start()
    time.sleep(0.02)
    t0 = time.perf_counter()
    call()
    t1 = time.perf_counter()
    stop.set()
    t.join()
    margin = 0.1 * (t1 - t0)
    return sum(1 for s in stamps if t0 + margin < s < t1 - margin)


def released(prepare, tries=5):
    """Whether the second thread ran during the call that prepare() returns,
    in one of a few tries (each prepared afresh, outside the measure)."""
    return any(ticks_during(prepare()) > 0 for _ in range(tries))


def big_frames(size=1600):
    texture = histvs.procedural_texture(1024, 768, 5)
    cam = histvs.Camera(size * 1.2, size * 1.2, size / 2, size / 2)
    r = histvs.PlanarRenderer(texture, 1.0, 0.75, cam, size, size)
    cdMo = histvs.pose_from_vector([0, 0, 1.0, 0, 0, 0])
    return r, cam, cdMo


@pytest.fixture(scope="module")
def big():
    r, cam, cdMo = big_frames()
    desired, _ = r.render(cdMo)
    current, _ = r.render(histvs.pose_from_vector([0.01, 0, 1.0, 0, 0.01, 0]))
    return r, cam, cdMo, desired, current


def test_the_measure_sees_a_call_that_holds_the_gil():
    data = [random.random() for _ in range(2_000_000)]
    assert ticks_during(lambda: sorted(data)) == 0  # C code that keeps the GIL: the other thread never ran


def test_run_scenario_releases_the_gil():
    s = histvs.scenario("paper-4dof")
    assert released(lambda: lambda: histvs.run_scenario(s))


def test_run_servo_on_the_simulated_plant_releases_the_gil(paper6dof):
    def prepare():
        plant = histvs.SimulatedPlant.from_scenario(paper6dof)
        servo = histvs.Servo(paper6dof.method, width=320, height=240)
        image, depth = plant.render_at(paper6dof.scene.desired_pose)
        servo.set_desired(image, depth, 0.8)
        return lambda: histvs.run_servo(plant, servo)

    assert released(prepare)


def test_a_step_a_pass_and_a_render_release_the_gil(big):
    r, cam, cdMo, desired, current = big
    size = desired.shape[0]
    servo = histvs.Servo("photometric", cam, size, size)
    servo.set_desired(desired, z=1.0)
    assert released(lambda: lambda: servo.step(current, z=1.0))
    grid = histvs.HistogramGrid(histvs.HistogramGridOptions(), cam, size, size)
    assert released(lambda: lambda: grid.compute(current, 1.0))
    assert released(lambda: lambda: r.render(cdMo))


def test_a_study_releases_the_gil(tmp_path):
    o = histvs.CompareOptions()
    o.draws, o.methods, o.max_iterations = 1, ["photometric"], 200
    folders = iter(range(5))
    assert released(lambda: lambda: histvs.run_compare(o, str(tmp_path / str(next(folders))), threads=1))


def test_threads_that_convert_their_first_arrays_at_once_do_not_deadlock(tmp_path):
    """The first Eigen -> NumPy conversion initialises pybind11's NumPy table,
    which imports NumPy; two threads doing it at once used to deadlock (one
    held the table's guard and waited for the GIL, the other the reverse).
    A fresh interpreter, so that no conversion has happened before."""
    import subprocess
    import sys

    script = tmp_path / "first_arrays.py"
    script.write_text(
        "import threading\n"
        "import histvs\n"
        "barrier = threading.Barrier(8)\n"
        "def convert():\n"
        "    barrier.wait()\n"
        "    histvs.draw_offset(1, 0, 0.1, 10)\n"
        "threads = [threading.Thread(target=convert) for _ in range(8)]\n"
        "for t in threads: t.start()\n"
        "for t in threads: t.join()\n"
        "print('done')\n")
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0 and out.stdout.strip() == "done", out.stderr
