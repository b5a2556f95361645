"""`loom serve` over HTTP, against a server started on a free port: the page, the default
cloth, settings per session, uploads through the validated readers, bad and oversized
requests answered with one line while the server goes on, 20 clients at once, and Ctrl-C
stopping it cleanly."""

import json
import threading

import numpy as np
import pytest

import loom
from conftest import REPO
from serve_support import Served


@pytest.fixture(scope="module")
def served():
    s = Served()
    yield s
    code, err = s.stop()
    assert code == 0, err
    assert "loom serve: stopped" in err


def json_of(reply):
    status, kind, body = reply
    assert kind.startswith("application/json"), (status, body[:200])
    return status, json.loads(body)


def image_of(served, path, tmp_path, name="x.png"):
    status, kind, body = served.request(path)
    assert status == 200 and kind == "image/png", (status, body[:200])
    (tmp_path / name).write_bytes(body)
    return loom._loom.read_image(str(tmp_path / name))


def settle(served, session, samples=1):
    """The session's status once its image has at least `samples` samples."""
    for _ in range(60):
        status, s = json_of(served.request(f"/status?session={session}&after={samples - 1}"))
        assert status == 200 and s["error"] is None, s
        if s["samples"] >= samples:
            return s
    raise AssertionError(f"no image in session {session}: {s}")


def test_the_page_and_its_files(served):
    status, kind, body = served.request("/")
    assert status == 200 and kind.startswith("text/html")
    assert b"<title>Loom" in body and b'src="/page.js"' in body
    for path, kind_wanted in (("/page.js", "text/javascript"), ("/page.css", "text/css")):
        status, kind, _ = served.request(path)
        assert status == 200 and kind.startswith(kind_wanted)


def test_the_default_cloth_renders_from_the_start(served, tmp_path):
    image = image_of(served, "/preview.png", tmp_path)
    assert image.shape == (384, 384, 3)
    assert image.std() > 0.02  # a cloth on a dark ground, not a flat fill
    status, s = json_of(served.request("/status"))
    assert s["samples"] >= 1 and s["settings"]["pattern"] == "plain"
    status, kind, exr = served.request("/preview.exr")
    assert status == 200 and exr[:4] == b"\x76\x2f\x31\x01"  # OpenEXR's magic number
    top = image_of(served, "/patch.png", tmp_path, "top.png")
    assert top.shape[1] == 512 and top.std() > 0.05


def test_settings_change_the_cloth_and_sessions_keep_their_own(served, tmp_path):
    for session, pattern in (("twill", "twill:2/1"), ("plain", "plain")):
        status, s = json_of(served.request(f"/settings?session={session}", json.dumps(
            {"pattern": pattern, "res": 64, "density": 8}).encode()))
        assert status == 200 and s["settings"]["pattern"] == pattern
    twill = settle(served, "twill", 4)
    plain = settle(served, "plain", 4)
    assert twill["settings"]["pattern"] == "twill:2/1"
    assert plain["settings"]["pattern"] == "plain"
    assert twill["draft"] == {"ends": 3, "picks": 3, "warp_over": "110011101"}
    assert plain["draft"]["warp_over"] == "1001"
    a = image_of(served, "/preview.png?session=twill", tmp_path, "a.png")
    b = image_of(served, "/preview.png?session=plain", tmp_path, "b.png")
    assert a.shape == b.shape == (64, 64, 3)
    assert np.abs(a - b).mean() > 0.005
    # The default session kept its own settings.
    _, s = json_of(served.request("/status"))
    assert s["settings"]["pattern"] == "plain" and s["settings"]["res"] == 384


@pytest.mark.parametrize("body, words", [
    (b'{"pattern": "twill:0/1"}', "twill:0/1"),
    (b'{"density": -3}', "'density'"),
    (b'{"colour": 1}', "unknown setting 'colour'"),
    (b'{"warp_tint": [1, 0, 1]}', "warp_tint"),
    (b'{"pattern": "wif:../../etc/passwd"}', "no uploaded draft"),
    (b'{"warp": "/etc/passwd"}', "no thread '/etc/passwd'"),
    (b"not json", "not JSON"),
])
def test_a_bad_setting_gets_one_line_and_the_server_goes_on(served, body, words):
    status, reply = json_of(served.request("/settings?session=bad", body))
    assert status == 400 and words in reply["error"] and "\n" not in reply["error"]
    assert served.request("/status")[0] == 200


def test_uploads_go_through_the_readers(served):
    wif = (REPO / "scenes" / "twill_2_2.wif").read_bytes()
    status, u = json_of(served.request("/upload?kind=wif&name=my%20twill.wif", wif))
    assert status == 200 and u["name"] == "my twill.wif" and u["id"].startswith("wif:")
    status, s = json_of(served.request("/settings?session=up", json.dumps(
        {"pattern": u["id"], "res": 32}).encode()))
    assert status == 200 and s["settings"]["pattern"] == u["id"]
    assert {"id": u["id"], "name": "my twill.wif"} in s["drafts"]
    thread = (REPO / "scenes" / "thread_sim3d.json").read_bytes()
    status, t = json_of(served.request("/upload?kind=thread&name=t.json", thread))
    assert status == 200
    status, s = json_of(served.request("/settings?session=up", json.dumps(
        {"warp": t["id"]}).encode()))
    assert status == 200 and s["settings"]["warp"] == t["id"]


@pytest.mark.parametrize("kind, body, words", [
    ("wif", b"this is not a WIF file\n", "bad.wif"),
    ("wif", b"[WIF]\nVersion=1.1\n[THREADING]\n1=x\n", "bad.wif"),
    ("thread", b'{"schema": "loom.thread/1", "model": "thread", "eta": 9}', "bad.wif"),
    ("exe", b"MZ", "kind"),
])
def test_a_bad_upload_gets_one_line_naming_it(served, kind, body, words):
    status, reply = json_of(served.request(f"/upload?kind={kind}&name=bad.wif", body))
    assert status == 400 and words in reply["error"], reply
    assert "loom-serve-" not in reply["error"]  # the server's own file stays unnamed
    assert served.request("/status")[0] == 200


def test_an_oversized_upload_is_refused(served):
    status, reply = json_of(served.request("/upload?kind=wif&name=big.wif",
                                           b"x" * (5 << 20)))
    assert status == 413 and "MB" in reply["error"]
    assert served.request("/status")[0] == 200


def test_sessions_and_pages_that_do_not_exist(served):
    assert json_of(served.request("/status?session=no-such-tab"))[0] == 404
    assert json_of(served.request("/status?session=../../x"))[0] == 400
    assert served.request("/../etc/passwd")[0] == 404


def rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        return next(int(l.split()[1]) for l in f if l.startswith("VmRSS:"))


def test_twenty_clients_at_once(served):
    before = rss_kb(served.proc.pid)
    failures = []

    def client(k):
        paths = ["/status", "/", "/preview.png", f"/status?session=c{k % 4}", "/page.js"]
        if k % 4 == 0:
            served.request(f"/settings?session=c{k % 4}",
                           json.dumps({"res": 32, "density": 10}).encode())
        for i in range(10):
            status, _, _ = served.request(paths[i % len(paths)])
            if status not in (200, 404):  # c1..c3 may not exist yet: 404, not a failure
                failures.append((k, i, status))

    threads = [threading.Thread(target=client, args=(k,)) for k in range(20)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not failures
    assert rss_kb(served.proc.pid) - before < 300_000  # bounded: < 300 MB more


def test_the_flat_view_and_the_light_change_the_picture(served, tmp_path):
    images = {}
    for session, settings in (("round", {}), ("flat", {"view": "flat"}),
                              ("turned", {"light_turn": 60})):
        body = json.dumps(dict(settings, res=48, density=8)).encode()
        assert json_of(served.request(f"/settings?session={session}", body))[0] == 200
        settle(served, session, 8)
        images[session] = image_of(served, f"/preview.png?session={session}", tmp_path,
                                   f"{session}.png")
    # The flat swatch fills the frame's middle column where the cylinder curves away.
    assert np.abs(images["flat"] - images["round"]).mean() > 0.01
    assert np.abs(images["turned"] - images["round"]).mean() > 0.005
