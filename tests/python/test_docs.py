"""docs/python.md runs as written: its python blocks in order (the Fig. 4 example writes
fig4.png) and the one-line check of its sh block."""

import os
import re
import shlex
import subprocess
import sys


import loom
from conftest import REPO

PAGE = REPO / "docs" / "python.md"


def blocks(kind):
    return re.findall(rf"```{kind}\n(.*?)```", PAGE.read_text(encoding="utf-8"), re.S)


def test_the_python_blocks_run_and_draw_fig4(tmp_path):
    code = "\n".join(blocks("python"))
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert "loom.ThreadBcsdf(" in proc.stdout
    image = loom._loom.read_image(str(tmp_path / "fig4.png"))
    assert image.shape[0] > 200 and image.shape[1] > 400
    assert image.std() > 0.05  # curves on a white page, not a blank one


def test_the_one_line_check_prints_the_histograms_shape():
    line = next(l for b in blocks("sh") for l in b.splitlines() if "import loom" in l)
    words = shlex.split(line)
    assert words[0] == "PYTHONPATH=build/python" and words[1] == "python3"
    proc = subprocess.run([sys.executable, *words[2:]], capture_output=True, text=True,
                          timeout=120, cwd=REPO, env=dict(os.environ))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "(360,)"
