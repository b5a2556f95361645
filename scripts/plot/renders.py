#!/usr/bin/env python3
"""Figures from `loom render` outputs: contact sheets and the two-scale comparison.

  renders.py sheet OUT.png --cols N [--title T] [--row-label L ...] [--col-label L ...]
                    [--caption C ...] IMG.pfm...
      the renders (linear PFM, shown sRGB-encoded and clamped) in a grid, row by row,
      with optional row and column labels and a caption under each render (supplement
      Fig. 12's sweep with its measured band, the cylinders).
  renders.py compare OUT.png A.pfm B.pfm [--labels A B] [--report OUT.txt]
      A (two-scale) and B (brute force) side by side with their relative difference
      |A - B| / B, and the mean relative error printed (and written to --report):
      supplement Fig. 11.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_common as pc  # noqa: E402 (checks matplotlib and numpy first)

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_pfm(path: str) -> np.ndarray:
    """A PFM image as float RGB, top row first (PFM stores the bottom row first)."""
    try:
        with open(path, "rb") as f:
            kind = f.readline().strip()
            size = f.readline().split()
            scale = float(f.readline())
            data = f.read()
    except OSError as e:
        raise pc.PlotError(f"cannot read {path}: {e.strerror}") from None
    except ValueError:
        raise pc.PlotError(f"{path} is not a PFM image") from None
    if kind not in (b"PF", b"Pf") or len(size) != 2:
        raise pc.PlotError(f"{path} is not a PFM image")
    w, h = int(size[0]), int(size[1])
    channels = 3 if kind == b"PF" else 1
    dtype = "<f4" if scale < 0 else ">f4"
    if len(data) < w * h * channels * 4:
        raise pc.PlotError(f"{path} is truncated")
    img = np.frombuffer(data[: w * h * channels * 4], dtype=dtype).reshape(h, w, channels)
    if channels == 1:
        img = np.repeat(img, 3, axis=2)
    return img[::-1].astype(np.float64) * abs(scale)


def srgb(linear: np.ndarray) -> np.ndarray:
    x = np.clip(np.nan_to_num(linear), 0, 1)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def sheet(args) -> None:
    images = [read_pfm(p) for p in args.images]
    cols = args.cols
    rows = (len(images) + cols - 1) // cols
    if args.row_label and len(args.row_label) != rows:
        raise pc.PlotError(f"{len(args.row_label)} row labels for {rows} rows")
    if args.col_label and len(args.col_label) != cols:
        raise pc.PlotError(f"{len(args.col_label)} column labels for {cols} columns")
    if args.caption and len(args.caption) != len(images):
        raise pc.PlotError(f"{len(args.caption)} captions for {len(images)} images")
    panel = 2.6 if cols > 1 else 4.5  # inches; a single render gets room for its title
    fig, axes = plt.subplots(rows, cols, figsize=(panel * cols + 0.6, panel * rows + 0.6),
                             squeeze=False)
    for k, ax in enumerate(axes.flat):
        ax.set_xticks([])
        ax.set_yticks([])
        if k < len(images):
            ax.imshow(srgb(images[k]), interpolation="lanczos")
            if args.caption:
                ax.set_xlabel(args.caption[k], fontsize=9)
        else:
            ax.axis("off")
    for r, label in enumerate(args.row_label or []):
        axes[r][0].set_ylabel(label, fontsize=10)
    for c, label in enumerate(args.col_label or []):
        axes[0][c].set_title(label, fontsize=10)
    if args.title:
        fig.suptitle(args.title, fontsize=11)
    fig.tight_layout()
    pc.save_png(fig, args.out, 110)


def compare(args) -> None:
    a, b = read_pfm(args.a), read_pfm(args.b)
    if a.shape != b.shape:
        raise pc.PlotError(f"{args.a} is {a.shape[1]}x{a.shape[0]}, {args.b} is "
                           f"{b.shape[1]}x{b.shape[0]}")
    rel = np.abs(a - b) / np.maximum(b, 1e-6)
    error = float(rel.mean())
    labels = args.labels or ["two-scale", "brute force"]
    fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.9))
    for ax, img, label in ((axes[0], a, labels[0]), (axes[1], b, labels[1])):
        ax.imshow(srgb(img), interpolation="lanczos")
        ax.set_title(f"{label} (mean {img.mean():.4f})", fontsize=10)
    im = axes[2].imshow(rel.mean(axis=2), cmap="magma", vmin=0, vmax=0.2)
    axes[2].set_title(f"|A − B| / B: mean {100 * error:.2f} %", fontsize=10)
    fig.colorbar(im, ax=axes[2], fraction=0.046)
    for ax in axes:
        ax.set_xticks([])
        ax.set_yticks([])
    fig.tight_layout()
    pc.save_png(fig, args.out, 150)
    line = (f"mean relative error {100 * error:.2f} % over {rel.size} pixel channels; means "
            f"{a.mean():.5f} and {b.mean():.5f} (ratio {a.mean() / b.mean():.4f})")
    print(line)
    if args.report:
        pc.save_text(line + "\n", args.report)


def main() -> int:
    parser = pc.Parser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="kind", required=True)
    s = sub.add_parser("sheet")
    s.add_argument("out")
    s.add_argument("images", nargs="+")
    s.add_argument("--cols", type=int, required=True)
    s.add_argument("--title")
    s.add_argument("--row-label", action="append")
    s.add_argument("--col-label", action="append")
    s.add_argument("--caption", action="append")
    c = sub.add_parser("compare")
    c.add_argument("out")
    c.add_argument("a")
    c.add_argument("b")
    c.add_argument("--labels", nargs=2)
    c.add_argument("--report")
    args = parser.parse_args()
    return pc.run(sheet if args.kind == "sheet" else compare, args)


if __name__ == "__main__":
    sys.exit(main())
