#!/usr/bin/env python3
"""Runs the commands of README.md and docs/*.md as a reader would, so the docs cannot drift
from the program.

  run_doc_commands.py SOURCE_DIR BUILD_DIR [--slow]

The rule the docs follow (README.md states it at its top): a fenced block whose info string
is `sh` holds commands to run, in order, from the repository root; every other block
(`text` for output samples and usage synopses, `json`, `xml`) is not run. In a `sh` block a
line ending in `\\` continues on the next, and `#` starts a comment.

The commands run are those of `build/loom`; the others are listed as not run. Every
command runs in one scratch directory per page (blocks in page order, so a block may
use what an earlier one wrote), whose `build`, `scenes` and `scripts` are links to the
build and source trees: outputs land in the scratch directory, never in the repository.
Each must exit 0, and each file it names with --out, --plot, --curves, --obj,
--thread-out, --sheets or --loss-plot must exist afterwards (for an .exr from `loom
render`, its .png preview too).

Commands are made small by rewriting their counts (--configs, --rays, --samples, --spp,
-D spp, -D res, --iterations, --restarts, --heights, --photo-size) or appending them.
`loom predict` without --synthesize (minutes of inversion) runs only with --slow, and as
written; the rest runs the same with or without --slow. A leading
`scripts/setup.sh && ` is dropped (it installs packages; the test runs against the build
it belongs to). Not run: `ctest` (this test is part of it), `scripts/figures.sh` (it
rewrites the tracked figures in docs/figures), the fuzzing scripts and builds of
docs/fuzzing.md (their own toolchain, minutes per target).
"""

import os
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# Small values for the fast run: flag -> value.
SMALL = {
    "--configs": "2",
    "--rays": "20000",
    "--samples": "20000",
    "--spp": "2",
    "--iterations": "2",
    "--restarts": "1",
    "--heights": "100",
    "--photo-size": "32",
}
# What each subcommand gets appended in the fast run when the command does not set it.
APPEND = {
    "sim2d": ["--configs", "--rays"],
    "sim3d": ["--configs", "--rays"],
    "fit": ["--iterations", "--restarts", "--heights"],
    "render": ["--spp"],
    "invert": ["--iterations"],
}
OUTPUT_FLAGS = ("--out", "--plot", "--curves", "--obj", "--thread-out", "--sheets",
                "--loss-plot")
NOT_RUN = ("ctest", "scripts/figures.sh")


def sh_blocks(page: Path) -> list[tuple[int, list[str]]]:
    """The commands of each ```sh block of `page`: (line number of the command, its text)."""
    commands, block, in_sh, fence = [], None, False, False
    pending, start = "", 0
    for number, line in enumerate(page.read_text(encoding="utf-8").splitlines(), 1):
        if line.startswith("```"):
            if fence:
                fence = in_sh = False
                if pending.strip():
                    raise SystemExit(f"{page}:{start}: a command ends in '\\' at the block's end")
                continue
            fence, in_sh = True, line.strip() == "```sh"
            continue
        if not in_sh:
            continue
        text = line.split(" #")[0] if not line.lstrip().startswith("#") else ""
        if not pending:
            start = number
        if text.rstrip().endswith("\\"):
            pending += text.rstrip()[:-1] + " "
            continue
        command = (pending + text).strip()
        pending = ""
        if command:
            commands.append((start, command))
    return commands


def split_setup(command: str) -> str | None:
    """The command without a leading `scripts/setup.sh && `; None if it is not run."""
    parts = [p.strip() for p in command.split("&&")]
    parts = [p for p in parts if not p.startswith("scripts/setup.sh")]
    if len(parts) != 1 or parts[0].startswith(NOT_RUN):
        return None
    return parts[0]


def reduce(words: list[str]) -> list[str]:
    """The fast run's form of the arguments `SUB ...` of one `build/loom` command."""
    out = []
    i = 0
    while i < len(words):
        w = words[i]
        if w in SMALL and i + 1 < len(words):
            out += [w, SMALL[w]]
            i += 2
            continue
        if w == "-D" and i + 1 < len(words):
            name = words[i + 1].split("=", 1)[0]
            value = {"spp": "spp=2", "res": "res=32"}.get(name, words[i + 1])
            out += [w, value]
            i += 2
            continue
        out.append(w)
        i += 1
    sub = words[0] if words else ""
    for flag in APPEND.get(sub, []):
        if flag not in out:
            out += [flag, SMALL[flag]]
    if sub == "render" and not any(w.startswith("res=") for w in out):
        out += ["-D", "res=32"]
    if sub == "invert":
        out += ["--refinements", "0"]
    if sub == "furnace" and "--samples" not in out:
        out += ["--samples", SMALL["--samples"]] if "--thread" in out else []
    return out


def outputs(words: list[str]) -> list[str]:
    """The files and folders that the arguments `SUB ...` of a `build/loom` command say it
    writes."""
    found = []
    for flag, value in zip(words, words[1:]):
        if flag in OUTPUT_FLAGS:
            found.append(value)
            if flag == "--out" and value.endswith(".exr") and words[0] == "render" \
                    and "--no-preview" not in words:
                found.append(value[:-4] + ".png")
    return found


def run_page(page: Path, source: Path, build: Path, slow: bool) -> list[str]:
    """Runs one page's commands; the failures, one line each."""
    failures = []
    with tempfile.TemporaryDirectory(prefix="loom_docs_") as scratch:
        for name, target in (("build", build), ("scenes", source / "scenes"),
                             ("scripts", source / "scripts")):
            os.symlink(target, Path(scratch) / name)
        env = dict(os.environ, LC_ALL="C")
        for line, command in sh_blocks(page):
            where = f"{page.relative_to(source)}:{line}"
            runnable = split_setup(command)
            words = shlex.split(runnable.replace("$PWD", scratch)) if runnable else []
            if words[:1] != ["build/loom"]:
                print(f"{where}: not run (see the test's doc comment): {command}")
                continue
            is_predict = words[1:2] == ["predict"] and "--synthesize" not in words
            if is_predict and not slow:
                print(f"{where}: slow, run with --slow only: {command}")
                continue
            if not is_predict:
                words = words[:1] + reduce(words[1:])
            t = time.time()
            r = subprocess.run(words, cwd=scratch, env=env, capture_output=True, text=True)
            seconds = time.time() - t
            print(f"{where}: exit {r.returncode} in {seconds:.1f} s: {shlex.join(words)}")
            if r.returncode != 0:
                tail = (r.stderr or r.stdout).strip().splitlines()[-3:]
                failures.append(f"{where}: exit {r.returncode}: {command}\n    "
                                + "\n    ".join(tail))
                continue
            for out in outputs(words[1:]):
                if not (Path(scratch) / out).exists():
                    failures.append(f"{where}: {out} was not written: {command}")
    return failures


def main() -> int:
    if len(sys.argv) not in (3, 4) or (len(sys.argv) == 4 and sys.argv[3] != "--slow"):
        print(__doc__.splitlines()[2], file=sys.stderr)
        return 2
    source, build = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
    slow = len(sys.argv) == 4
    pages = [source / "README.md"] + sorted((source / "docs").glob("*.md"))
    failures = []
    for page in pages:
        failures += run_page(page, source, build, slow)
    for f in failures:
        print(f"FAILED {f}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
