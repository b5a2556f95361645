"""The page of `loom serve` in a real browser, headless Chromium (Debian's `chromium`)
driven over the DevTools protocol on a pipe: loaded with ?pattern=twill:2/1 the page
chooses that pattern as its control would; once its preview has samples, the screenshot's
picture differs from the page's background and from the plain weave's, and the page drew
the twill's draft."""

import base64
import json
import os
import shutil
import subprocess
import time

import numpy as np
import pytest

import loom
from serve_support import Served

BACKGROUND = np.array([0x20, 0x21, 0x24]) / 255  # page.css: the body's background


class Browser:
    """Chromium with --remote-debugging-pipe: commands on its fd 3, replies on fd 4."""

    def __init__(self, profile):
        chromium = shutil.which("chromium")
        assert chromium, "chromium is missing: scripts/setup.sh installs it"
        to_browser, self.commands = os.pipe()
        self.replies, from_browser = os.pipe()

        def fds():
            # Both copied first: either may already sit on 3 or 4.
            a, b = os.dup(to_browser), os.dup(from_browser)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.proc = subprocess.Popen(
            [chromium, "--headless", "--no-sandbox", "--disable-gpu",
             "--remote-debugging-pipe", f"--user-data-dir={profile}",
             "--window-size=1000,700", "about:blank"],
            preexec_fn=fds, close_fds=False,  # closing would take 3 and 4 too
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_browser)
        os.close(from_browser)
        self.buffer, self.next_id, self.session = b"", 0, None
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=target,
                                 flatten=True)["sessionId"]

    def call(self, method, **params):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params}
        if self.session and not method.startswith("Target."):
            message["sessionId"] = self.session
        os.write(self.commands, json.dumps(message).encode() + b"\0")
        while True:
            while b"\0" not in self.buffer:
                chunk = os.read(self.replies, 1 << 20)
                assert chunk, "chromium closed its pipe"
                self.buffer += chunk
            text, self.buffer = self.buffer.split(b"\0", 1)
            reply = json.loads(text)
            if reply.get("id") == self.next_id:
                assert "error" not in reply, reply
                return reply["result"]

    def evaluate(self, expression):
        return self.call("Runtime.evaluate", expression=expression,
                         returnByValue=True)["result"].get("value")

    def close(self):
        try:
            self.call("Browser.close")
        except AssertionError:
            pass
        self.proc.wait(timeout=30)
        os.close(self.commands)
        os.close(self.replies)


@pytest.fixture(scope="module")
def served():
    s = Served()
    yield s
    assert s.stop()[0] == 0


def screenshot(served, tmp_path, name, query, pattern):
    """The page at ?query once it shows `pattern` with 8 samples per pixel."""
    browser = Browser(tmp_path / f"profile-{name}")
    try:
        browser.call("Page.navigate", url=f"{served.url}/?{query}")
        deadline = time.time() + 120
        while time.time() < deadline:
            state = browser.evaluate("[document.body.dataset.pattern,"
                                     " Number(document.body.dataset.samples || 0)]")
            if state and state[0] == pattern and state[1] >= 8:
                break
            time.sleep(0.25)
        else:
            raise AssertionError(f"the page never showed {pattern}: {state}")
        png = base64.b64decode(browser.call("Page.captureScreenshot", format="png")["data"])
    finally:
        browser.close()
    (tmp_path / f"{name}.png").write_bytes(png)
    return loom._loom.read_image(str(tmp_path / f"{name}.png"))


def srgb(image):
    """read_image's linear values back to the page's sRGB."""
    return np.where(image <= 0.0031308, 12.92 * image,
                    1.055 * np.power(np.maximum(image, 0), 1 / 2.4) - 0.055)


def test_the_page_shows_the_chosen_pattern(served, tmp_path):
    twill = srgb(screenshot(served, tmp_path, "twill", "session=b1&pattern=twill:2/1&res=128",
                            "twill:2/1"))
    plain = srgb(screenshot(served, tmp_path, "plain", "session=b2&pattern=plain&res=128",
                            "plain"))
    # The picture: right of the 300 px wide controls, below the header.
    picture = (slice(60, 620), slice(340, 900))
    pic = twill[picture]
    assert np.abs(pic - BACKGROUND).max(axis=2).mean() > 0.05, "no cloth on the page"
    assert pic.std() > 0.03
    assert np.abs(twill[picture] - plain[picture]).mean() > 0.005, "the cloth did not change"
    # The draft's canvas (left, under the pattern's controls): twill's 3 x 3 grid, not
    # plain's 2 x 2.
    canvas = (slice(145, 315), slice(25, 195))
    assert np.abs(twill[canvas] - plain[canvas]).mean() > 0.05
