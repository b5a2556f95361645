#!/usr/bin/env python3
"""Writes the WIF drafts of issue 20's relaxation benchmark (bench/BENCHMARKS.md) into the
directory given (default: this script's): drafts with the sizes and shaft counts of real
ones, whose repeat is the whole draft and whose threads are nearly as thick as their
spacing, as WIFs saved by weaving software and public archives have them.

  bench/drafts/make_drafts.py [DIR]

Each draft: a point draw broken at irregular places over its shafts (threading), a
twill tie-up of shafts x shafts treadles shifted by one per treadle, and a treadling
that walks the treadles in another such order, so that no smaller repeat tiles it."""

import os
import sys


def broken_point(n, shafts, seed):
    """n entries 1..shafts: a point draw (up, then down) broken at irregular places (a
    fixed linear congruential sequence from seed decides), so that it does not repeat."""
    out, s, step, x = [], 0, 1, seed
    for _ in range(n):
        out.append(s + 1)
        x = (1103515245 * x + 12345) % 2**31
        if (x >> 16) % 7 == 0:
            s = (s + shafts // 2) % shafts  # a break: jump half the shafts
        nxt = s + step
        if nxt < 0 or nxt >= shafts:
            step = -step
            nxt = s + step
        s = nxt
    return out


def tieup(shafts, up):
    """Treadle t raises shafts t, t+1, ..., t+up-1 (mod shafts): a twill tie-up."""
    return [[(t + k) % shafts + 1 for k in range(up)] for t in range(shafts)]


def wif(name, ends, picks, shafts, spacing_cm, thickness_cm):
    threading = broken_point(ends, shafts, 1)
    treadling = broken_point(picks, shafts, 2)
    lines = [
        "[WIF]", "Version=1.1", "Date=December 23, 2026", "Developers=Loom",
        "Source Program=bench/drafts/make_drafts.py",
        "[CONTENTS]", "COLOR PALETTE=true", "COLOR TABLE=true", "WEAVING=true",
        "WARP=true", "WEFT=true", "THREADING=true", "TIEUP=true", "TREADLING=true",
        "[WEAVING]", f"Shafts={shafts}", f"Treadles={shafts}", "Rising Shed=true",
        "[COLOR PALETTE]", "Entries=2", "Range=0,255",
        "[COLOR TABLE]", "1=235,228,210", "2=120,40,50",
    ]
    for side, threads, color in (("WARP", ends, 1), ("WEFT", picks, 2)):
        lines += [f"[{side}]", f"Threads={threads}", "Units=Centimeters",
                  f"Spacing={spacing_cm}", f"Thickness={thickness_cm}", f"Color={color}"]
    lines.append("[THREADING]")
    lines += [f"{i + 1}={s}" for i, s in enumerate(threading)]
    lines.append("[TIEUP]")
    up = max(2, shafts // 2 - 1)
    lines += [f"{t + 1}=" + ",".join(map(str, raised))
              for t, raised in enumerate(tieup(shafts, up))]
    lines.append("[TREADLING]")
    lines += [f"{j + 1}={t}" for j, t in enumerate(treadling)]
    return name, "\n".join(lines) + "\n"


DRAFTS = [
    # name, ends, picks, shafts, spacing (cm), thickness (cm): 20 ends per cm, threads
    # 0.9 of their spacing (the 8-shaft), 1.0 (the 28-shaft) and 0.8 (the largest).
    ("shafts8_52x38.wif", 52, 38, 8, 0.05, 0.045),
    ("shafts28_84x100.wif", 84, 100, 28, 0.05, 0.05),
    ("shafts16_200x200.wif", 200, 200, 16, 0.05, 0.04),
]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    os.makedirs(out, exist_ok=True)
    for args in DRAFTS:
        name, text = wif(*args)
        with open(os.path.join(out, name), "w") as f:
            f.write(text)
        print(os.path.join(out, name))


if __name__ == "__main__":
    main()
