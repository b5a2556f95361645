"""loom's functions against the loom executable: the same arguments and seed give the
same values, bad arguments the CLI's error message as loom.Error."""

import json
import threading
import time

import numpy as np
import pytest

import loom
from conftest import REPO, error_text
from loom._convert import read_document


def assert_same_document(a, b, path="doc"):
    """Equal documents: the same keys, lists and arrays equal value for value."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), path
        for k in a:
            assert_same_document(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.shape == b.shape, path
        assert np.array_equal(a, b, equal_nan=True), path
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same_document(x, y, f"{path}[{i}]")
    else:
        assert a == b, path


def without_times(doc):
    """A document without its wall-clock fields (they differ from run to run)."""
    if isinstance(doc, dict):
        return {k: without_times(v) for k, v in doc.items()
                if "seconds" not in k and k != "time"}
    if isinstance(doc, list):
        return [without_times(v) for v in doc]
    return doc


def test_the_readme_example_works():
    r = loom.sim2d(fibers="single", sigma_a=[0, 0.05], rays=100000, seed=3, quiet=True)
    assert r["results"][0]["intensity"].shape == (360,)


def test_sim2d_equals_the_cli(cli, tmp_path):
    out = tmp_path / "cli.json"
    args = dict(fibers="random", fiber_radius=[1, 2], configs=3, rays=20000,
                sigma_a=[0, 0.1], theta_i=[0, 30], bins=90, seed=7)
    assert cli("sim2d", "--fibers", "random", "--fiber-radius", "1,2", "--configs", 3,
               "--rays", 20000, "--sigma-a", "0,0.1", "--theta-i", "0,30", "--bins", 90,
               "--seed", 7, "-q", "--out", out).code == 0
    py = loom.sim2d(quiet=True, **args)
    assert_same_document(py, read_document(out))
    assert py["results"][0]["intensity"].dtype == np.float64
    # Another seed, other values: the comparison can fail.
    other = loom.sim2d(quiet=True, **dict(args, seed=8))
    assert not np.array_equal(other["results"][0]["intensity"],
                              py["results"][0]["intensity"])


def test_furnace_equals_the_cli_and_the_models_own_estimate(cli, tmp_path):
    out = tmp_path / "cli.json"
    assert cli("furnace", "--beta-m", 0.4, "--sigma-a", "0.2,0.5,1", "--theta-o", 30,
               "--samples", 200000, "--seed", 3, "--out", out).code == 0
    py = loom.furnace(beta_m=0.4, sigma_a=[0.2, 0.5, 1], theta_o=30, samples=200000,
                      seed=3)
    assert_same_document(py, read_document(out))
    # The same fiber's albedo estimated here from its eval: within the errors.
    model = loom.ChiangBcsdf(beta_m=0.4, sigma_a=[0.2, 0.5, 1], tilt_deg=2)
    rng = np.random.default_rng(1)
    n = 400_000
    wi = rng.normal(size=(n, 3))
    wi /= np.linalg.norm(wi, axis=1, keepdims=True)
    theta = np.radians(30)
    f = model.eval(rng.uniform(-1, 1, n), [np.sin(theta), np.cos(theta), 0], wi) * 4 * np.pi
    error = np.hypot(f.std(axis=0) / np.sqrt(n), py["stderr"])
    assert np.all(np.abs(f.mean(axis=0) - py["albedo"]) < 4 * error + 1e-3)


def test_sim3d_equals_the_cli(cli, tmp_path):
    out = tmp_path / "cli.json"
    assert cli("sim3d", "--fibers", "random", "--fiber-radius", 2, "--configs", 2,
               "--rays", 20000, "--roughness", 0.2, "--theta-bins", 18, "--bins", 36,
               "--seed", 4, "-q", "--out", out).code == 0
    py = loom.sim3d(fibers="random", fiber_radius=2, configs=2, rays=20000, roughness=0.2,
                    theta_bins=18, bins=36, seed=4, quiet=True)
    assert_same_document(py, read_document(out))


def test_fit_equals_the_cli_and_takes_a_result_dict(cli, tmp_path):
    run = loom.sim2d(fibers="single", sigma_a=0.05, rays=50000, bins=90, seed=2, quiet=True)
    target = tmp_path / "target.json"
    target.write_text(json.dumps(json.loads(json.dumps(run, default=lambda a: a.tolist()))))
    out = tmp_path / "cli.json"
    assert cli("fit", "--target", target, "--restarts", 1, "--iterations", 150,
               "--heights", 100, "--seed", 1, "-q", "--out", out).code == 0
    py = loom.fit(run, restarts=1, iterations=150, heights=100, seed=1, quiet=True)
    cli_doc = read_document(out)
    cli_doc["thread"] = read_document(tmp_path / "cli.thread.json")
    # The documents name their target file, which differs; the rest is equal.
    for doc in (py, cli_doc):
        doc.pop("target", None)
        doc["thread"]["source"].pop("fit", None)
        doc["thread"]["source"].pop("target", None)
    assert_same_document(without_times(py), without_times(cli_doc))
    assert py["thread"]["schema"] == "loom.thread/1"


def test_weave_equals_the_cli(cli, tmp_path):
    out = tmp_path / "cli.json"
    assert cli("weave", "--pattern", "twill:2/1", "--nodes-per-crossing", 4,
               "--iterations", 40, "-q", "--out", out).code == 0
    py = loom.weave("twill:2/1", nodes_per_crossing=4, iterations=40, quiet=True)
    assert_same_document(without_times(py), without_times(read_document(out)))
    yarn = py["yarns"][0]
    assert yarn["centerline"].ndim == 2 and yarn["centerline"].shape[1] == 3


def test_render_equals_the_cli(cli, tmp_path):
    scene = REPO / "scenes" / "hairball.xml"
    out = tmp_path / "cli.exr"
    assert cli("render", scene, "-D", "res=24", "-D", "spp=4", "--seed", 3, "-q", "--out",
               out).code == 0
    image = loom.render(scene, seed=3, defines={"res": 24, "spp": 4}, quiet=True)
    assert image.dtype == np.float32 and image.shape == (24, 24, 3)
    assert np.array_equal(image, loom._loom.read_image(str(out)))
    # The sky (radiance 1) in the corners, the brown fibers darker in the middle.
    assert np.allclose(image[0, 0], 1) and image[12, 12].mean() < 0.9
    # Another seed, other noise: the comparison can fail.
    other = loom.render(scene, seed=4, defines={"res": 24, "spp": 4}, quiet=True)
    assert not np.array_equal(other, image)


@pytest.fixture(scope="module")
def small_capture(tmp_path_factory):
    """A synthetic capture of 32-pixel photos (loom predict --synthesize)."""
    directory = tmp_path_factory.mktemp("capture")
    doc = loom.predict(synthesize=directory, photo_size=32, quiet=True)
    assert doc["schema"] == "loom.capture/1"
    return directory / "capture.json"


def test_predict_synthesizes_the_clis_capture(cli, tmp_path, small_capture):
    assert cli("predict", "--synthesize", tmp_path, "--photo-size", 32, "-q").code == 0
    for name in ("front.exr", "backlit.exr", "side-oblique.exr"):
        assert np.array_equal(loom._loom.read_image(str(small_capture.parent / name)),
                              loom._loom.read_image(str(tmp_path / name)))


def test_invert_equals_the_cli(cli, tmp_path, small_capture):
    out = tmp_path / "cli.json"
    flags = dict(model="thread", iterations=3, refinements=1, scatterings=2, seed=5)
    assert cli("invert", small_capture, "--model", "thread", "--iterations", 3,
               "--refinements", 1, "--scatterings", 2, "--seed", 5, "-q", "--out",
               out).code == 0
    py = loom.invert(small_capture, quiet=True, **flags)
    assert py["schema"] == "loom.thread/1"
    assert_same_document(without_times(py), without_times(read_document(out)))


@pytest.mark.parametrize("call, args", [
    (lambda: loom.sim2d(rays=-1), ["sim2d", "--rays", "-1"]),
    (lambda: loom.sim2d(bins=1), ["sim2d", "--bins", "1"]),
    (lambda: loom.sim2d(sigma_a=[0, float("nan")]), ["sim2d", "--sigma-a", "0,nan"]),
    (lambda: loom.sim2d(fibers="/no/such/circles.txt"),
     ["sim2d", "--fibers", "/no/such/circles.txt"]),
    (lambda: loom.weave("twill:0/1"), ["weave", "--pattern", "twill:0/1"]),
    (lambda: loom.render("/no/such/scene.xml"),
     ["render", "/no/such/scene.xml", "--out", "/tmp/never.exr"]),
    (lambda: loom.fit("/no/such/run.json"), ["fit", "--target", "/no/such/run.json"]),
])
def test_bad_arguments_raise_the_clis_error(cli, call, args):
    run = cli(*args)
    assert run.code == 2
    with pytest.raises(loom.Error) as e:
        call()
    assert isinstance(e.value, ValueError)
    assert str(e.value) == error_text(run)


def test_an_unknown_keyword_is_an_error():
    with pytest.raises(loom.Error, match="--no-such-flag"):
        loom.sim2d(no_such_flag=1)
    with pytest.raises(loom.Error, match="dict"):
        loom.sim2d(sigma_a={"a": 1})


def test_progress_reaches_the_total_and_the_gil_is_released():
    calls = []
    ticks = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    before = ticks[0]
    try:
        loom.sim2d(fibers="random", fiber_radius=[1, 2], configs=4, rays=200000, quiet=True,
                   progress=lambda label, done, total: calls.append((label, done, total)))
    finally:
        stop.set()
        counter.join()
    assert calls and all(label == "sim2d" for label, _, _ in calls)
    assert calls[-1][1] == calls[-1][2]
    assert all(0 <= done <= total for _, done, total in calls)
    # Python ran beside the simulation (the GIL was released).
    assert ticks[0] - before > 20


def test_a_raising_progress_callback_stops_the_run():
    class Stop(Exception):
        pass

    def stop(label, done, total):
        raise Stop()

    started = time.time()
    with pytest.raises(Stop):
        loom.sim2d(fibers="random", fiber_radius=[0.5, 1, 2], configs=50, rays=1000000,
                   quiet=True, progress=stop)
    assert time.time() - started < 30  # the full run takes minutes


def test_help_is_the_clis():
    assert "--sigma-a" in loom.help("sim2d")
    assert "sim3d" in loom.help()


INTERRUPTED_RUN = """
import os, signal, sys
import loom

sent = []


def progress(label, done, total):
    if not sent and done > 0:
        sent.append(True)
        os.kill(os.getpid(), signal.SIGINT)


try:
    loom.sim2d(fibers="random", fiber_radius=[2, 3, 4], configs=400, rays=200000,
               out=sys.argv[1], progress=progress, quiet=True)
    print("finished")
except loom.Interrupted as e:
    print("interrupted", e.result["complete"], len(e.result["results"]))
"""


def test_ctrl_c_raises_keyboard_interrupt_after_writing_the_finished_work(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "partial.json"
    started = time.time()
    proc = subprocess.run([sys.executable, "-c", INTERRUPTED_RUN, str(out)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    words = proc.stdout.split()
    assert words[:2] == ["interrupted", "False"], proc.stdout + proc.stderr
    assert time.time() - started < 60  # uninterrupted, the run takes many minutes
    # What the CLI keeps of an interrupted run: the file, marked incomplete.
    assert json.loads(out.read_text())["complete"] is False
