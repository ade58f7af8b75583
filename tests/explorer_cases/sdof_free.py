"""Explorer test arguments of nvlib.widgets.m6_applications.sdof_free (see __init__)."""
import nvlib as nv  # noqa: F401

EXPLORERS = {"duffing_backbone": lambda w: w.duffing_backbone_explorer(),
             "quadratic_cubic": lambda w: w.quadratic_cubic_explorer()}
FIGURE_ARGS = {}
