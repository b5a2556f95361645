"""loom.ChiangBcsdf and loom.ThreadBcsdf: the values the C++ tests assert (white furnaces),
sampling that matches evaluation, arrays that broadcast, files that round-trip, and bad
input as loom.Error."""

import numpy as np
import pytest

import loom
from conftest import REPO


def uniform_directions(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def furnace(model, wo, n, rng):
    """The directional albedo at wo: the mean over h and over uniform wi of eval / p(wi),
    with its standard error."""
    h = rng.uniform(-1, 1, n)
    wi = uniform_directions(rng, n)
    f = model.eval(h, np.broadcast_to(wo, (n, 3)), wi).mean(axis=1) * 4 * np.pi
    return f.mean(), f.std() / np.sqrt(n)


def test_chiangs_white_furnace_is_one():
    # The C++ test Chiang.WhiteFurnaceUniform: without absorption, 1 within 5 %.
    rng = np.random.default_rng(5)
    for beta_m, beta_n in ((0.3, 0.3), (0.6, 0.9), (0.9, 0.5)):
        model = loom.ChiangBcsdf(beta_m=beta_m, beta_n=beta_n)
        wo = uniform_directions(rng, 1)[0]
        albedo, error = furnace(model, wo, 400_000, rng)
        assert abs(albedo - 1) < max(0.05, 4 * error), (beta_m, beta_n, albedo, error)


def test_the_threads_white_furnace_is_the_lambda_sum():
    # The C++ test Thread.WhiteFurnaceGivesTheLambdaSum: the sum of the scale factors.
    rng = np.random.default_rng(6)
    for lam in ((0.2, 0.6, 0.2), (0.1, 0.5, 0.25), (0.3, 0.15, 0.1)):
        model = loom.ThreadBcsdf(alpha=(0.5, 0.4, 0.6), beta=(0.5, 0.7, 0.4), scale=lam)
        theta = np.radians(35)
        wo = np.array([np.sin(theta), np.cos(theta), 0.0])
        albedo, error = furnace(model, wo, 400_000, rng)
        assert abs(albedo - sum(lam)) < 4 * error + 1e-3, (lam, albedo, error)


@pytest.mark.parametrize("model", [
    loom.ChiangBcsdf(sigma_a=(0.3, 0.1, 0.05), beta_m=0.4, beta_n=0.5),
    loom.ThreadBcsdf(sigma_a=(0.2, 0.4, 0.6), alpha=(0.3, 0.2, 0.4), beta=(0.4, 0.6, 0.3),
                     tilt_deg=3),
])
def test_samples_carry_the_eval_and_pdf_of_their_direction(model):
    rng = np.random.default_rng(7)
    n = 2000
    h = rng.uniform(-1, 1, n)
    wo = uniform_directions(rng, n)
    s = model.sample(h, wo, rng.uniform(size=n), rng.uniform(size=(n, 2)))
    ok = s["valid"]
    assert ok.mean() > 0.99
    assert np.allclose(s["value"][ok], model.eval(h[ok], wo[ok], s["wi"][ok]),
                       rtol=1e-4, atol=1e-6)
    assert np.allclose(s["pdf"][ok], model.pdf(h[ok], wo[ok], s["wi"][ok]), rtol=1e-4)
    assert np.allclose(np.linalg.norm(s["wi"][ok], axis=1), 1, atol=1e-5)
    assert set(np.unique(s["lobe"][ok])) <= {0, 1, 2, 3}


def test_sampling_follows_the_pdf():
    # The pdf integrates to one over the sphere, and the sampled directions' histogram in
    # the longitudinal angle matches the pdf's.
    rng = np.random.default_rng(8)
    model = loom.ThreadBcsdf(alpha=(0.3, 0.4, 0.5), beta=(0.5, 0.5, 0.5))
    wo = np.array([0.5, np.sqrt(0.75), 0.0])
    n = 400_000
    wi = uniform_directions(rng, n)
    p = model.pdf(0.3, wo, wi)
    assert abs(p.mean() * 4 * np.pi - 1) < 0.02
    s = model.sample(np.full(n, 0.3), wo, rng.uniform(size=n), rng.uniform(size=(n, 2)))
    edges = np.linspace(-1, 1, 21)
    sampled = np.histogram(s["wi"][s["valid"], 0], edges)[0] / n
    expected = np.histogram(wi[:, 0], edges, weights=p * 4 * np.pi)[0] / n
    assert np.abs(sampled - expected).max() < 0.01


def test_arrays_broadcast_and_match_single_evaluations():
    model = loom.ChiangBcsdf(sigma_a=0.2)
    rng = np.random.default_rng(9)
    wo = uniform_directions(rng, 1)[0]
    wi = uniform_directions(rng, 5)
    h = np.linspace(-0.9, 0.9, 4)[:, None]  # (4, 1) against (5, 3): shape (4, 5)
    f = model.eval(h, wo, wi)
    assert f.shape == (4, 5, 3)
    for i in range(4):
        for j in range(5):
            assert np.array_equal(f[i, j], model.eval(h[i, 0], wo, wi[j]))
    assert model.pdf(h, wo, wi).shape == (4, 5)
    assert model.eval(0.0, wo, wi[0]).shape == (3,)


def test_parameters_round_trip_through_a_file(tmp_path):
    t = loom.ThreadBcsdf(sigma_a=(0.1, 0.2, 0.3), alpha=0.25, beta=(0.3, 0.5, 0.7),
                         tilt_deg=-2, scale={"form": "eq5", "r0a": 0.1, "r0b": -0.05,
                                             "r0c": 0.2, "r1a": 0.6, "r2a": 1.0,
                                             "r2b": 5.0, "r2c": 0.01})
    t.save(tmp_path / "t.json")
    back = loom.read_fiber(tmp_path / "t.json")
    assert isinstance(back, loom.ThreadBcsdf) and back.params == t.params
    c = loom.ChiangBcsdf(beta_m=0.2)
    c.save(tmp_path / "c.json")
    assert isinstance(loom.read_fiber(tmp_path / "c.json"), loom.ChiangBcsdf)
    with pytest.raises(loom.Error, match="not a thread"):
        loom.ThreadBcsdf.from_file(tmp_path / "c.json")
    shipped = loom.ThreadBcsdf.from_file(REPO / "scenes" / "thread_sim3d.json")
    assert shipped.params["scale"]["form"] == "constant"


def test_bad_parameters_and_inputs_raise_loom_error():
    with pytest.raises(loom.Error, match="beta_m"):
        loom.ChiangBcsdf(beta_m=5)
    with pytest.raises(loom.Error, match="alpha"):
        loom.ThreadBcsdf(alpha=(0.3, 0.3, 0.0))
    with pytest.raises(loom.Error, match="sigma_a"):
        loom.ThreadBcsdf(sigma_a=float("nan"))
    model = loom.ChiangBcsdf()
    wo = np.array([0.0, 1.0, 0.0])
    with pytest.raises(loom.Error, match="h\\[0\\]"):
        model.eval(1.5, wo, wo)
    with pytest.raises(loom.Error, match="unit vector"):
        model.eval(0.0, wo, 2 * wo)
    with pytest.raises(loom.Error, match="axis of 3"):
        model.eval(0.0, wo, [1.0, 0.0])
    with pytest.raises(loom.Error, match="uc"):
        model.sample(0.0, wo, 1.0, [0.5, 0.5])
    with pytest.raises(loom.Error, match="No such file|cannot|not"):
        loom.read_fiber("/no/such/thread.json")
