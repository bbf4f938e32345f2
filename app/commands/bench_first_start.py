"""``visilab bench gui``'s first start: the app opened with an empty cache, timed until the
localisation lab has rendered the built-in library and trained both methods."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FIRST_START_TARGET_S = 60.0  # on 2 cores, the rendering lab live throughout


def time_first_start(display: str, size) -> dict:
    """Run ``visilab gui`` once with a fresh ``VISILAB_CACHE_DIR``; its wall time from launch
    until the localisation lab is ready, its CPU time and peak memory (from the kernel,
    this process alone), and the frames per second the window drew meanwhile."""
    with tempfile.TemporaryDirectory() as folder:
        shot = Path(folder) / "gui.png"
        env = dict(os.environ, DISPLAY=display, VISILAB_CACHE_DIR=str(Path(folder) / "cache"))
        launched = time.time()
        process = subprocess.Popen([sys.executable, "-m", "visilab", "gui", "--size", f"{size[0]}x{size[1]}",
                                    "--frames", "1", "--screenshot", str(shot)],
                                   env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        stderr = process.stderr.read()
        _, status, usage = os.wait4(process.pid, 0)
        process.returncode = os.waitstatus_to_exitcode(status)
        if process.returncode != 0:
            last = stderr.strip().splitlines()[-1] if stderr.strip() else process.returncode
            raise OSError(f"the app failed on its first start: {last}")
        state = json.loads(shot.with_suffix(".json").read_text())
    localize = state["labs"]["localize"]
    if not localize["ready"]:
        why = localize["error"] or f"still loading {state['settled_at'] - launched:.0f} s after launch, when the app stopped waiting"
        raise OSError(f"the localisation lab was not ready on the first start: {why}")
    loading = state["settled_at"] - state["first_frame_at"]
    return {"first_start_s": state["settled_at"] - launched, "cpu_s": usage.ru_utime + usage.ru_stime,
            "peak_memory_gb": usage.ru_maxrss * 1024 / 1e9,  # Linux reports kilobytes
            "fps_while_loading": (state["frames_before_settled"] - 1) / loading if loading > 0 else 0.0}
