"""Shared set-up of the Python suite: the histvs package comes from
PYTHONPATH (the build tree's python/ folder, or an install prefix), the CLI
from HISTVS_CLI (default: build/release/bin/histvs)."""

import importlib.util
import os
import pathlib

import numpy as np
import pytest

import histvs

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    path = pathlib.Path(os.environ.get("HISTVS_CLI", ROOT / "build" / "release" / "bin" / "histvs"))
    if not path.exists():
        pytest.skip(f"no histvs program at {path} (set HISTVS_CLI)")
    return str(path)


@pytest.fixture(scope="session")
def paper6dof():
    return histvs.scenario("paper-6dof")


@pytest.fixture(scope="session")
def views(paper6dof):
    """The desired and initial views of paper-6dof: image and depth each."""
    s = paper6dof
    r = histvs.make_renderer(s.scene)
    cMo = histvs.compose(histvs.inverse(histvs.pose_from_vector(s.init)), s.scene.desired_pose)
    desired, desired_depth = r.render(s.scene.desired_pose)
    current, current_depth = r.render(cMo)
    return {"desired": desired, "desired_depth": desired_depth, "current": current, "current_depth": current_depth}


def padded(a, pad_rows=3, pad_cols=5):
    """The same pixels as a view into a larger array: rows further apart
    than the width, the first pixel not at the buffer's start."""
    h, w = a.shape
    big = np.zeros((h + 2 * pad_rows, w + 2 * pad_cols), dtype=a.dtype)
    big[pad_rows:pad_rows + h, pad_cols:pad_cols + w] = a
    view = big[pad_rows:pad_rows + h, pad_cols:pad_cols + w]
    assert not view.flags["C_CONTIGUOUS"] and np.shares_memory(view, big)
    return view


def load_example(name):
    """A script of examples/python as a module (its main() not run)."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / "python" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
