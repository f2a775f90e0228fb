"""The main job of `make demo`: reproduce the paper's examples, and write Figs. 2 and 3 to figures/."""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

HERE = Path(__file__).parent
FIGURES = HERE.parent / "figures"

for script in ("example2_stiffness.py", "modes_fig2.py", "table1.py", "example3_control.py"):
    print(f"=== {script} ===")
    sys.argv = [script, str(FIGURES)]
    runpy.run_path(str(HERE / script), run_name="__main__")
    print()
