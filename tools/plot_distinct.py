"""Draw which map frames FAB-MAP* keeps on the built-in library, over the robot's route,
and count the removed ones by what the robot was doing (drive, slow, stop, turn).

Run after ``visilab train`` (no arguments) has built the default study:
    python tools/plot_distinct.py assets/screenshots/distinct_builtin.png
"""
from __future__ import annotations

import sys
from collections import Counter

import numpy as np

from visilab.localization.figures import new_figure, save_figure
from visilab.localization.study import ensure_default_study
from visilab.localization.synthetic.motion import KINDS
from visilab.localization.synthetic.traversal import motion_of, read_metadata, read_poses

COLOURS = {"drive": "tab:blue", "slow": "tab:orange", "stop": "tab:red", "turn": "tab:purple"}


def main(out: str) -> int:
    study, _ = ensure_default_study()
    star = study.methods["fabmap-star"].localizer
    kinds = motion_of(read_metadata(study.map.folder))
    _, poses = read_poses(study.map.folder)
    kept = np.zeros(len(kinds), bool)
    kept[star.place_frames_] = True
    totals, removed = Counter(kinds), Counter(kinds[~kept])
    fig = new_figure(9, 5.2)
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(poses[:, 0], poses[:, 1], color="0.8", lw=1, zorder=0)
    # Stopped and turning frames share one position: spread them a little so they show.
    still = np.isin(kinds, ["stop", "turn"])[:, None]
    xy = poses[:, :2] + still * np.random.default_rng(0).normal(0, 0.04, (len(kinds), 2))
    for kind in KINDS:
        here = kinds == kind
        ax.scatter(*xy[here & kept].T, s=14, color=COLOURS[kind], label=f"{kind}: kept {totals[kind] - removed[kind]}")
        ax.scatter(*xy[here & ~kept].T, s=14, marker="x", color=COLOURS[kind], alpha=0.5,
                   label=f"{kind}: removed {removed[kind]} of {totals[kind]}")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"FAB-MAP* on the built-in map run: {kept.sum()} of {len(kinds)} frames kept "
                 f"(theta_GIST {star.gist_threshold_:.3f})")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    fig.tight_layout()
    save_figure(fig, out)
    print(f"{out}: kept {kept.sum()} of {len(kinds)}; removed " +
          ", ".join(f"{k} {removed[k]} of {totals[k]}" for k in KINDS))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "distinct_builtin.png"))
