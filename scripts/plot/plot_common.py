"""Helpers shared by the plot scripts beside it, sim2d.py and fit.py (not a script itself).

It holds what both need:
  - the check that matplotlib (set to the Agg backend) and numpy are installed: importing this
    module without them prints `plot: error: Python module ... is not available` and exits 2;
  - PlotError, the user-facing error, and run(), which turns one into a single
    `plot: error: ...` line on stderr and exit code 2; Parser, argparse with its errors in that
    form; new_parser(), a Parser with the KIND OUT IN.json... arguments both scripts take;
  - reading: read_json() (a JSON file of a given schema), read_sim2d() (the header of a
    loom.sim2d/1 file, whose results both scripts plot), need_fields(), finite_number(),
    radius_value(), number_array() and finite_curve() (checked JSON values), same() and
    unique_sorted() (parameter values equal up to a tolerance), describe() (a result's key as
    error messages name it) and warn_or_raise() (a missing result: an error, or a warning
    for a partial run);
  - drawing: the axis labels, phi_deg() (bin centres), phi_grid() (the azimuth axis),
    draw() (a curve, with gaps at its zero bins on a log axis), label_panel_grid() and
    legend_layout() (the size of a figure-wide legend);
  - writing: write_atomic(), save_png() and save_text(), which write through a temporary
    file renamed over the output.

The scripts insert their own directory into sys.path and import it before matplotlib.
"""

import argparse
import json
import math
import os
import sys
import tempfile
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401 (here so that a module pyplot needs is checked too)
    import numpy as np
except ImportError as e:
    print(f"plot: error: Python module {e.name} is not available "
          "(apt-get install -y python3-matplotlib python3-numpy)", file=sys.stderr)
    sys.exit(2)

SIM2D_SCHEMA = "loom.sim2d/1"
SIGMA_A = r"$\sigma_\mathrm{a}$"
THETA_I = r"$\theta_\mathrm{i}$"
X_LABEL = "outgoing azimuth φ (deg)"
Y_LABEL = "intensity (per radian per incident ray)"


class PlotError(Exception):
    """A user-facing error: bad input, a missing result, fit or target, an unwritable output."""


def run(action, *args) -> int:
    """Calls action(*args): exit code 0, or 2 after one `plot: error: ...` line on stderr when
    it raises a PlotError."""
    try:
        action(*args)
    except PlotError as e:
        print(f"plot: error: {e}", file=sys.stderr)
        return 2
    return 0


class Parser(argparse.ArgumentParser):
    """argparse with errors in the `plot: error: ...` form."""

    def error(self, message):
        self.print_usage(sys.stderr)
        self.exit(2, f"plot: error: {message}\n")


def new_parser(description: str, kinds, kind_help: str, out_metavar: str, out_help: str,
               inputs_help: str) -> Parser:
    """A Parser with the positional arguments KIND OUT IN.json [IN.json ...] (as args.kind,
    args.out and args.inputs); the caller adds its options."""
    parser = Parser(description=description)
    parser.add_argument("kind", choices=kinds, metavar="KIND", help=kind_help)
    parser.add_argument("out", metavar=out_metavar, help=out_help)
    parser.add_argument("inputs", nargs="+", metavar="IN.json", help=inputs_help)
    return parser


# ---------------------------------------------------------------------------------------
# Reading


def read_json(path: str, schema: str) -> dict:
    """The JSON object in `path`, whose "schema" must be `schema`, or a PlotError."""
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except OSError as e:
        raise PlotError(f"cannot read {path}: {e.strerror}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise PlotError(f"{path} is not valid JSON: {e}") from None
    if not isinstance(doc, dict) or doc.get("schema") != schema:
        got = doc.get("schema") if isinstance(doc, dict) else None
        raise PlotError(f"{path} is not a {schema} file (schema {json.dumps(got)})")
    return doc


def read_sim2d(path: str) -> tuple[dict, int]:
    """A loom.sim2d/1 file: (its JSON object, its bins), its `results` checked to be an array
    (of what, the caller checks)."""
    doc = read_json(path, SIM2D_SCHEMA)
    bins = doc.get("bins")
    if isinstance(bins, bool) or not isinstance(bins, int) or bins < 2:
        raise PlotError(f"bins must be an integer >= 2, got {json.dumps(bins)} ({path})")
    if not isinstance(doc.get("results"), list):
        raise PlotError(f"missing 'results' array ({path})")
    return doc, bins


def need_fields(obj, what: str, keys, where: str) -> None:
    """A PlotError unless `obj` (`what`: "a result", say) is an object with all these keys."""
    if not isinstance(obj, dict):
        raise PlotError(f"{what} must be an object ({where})")
    for key in keys:
        if key not in obj:
            raise PlotError(f"missing field '{key}' ({where})")


def finite_number(value, what: str, where: str) -> float:
    """`value` as a finite float, or a PlotError naming `what` and `where`."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise PlotError(f"{what} must be a finite number, got {json.dumps(value)} ({where})")
    return float(value)


def radius_value(value, where: str) -> float | None:
    """A fiber_radius field: a number, or null for the single circle or a given section."""
    return None if value is None else finite_number(value, "fiber_radius", where)


def number_array(value, what: str, where: str, bins: int | None = None) -> np.ndarray:
    """`value` as a float array (null giving NaN), or a PlotError unless it is a list of
    numbers, `bins` of them if given, else at least 2; finite_curve() also checks that they are
    finite and a flat list."""
    if not isinstance(value, list) or len(value) < 2 or (bins is not None and len(value) != bins):
        want = f"{bins}" if bins is not None else "at least 2"
        got = f"{len(value)} values" if isinstance(value, list) else type(value).__name__
        raise PlotError(f"{what} must be a list of {want} numbers, got {got} ({where})")
    try:
        return np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise PlotError(f"{what} must contain only numbers ({where})") from None


def finite_curve(value, what: str, where: str, bins: int | None = None) -> np.ndarray:
    """`value` as an array of finite numbers (`bins` of them if given), or a PlotError."""
    array = number_array(value, what, where, bins)
    if array.ndim != 1 or not np.all(np.isfinite(array)):
        raise PlotError(f"{what} must contain only finite numbers ({where})")
    return array


def same(a: float | None, b: float | None, rel_tol: float = 1e-9,
         abs_tol: float = 1e-12) -> bool:
    """Whether two parameter values (None for the single circle) denote the same value."""
    if a is None or b is None:
        return a is None and b is None
    return math.isclose(a, b, rel_tol=rel_tol, abs_tol=abs_tol)


def unique_sorted(values, rel_tol: float = 1e-9, abs_tol: float = 1e-12) -> list:
    """Distinct values (up to same() with these tolerances), ascending, None (the single
    circle) first."""
    out: list = []
    for v in sorted(values, key=lambda v: (v is not None, v or 0.0)):
        if not out or not same(out[-1], v, rel_tol, abs_tol):
            out.append(v)
    return out


def describe(radius: float | None, sigma_a: float, theta_i: float | None = None) -> str:
    """A result's or fit's key, as error messages name it."""
    what = "single circle" if radius is None else f"fiber_radius = {radius:g}"
    text = f"{what}, sigma_a = {sigma_a:g}"
    return text if theta_i is None else f"{text}, theta_i = {theta_i:g}"


def warn_or_raise(complete: bool, message: str) -> None:
    """A missing result is an error, or only a warning when some input is a partial run
    (`complete` false)."""
    if complete:
        raise PlotError(message)
    print(f"plot: warning: {message}; left out (partial run)", file=sys.stderr)


# ---------------------------------------------------------------------------------------
# Drawing


def phi_deg(bins: int) -> np.ndarray:
    """Bin centres in degrees, from just above -180 to just below 180."""
    return -180.0 + (np.arange(bins) + 0.5) * (360.0 / bins)


def phi_grid(ax, major: float, minor: float) -> None:
    """x from -180 to 180 deg with ticks every `major` and `minor` deg, a line at phi = 0 and a
    grid behind the curves."""
    ax.set_xlim(-180, 180)
    ax.set_xticks(np.arange(-180, 181, major))
    ax.set_xticks(np.arange(-180, 181, minor), minor=True)
    ax.axvline(0, color="0.75", linewidth=0.6, zorder=0)
    ax.grid(True, which="major", color="0.9", linewidth=0.6)
    ax.set_axisbelow(True)


def draw(ax, x: np.ndarray, y: np.ndarray, log: bool, **style) -> None:
    """A curve; on a log axis its zero bins are left as gaps."""
    ax.plot(x, np.where(y > 0, y, np.nan) if log else y, **style)


def label_panel_grid(axes, n_panels: int, ncols: int, ylabel: str = Y_LABEL,
                     fontsize: float | None = None) -> None:
    """Axis labels (at `fontsize`, else matplotlib's) on the left column and the lowest panel
    of each column; hides the unused panels of the grid."""
    size = {} if fontsize is None else {"fontsize": fontsize}
    for i, ax in enumerate(axes.flat[:n_panels]):
        if i % ncols == 0:
            ax.set_ylabel(ylabel, **size)
        if i + ncols >= n_panels:  # nothing below it: label its x axis
            ax.set_xlabel(X_LABEL, **size)
            ax.xaxis.set_tick_params(labelbottom=True)
    for ax in axes.flat[n_panels:]:
        ax.set_visible(False)


def legend_layout(labels: list[str], width: float, handle: float = 0.9, char: float = 0.075,
                  margin: float = 0.4, base: float = 0.15, row: float = 0.24) -> tuple[int, float]:
    """(columns, height in inches) of a figure-wide legend of these labels in a figure `width`
    inches wide, less `margin`: an entry is `handle` plus `char` per character of the longest
    label (THETA_I counted as the two it shows) wide, the legend `base` plus `row` per row
    tall. The defaults fit matplotlib's default legend font."""
    chars = max(len(label.replace(THETA_I, "θi")) for label in labels)
    entry = handle + char * chars  # handle and text, inches
    ncol = max(1, min(len(labels), int((width - margin) / entry)))
    return ncol, base + row * math.ceil(len(labels) / ncol)


# ---------------------------------------------------------------------------------------
# Writing


def write_atomic(out: str, suffix: str, write) -> None:
    """Calls write(file) on a temporary file beside `out` (named with `suffix`), then renames
    it over `out`; a PlotError when that fails."""
    directory = os.path.dirname(os.path.abspath(out))
    try:
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=Path(out).name + ".", suffix=suffix)
    except OSError as e:
        raise PlotError(f"cannot write {out}: {e.strerror}") from None
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)  # mkstemp makes it 0600; give it a normal file's mode
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, out)
    except OSError as e:
        raise PlotError(f"cannot write {out}: {e.strerror}") from None
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def save_png(fig, out: str, dpi: float) -> None:
    """Writes the figure as a PNG of `dpi` to `out`, through a temporary file."""
    write_atomic(out, ".tmp.png", lambda f: fig.savefig(f, format="png", dpi=dpi))


def save_text(text: str, out: str) -> None:
    """Writes `text` (UTF-8) to `out`, through a temporary file."""
    write_atomic(out, ".tmp", lambda f: f.write(text.encode("utf-8")))
