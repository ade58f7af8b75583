"""Explorer test arguments of nvlib.widgets.m6_applications.parametric (see __init__)."""
import nvlib as nv  # noqa: F401

EXPLORERS = {
    "ince_strutt": lambda w: w.ince_strutt_explorer(),
    "sandwich_beam": lambda w: w.sandwich_beam_explorer(),
}
FIGURE_ARGS = {}
