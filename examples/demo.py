"""The main job of `make demo`: reproduce the paper's examples that pretwist implements so far."""

from __future__ import annotations

import runpy
from pathlib import Path

HERE = Path(__file__).parent

for script in ("example2_stiffness.py", "modes_fig2.py", "table1.py"):
    print(f"=== {script} ===")
    runpy.run_path(str(HERE / script), run_name="__main__")
    print()
