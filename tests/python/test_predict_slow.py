"""loom.predict end to end against `loom predict` (minutes: the inversion runs at its
default length), on a small synthetic capture and a small render."""

import numpy as np
import pytest

import loom
from loom._convert import read_document
from test_commands import assert_same_document, without_times


@pytest.mark.slow
def test_predict_equals_the_cli(cli, tmp_path):
    capture = tmp_path / "capture"
    loom.predict(synthesize=capture, photo_size=32, quiet=True)
    flags = ["--pattern", "twill:2/1", "--res", 48, "--spp", 4, "--model", "thread"]
    assert cli("predict", capture / "capture.json", "--out", tmp_path / "cli", "-q",
               *flags).code == 0
    py = loom.predict(capture / "capture.json", out=tmp_path / "py", pattern="twill:2/1",
                      res=48, spp=4, model="thread", quiet=True)
    assert py["image"].shape == (48, 48, 3)
    assert np.array_equal(py["image"],
                          loom._loom.read_image(str(tmp_path / "cli" / "cloth.exr")))
    cli_report = read_document(tmp_path / "cli" / "report.json")

    def paths_dropped(doc):
        # The two reports name their own output directories; the rest is equal.
        if isinstance(doc, dict):
            return {k: paths_dropped(v) for k, v in doc.items()
                    if not (isinstance(v, str) and ("/cli" in v or "/py" in v))}
        if isinstance(doc, list):
            return [paths_dropped(v) for v in doc]
        return doc

    py.pop("image")
    assert_same_document(paths_dropped(without_times(py)),
                         paths_dropped(without_times(cli_report)))
