"""Studies from Python run the C++ study runner: the rows and summary the
CLI writes for the same options, resumable, shardable, and merged by the
CLI like its own shards."""

import json
import os
import pathlib
import signal
import subprocess
import threading
import time

import pytest

import histvs

METHODS = ["photometric", "bins-kernel"]


def small_compare():
    o = histvs.CompareOptions()
    o.scenario = "visp-photometric"
    o.draws = 2
    o.seed = 3
    o.methods = METHODS
    o.max_iterations = 120
    return o


def cli_compare(cli, out, *extra):
    subprocess.run([cli, "study", "compare", "--scenario", "visp-photometric", "--draws", "2", "--seed", "3",
                    "--methods", ",".join(METHODS), "--max-iterations", "120", "--threads", "2", "--quiet",
                    "--no-plots", "--out", str(out), *extra], check=True, stdout=subprocess.DEVNULL)


@pytest.fixture(scope="module")
def python_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("py-compare")
    return histvs.run_compare(small_compare(), str(out), threads=2)


def test_a_compare_study_gives_the_cli_rows_and_summary(python_study, cli, tmp_path):
    r = python_study
    assert r.ran == 4 and r.skipped == 0 and not r.interrupted and len(r.rows) == 4
    cli_compare(cli, tmp_path)
    assert r.rows == histvs.read_rows(str(tmp_path / "results.csv"))
    assert r.summary == json.loads((tmp_path / "summary.json").read_text())
    out = pathlib.Path(r.out_dir)
    assert json.loads((out / "study.json").read_text()) == json.loads((tmp_path / "study.json").read_text())
    assert histvs.read_rows(str(out / "results.csv")) == r.rows


def test_a_rerun_resumes_and_a_different_study_is_refused(python_study):
    again = histvs.run_compare(small_compare(), python_study.out_dir)
    assert again.ran == 0 and again.skipped == 4 and again.rows == python_study.rows
    other = small_compare()
    other.seed = 4
    with pytest.raises(ValueError, match="describes a different study"):
        histvs.run_compare(other, python_study.out_dir)


def test_a_method_of_ones_own_runs_as_the_cli_runs_its_file(cli, tmp_path):
    tuned = histvs.method("bins-kernel")
    tuned.name = "tuned"
    o = small_compare()
    o.methods = ["photometric"]
    o.custom_methods = [tuned]
    r = histvs.run_compare(o, str(tmp_path / "py"), threads=2)
    assert [row["method"] for row in r.rows] == ["photometric", "tuned"] * 2
    (tmp_path / "tuned.json").write_text(json.dumps(tuned.to_json()))
    subprocess.run([cli, "study", "compare", "--scenario", "visp-photometric", "--draws", "2", "--seed", "3",
                    "--methods", "photometric", "--method-file", str(tmp_path / "tuned.json"), "--max-iterations",
                    "120", "--threads", "2", "--quiet", "--no-plots", "--out", str(tmp_path / "cli")], check=True,
                   stdout=subprocess.DEVNULL)
    assert r.rows == histvs.read_rows(str(tmp_path / "cli" / "results.csv"))
    clash = small_compare()
    clash.custom_methods = [histvs.method("photometric")]
    with pytest.raises(ValueError, match="named 'photometric'"):
        clash.validate()


def test_a_torn_log_resumes_the_missing_runs(python_study, tmp_path):
    log = (pathlib.Path(python_study.out_dir) / "runs.log").read_text().splitlines(keepends=True)
    (tmp_path / "study.json").write_text((pathlib.Path(python_study.out_dir) / "study.json").read_text())
    (tmp_path / "runs.log").write_text("".join(log[:3]) + log[3][:10])  # a header, two rows, a cut line
    r = histvs.run_compare(small_compare(), str(tmp_path))
    assert (r.ran, r.skipped) == (2, 2) and r.rows == python_study.rows


def test_sigint_lets_running_runs_finish_and_the_same_call_resumes(tmp_path):
    o = histvs.CompareOptions()
    o.draws, o.methods, o.max_iterations = 40, ["photometric"], 100

    def interrupt():
        # Once the runner has opened its log it holds SIGINT; before that,
        # the signal would be Python's KeyboardInterrupt.
        while not (tmp_path / "runs.log").exists():
            time.sleep(0.01)
        time.sleep(0.05)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt).start()
    first = histvs.run_compare(o, str(tmp_path), threads=1)
    assert first.interrupted and first.ran < 40 and len(first.rows) == first.ran
    again = histvs.run_compare(o, str(tmp_path), threads=1)
    assert not again.interrupted and again.skipped == first.ran and len(again.rows) == 40


def test_python_shards_merge_with_the_cli(python_study, cli, tmp_path):
    shards = []
    for k, shard in enumerate(["1/2", (2, 2)]):
        out = tmp_path / f"shard{k}"
        r = histvs.run_compare(small_compare(), str(out), shard=shard)
        assert len(r.rows) == 2
        shards.append(str(out))
    subprocess.run([cli, "study", "merge", "--no-plots", "--out", str(tmp_path / "merged"), *shards], check=True,
                   stdout=subprocess.DEVNULL)
    assert histvs.read_rows(str(tmp_path / "merged" / "results.csv")) == python_study.rows


def test_study_options_are_checked_with_the_cli_sentences(tmp_path):
    o = small_compare()
    o.draws = 0
    with pytest.raises(ValueError, match="--draws must be in 1..1000000"):
        histvs.run_compare(o, str(tmp_path))
    with pytest.raises(ValueError, match="--shard expects k/N"):
        histvs.run_compare(small_compare(), str(tmp_path), shard="3/2")
    d = histvs.DepthStudyOptions()
    d.modes = ["exact"]
    assert d.modes == ["exact"] and d.to_json()["modes"] == ["exact"]
    with pytest.raises(ValueError, match="depth mode"):
        d.modes = ["sideways"]
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    with pytest.raises(RuntimeError):
        histvs.run_compare(small_compare(), str(blocker / "out"))


def test_a_depth_study_runs_from_python(tmp_path):
    d = histvs.DepthStudyOptions()
    d.relief_ratios = [0.1]
    d.object_ratios = []
    d.draws = 1
    d.modes = ["constant"]
    d.features = ["photometric"]
    d.max_iterations = 60
    r = histvs.run_depth_study(d, str(tmp_path))
    assert r.ran == d.run_count() == 1
    assert r.rows[0]["depth_mode"] == "constant" and r.rows[0]["feature"] == "photometric"
    assert r.summary["methods"]["photometric/constant"]["draws"] == 1 and "relief-0.1" in r.summary["by_scene"]


def test_a_folder_has_one_writer_at_a_time(tmp_path):
    o = histvs.CompareOptions()
    o.draws, o.methods, o.max_iterations = 20, ["photometric"], 100
    first = {}
    t = threading.Thread(target=lambda: first.update(r=histvs.run_compare(o, str(tmp_path), threads=1)))
    t.start()
    while not (tmp_path / "runs.log").exists():
        time.sleep(0.01)
    with pytest.raises(RuntimeError, match=f"is in use by process {os.getpid()} on host"):
        histvs.run_compare(o, str(tmp_path), threads=1)
    t.join()
    assert first["r"].ran == 20


def test_runs_that_raise_are_failed_rows_and_the_study_goes_on(tmp_path, monkeypatch):
    # The default texture is a file that is no image: every run raises.
    (tmp_path / "images" / "Klimt").mkdir(parents=True)
    (tmp_path / "images" / "Klimt" / "Klimt.pgm").write_text("not an image")
    monkeypatch.setenv("VISP_INPUT_IMAGE_PATH", str(tmp_path / "images"))
    r = histvs.run_compare(small_compare(), str(tmp_path / "out"))
    assert r.failed == r.ran == 4 and not r.interrupted
    assert all(row["stop_reason"] == "error" and row["message"].startswith("Texture file") for row in r.rows)
    assert r.rows == histvs.read_rows(str(tmp_path / "out" / "results.csv"))
    assert r.summary["methods"]["photometric"]["draws"] == 2


def test_a_study_on_the_users_texture_and_camera_gives_the_cli_rows(cli, tmp_path):
    texture = tmp_path / "texture.png"
    subprocess.run([cli, "render", "--scene", str(pathlib.Path(__file__).resolve().parents[2] / "sim/scenes/relief.yaml"),
                    "--pose", "0,0,0.8,0,0,0", "--image-size", "200x150", "--out", str(tmp_path / "render")],
                   check=True, stdout=subprocess.DEVNULL)
    (tmp_path / "render" / "image.png").rename(texture)
    o = small_compare()
    o.overrides.texture = str(texture)
    o.overrides.camera = histvs.Camera(900, 900, 100, 75)
    o.overrides.width, o.overrides.height = 200, 150
    r = histvs.run_compare(o, str(tmp_path / "py"), threads=2)
    definition = json.loads((tmp_path / "py" / "study.json").read_text())
    assert definition["texture"] == str(texture) and definition["image_size"] == [200, 150]
    cli_compare(cli, tmp_path / "cli", "--texture", str(texture), "--camera", "900,900,100,75", "--image-size", "200x150")
    assert histvs.read_rows(str(tmp_path / "cli" / "results.csv")) == r.rows
    assert json.loads((tmp_path / "cli" / "study.json").read_text()) == definition


def test_look_at_draws_from_python_are_the_studys(tmp_path):
    o = histvs.CompareOptions()
    o.scenario = "look-at-plane"
    o.draws_kind = "look-at"
    o.max_roll_deg = 90
    o.draws = 2
    o.seed = 11
    o.methods = ["photometric"]
    o.max_iterations = 2
    result = histvs.run_compare(o, str(tmp_path / "look-at"), threads=1)
    for row in result.rows:
        a = histvs.draw_look_at(11, int(row["draw"]), 0.6, 1.0, 90)
        assert abs(float(row["roll_deg"]) - a.roll_deg) < 1e-6
        assert abs(float(row["start_y_m"]) - a.position_m[1]) < 1e-8
        assert abs(float(row["tz_m"]) - histvs.look_at_offset(a, 0.6)[2]) < 1e-8
    o.draws_kind = "ball"
    with pytest.raises(ValueError, match="--max-roll"):
        o.validate()


def test_the_roll_estimates_script_reads_every_estimator(tmp_path):
    """scripts/roll_estimates.py (docs/basin.md) on two look-at draws: one
    line per estimator, errors within [0, 180] deg and counts that only grow
    with the tolerance."""
    import sys

    from conftest import ROOT

    out = subprocess.run([sys.executable, str(ROOT / "scripts" / "roll_estimates.py"), "--draws", "2",
                          "--max-roll", "90"], capture_output=True, text=True, timeout=120,
                         env={**os.environ, "PYTHONPATH": os.path.dirname(os.path.dirname(histvs.__file__))})
    assert out.returncode == 0, out.stderr
    lines = {line.split()[0]: line.split()[1:] for line in out.stdout.splitlines()[2:]}
    assert set(lines) == {"global", "sectors", "search"}
    for median, *counts in lines.values():
        assert 0 <= float(median) <= 180
        assert [int(c) for c in counts] == sorted(int(c) for c in counts) and int(counts[-1]) <= 2


def test_the_ring_probe_jacobian_is_the_finite_difference_and_a_roll_changes_nothing():
    """scripts/ring_probe.py (docs/basin.md): the rings' kernel-form Jacobian
    points where central differences of re-rendered images do (1 cm and
    0.01 rad steps), and a roll about the optical axis leaves the rings'
    histograms as they are."""
    import sys

    import numpy as np

    from conftest import ROOT

    sys.path.insert(0, str(ROOT / "scripts"))
    import ring_probe

    s = histvs.scenario("look-at-plane")
    r = histvs.make_renderer(s.scene)
    rings = ring_probe.Rings(r.camera, r.width, r.height, 5, 16)
    wMc = histvs.compose(histvs.inverse(s.scene.desired_pose),
                         histvs.pose_from_vector([0.03, -0.02, 0.05, 0.05, -0.03, 0.0]))
    at = lambda v: rings.compute(r.render(histvs.inverse(histvs.compose(wMc, histvs.exp_se3(v))))[0],
                                 s.scene.distance_m)[0]
    h, J = rings.compute(r.render(histvs.inverse(wMc))[0], s.scene.distance_m)
    changes = []
    for c, least in enumerate([0.98, 0.98, 0.85, 0.98, 0.98, None]):
        v = np.zeros(6)
        v[c] = 0.01
        fd = (at(v) - at(-v)) / 0.02
        changes.append(np.linalg.norm(fd))
        if least is not None:
            assert fd @ J[:, c] / (np.linalg.norm(fd) * np.linalg.norm(J[:, c])) > least, c
    assert np.abs(J[:, 5]).max() < 1e-9
    # What a roll changes is the resampling of the pixels: a tenth of what the
    # typical other motion of the same size does.
    assert changes[5] < 0.1 * np.median(changes[:5])
