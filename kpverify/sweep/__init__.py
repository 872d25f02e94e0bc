"""Sweeps of the Fig. 5 kind (arXiv:2603.03891): the steady-state max|e| over an (f, K, A) grid.

Each point is ``kpverify.dynamics.steady_state`` -- the computation of the Fig. 5 claims and of
``kpverify figures`` -- for r = 1.1 + A sin(2 pi f t - pi/2), u0 = 0, H = ``MSMAModel()``
(illustrative): settled iff a T- or mT-periodic orbit is verified within ``max_periods`` periods,
max|e| the orbit's with its rigorous error.  Points run in tasks on any executor and are stored in
grid order; the numbers do not depend on the executor.  Modules: grid (specs, ``SweepGrid``), point
(one point, tasks), result, campaign (``run_sweep``), checkpoint (``--resume``), writers (json/csv),
markdown, heatmap (png).  docs/sweep.md.
"""

from .campaign import MAX_CHUNK, TASKS_PER_WORKER, SweepProgress, run_sweep, task_layout
from .checkpoint import CHECKPOINT_NAME, SweepCheckpoint, load_checkpoint
from .grid import MAX_AXIS, MAX_POINTS, SweepGrid, parse_grid_spec
from .heatmap import MAX_PANELS, heatmap_figure, render_heatmap
from .markdown import sweep_markdown
from .point import (FLOAT_FIELDS, OFFSET, PHASE, POINT_FIELDS, POINT_SETTINGS, check_settings, failed_point,
                    sweep_point, sweep_signal, sweep_task)
from .result import SWEEP_SCHEMA, SWEEP_SCHEMA_VERSION, SweepResult
from .writers import CSV_COLUMNS, check_out_dir, strip_timing, sweep_csv, sweep_json, write_sweep

__all__ = ["CHECKPOINT_NAME", "CSV_COLUMNS", "FLOAT_FIELDS", "MAX_AXIS", "MAX_CHUNK", "MAX_PANELS", "MAX_POINTS",
           "OFFSET", "PHASE", "POINT_FIELDS", "POINT_SETTINGS", "SWEEP_SCHEMA", "SWEEP_SCHEMA_VERSION",
           "TASKS_PER_WORKER", "SweepCheckpoint", "SweepGrid", "SweepProgress", "SweepResult", "check_out_dir",
           "check_settings", "failed_point", "heatmap_figure", "load_checkpoint", "parse_grid_spec", "render_heatmap",
           "run_sweep", "strip_timing", "sweep_csv", "sweep_json", "sweep_markdown", "sweep_point", "sweep_signal",
           "sweep_task", "task_layout", "write_sweep"]
