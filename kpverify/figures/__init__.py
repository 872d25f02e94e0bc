"""The paper's "Numerical Cases" (Figs. 3-5 of arXiv:2603.03891) with the ILLUSTRATIVE MSMA-like model.

H is ``MSMAModel()`` with its hand-chosen defaults (the paper's identified parameters are not
published), so only the qualitative statements of the paper's text are compared.  Figs. 3 and 4
are reference solves from u0 = 0; Fig. 5 is ``kpverify.dynamics.steady_state``, the computation the
Fig. 5 claims and ``kpverify sweep`` use.  ``run_figures(out_dir)`` writes the PNGs, figures.md
and figures.json (docs/figures.md).  Modules: common (shared solving), plotting, fig3, fig4,
fig5 (one per figure), table (figures.md, figures.json), run (the entry points).
"""

from .common import E_FLOOR, FIG5_HZ, FIT_MIN, GAINS, PAPER_TEXT, SLOW_SOLVE_S
from .fig3 import fig3_case
from .fig4 import fig4_case
from .fig5 import PLOT_MAX_PERIODS, fig5_case, fig5_slopes, linear_prediction, steady_state_case
from .run import FiguresProgress, compute_figures, figure_steps, run_figures

__all__ = ["E_FLOOR", "FIG5_HZ", "FiguresProgress", "figure_steps", "FIT_MIN", "GAINS", "PAPER_TEXT", "PLOT_MAX_PERIODS", "SLOW_SOLVE_S",
           "compute_figures", "fig3_case", "fig4_case", "fig5_case", "fig5_slopes", "linear_prediction",
           "run_figures", "steady_state_case"]
