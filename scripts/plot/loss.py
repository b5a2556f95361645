#!/usr/bin/env python3
"""The loss curve of an inversion: loss.py OUT.png LOSSES.json (a {"losses": [...]} file
that `loom invert --loss-plot` writes), log scale, one point per evaluation (Adam's
iterations, then the last stage's Levenberg-Marquardt steps)."""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_common as pc  # noqa: E402 (checks matplotlib and numpy first)

import matplotlib.pyplot as plt  # noqa: E402


def plot(out: str, path: str) -> None:
    try:
        losses = json.loads(Path(path).read_text())["losses"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise pc.PlotError(f"cannot read the losses in {path}: {e}") from None
    if not losses or not all(isinstance(x, (int, float)) and x > 0 for x in losses):
        raise pc.PlotError(f"{path}: the losses must be positive numbers")
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.semilogy(range(len(losses)), losses, color="tab:blue", linewidth=1.2)
    ax.set_xlabel("evaluation (all coarse-to-fine stages)")
    ax.set_ylabel("relative L2 loss")
    ax.set_title(f"Inversion: loss {losses[0]:.3g} → {min(losses):.3g}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    pc.save_png(fig, out, 150)


def main() -> int:
    parser = pc.Parser(description=__doc__.split("\n")[0])
    parser.add_argument("out")
    parser.add_argument("losses")
    args = parser.parse_args()
    return pc.run(plot, args.out, args.losses)


if __name__ == "__main__":
    sys.exit(main())
