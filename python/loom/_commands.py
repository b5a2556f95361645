"""The command line's subcommands as functions: each builds the argument list `loom`
would get, runs it in this process (loom._loom.run: the same parser, defaults and checks)
and reads back what the command wrote."""

import contextlib
import numbers
import os
import tempfile
import time

import numpy as np

from . import _loom
from ._convert import read_document, write_document

# Options of `loom` itself, given before the subcommand.
_GLOBAL_OPTIONS = ("threads", "quiet", "verbose")


class Interrupted(KeyboardInterrupt):
    """Ctrl-C stopped a run after the command wrote what it had finished, as the CLI does;
    `result` is that partial result where the command writes one (else None)."""

    def __init__(self, result=None):
        super().__init__("interrupted")
        self.result = result


def _value(v, flag):
    if isinstance(v, (list, tuple, np.ndarray)):
        return ",".join(_value(x, flag) for x in np.asarray(v).ravel().tolist())
    if isinstance(v, bool):
        raise _loom.Error(f"{flag}: a list holds a boolean ({v}) (command line)")
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        return repr(float(v))
    if isinstance(v, (str, os.PathLike)):
        return os.fspath(v)
    raise _loom.Error(f"{flag}: a {type(v).__name__} is not a flag value (command line)")


def _flags(options):
    """--name value for each keyword (dashes for underscores, a trailing _ dropped); True
    alone for a switch, False and None left out."""
    args = []
    for name, value in options.items():
        if value is None or value is False:
            continue
        flag = "--" + name.rstrip("_").replace("_", "-")
        if value is True:
            args.append(flag)
        else:
            args += [flag, _value(value, flag)]
    return args


def _run(command, positional, options, progress):
    options = dict(options)
    global_options = {k: options.pop(k) for k in _GLOBAL_OPTIONS if k in options}
    args = (_flags(global_options) + [command] + [os.fspath(p) for p in positional]
            + _flags(options))
    return _loom.run(args, progress)


@contextlib.contextmanager
def _output(options, name, suffix):
    """The path of the file (or directory) the command writes its result to: the
    caller's options[name], or a temporary one, removed afterwards."""
    if options.get(name) is not None:
        yield os.fspath(options[name])
        return
    with tempfile.TemporaryDirectory(prefix="loom-") as tmp:
        options[name] = os.path.join(tmp, "out" + suffix)
        yield options[name]


def _written_since(path, start):
    return os.path.exists(path) and os.path.getmtime(path) >= start - 1


def _document_command(command, positional, options, progress, extra=None):
    """Runs a command that writes one JSON document to --out and returns it."""
    options = dict(options)
    with _output(options, "out", ".json") as out:
        start = time.time()
        try:
            _run(command, positional, options, progress)
        except KeyboardInterrupt:
            raise Interrupted(read_document(out) if _written_since(out, start) else None)
        doc = read_document(out)
        if extra is not None:
            extra(doc, options)
        return doc


def furnace(*, progress=None, **options):
    """`loom furnace`: the directional albedo of a fiber (or of a --thread file) at one
    angle; the loom.furnace/1 document. (With sweep=True the command prints its report
    table instead: use the command line for that.)"""
    if options.get("sweep"):
        raise _loom.Error("--sweep prints a report: run `loom furnace --sweep` "
                          "(command line)")
    return _document_command("furnace", [], options, progress)


def sim2d(*, progress=None, **options):
    """`loom sim2d`: light through a thread's cross-section. Returns the loom.sim2d/1
    document (docs/formats.md); each result's `intensity` (and `lobes`) a numpy array."""
    return _document_command("sim2d", [], options, progress)


def sim3d(*, progress=None, **options):
    """`loom sim3d`: light through a thread of rough fibers in 3D; the loom.sim3d/1
    document."""
    return _document_command("sim3d", [], options, progress)


def merge(parts, *, progress=None, **options):
    """`loom merge`: the parts of a --shard run added up into the run's result."""
    return _document_command("merge", list(parts), options, progress)


def fit(target, *, progress=None, **options):
    """`loom fit`: the thread BCSDF (or a Zhu model) fitted to a sim2d/sim3d result, given
    as a file or as the dict loom.sim2d returned. Returns the loom.fit/1 document, with
    the loom.thread/1 document under "thread" when the run fits one thread."""
    options = dict(options)
    with contextlib.ExitStack() as stack:
        if isinstance(target, dict):
            tmp = stack.enter_context(tempfile.TemporaryDirectory(prefix="loom-"))
            path = os.path.join(tmp, "target.json")
            write_document(target, path)
            target = path
        options["target"] = target

        def add_thread(doc, used):
            out = used["out"]
            thread = used.get("thread_out") or os.path.splitext(out)[0] + ".thread.json"
            if os.path.exists(thread):
                doc["thread"] = read_document(thread)

        return _document_command("fit", [], options, progress, add_thread)


def weave(pattern, *, progress=None, **options):
    """`loom weave`: a relaxed woven patch from a pattern name or a WIF file. Returns the
    loom.patch/1 document: centerlines and plies as numpy arrays of points."""
    return _document_command("weave", [], dict(options, pattern=pattern), progress)


def render(scene, spp=None, seed=None, defines=None, *, progress=None, **options):
    """`loom render`: a Mitsuba 3 scene through the path tracer. Returns the image as a
    float32 array (height, width, 3), linear RGB. defines: {name: value} as -D."""
    options = dict(options, spp=spp, seed=seed)
    positional = [scene]
    for name, value in (defines or {}).items():
        positional += ["-D", f"{name}={_value(value, '-D')}"]
    given = options.get("out") is not None
    with _output(options, "out", ".exr") as out:
        if not given:
            options["no_preview"] = True
        try:
            _run("render", positional, options, progress)
        except KeyboardInterrupt:
            raise Interrupted()
        return _loom.read_image(out)


def invert(capture, *, progress=None, **options):
    """`loom invert`: a thread's (or Chiang fiber's) parameters from photographs, the
    loom.capture/1 file `capture`. Returns the loom.thread/1 document."""
    return _document_command("invert", [capture], options, progress)


def predict(capture=None, *, progress=None, **options):
    """`loom predict`: invert the capture (default: the built-in synthetic one), weave
    and render the cloth into the output directory (`out`, default out/predict, as the
    CLI). Returns report.json's document with the cloth image under "image" (float32,
    (height, width, 3), linear); with synthesize=DIR, the loom.capture/1 document written
    there."""
    positional = [] if capture is None else [capture]
    out = os.fspath(options.get("out") or "out/predict")
    try:
        _run("predict", positional, options, progress)
    except KeyboardInterrupt:
        raise Interrupted()
    if options.get("synthesize") is not None:
        return read_document(os.path.join(os.fspath(options["synthesize"]), "capture.json"))
    report = os.path.join(out, "report.json")
    doc = read_document(report) if os.path.exists(report) else {}
    cloth = os.path.join(out, "cloth.exr")
    if os.path.exists(cloth):
        doc["image"] = _loom.read_image(cloth)
    return doc


def help(command=None):
    """The text `loom [COMMAND] --help` prints."""
    return _loom.run(([command] if command else []) + ["--help"], None)
