"""Explorer test arguments of nvlib.widgets.m6_applications.damping (see __init__)."""
import nvlib as nv  # noqa: F401

EXPLORERS = {
    "damping_decay": lambda w: w.damping_decay_explorer(t_span=40.0, n_points=2001),
}
FIGURE_ARGS = {"damping_decay": "t_span=40.0, n_points=2001"}
EXPLORERS["relaxation"] = lambda w: w.relaxation_explorer(eps_max=10.0, n_eps=12)
FIGURE_ARGS["relaxation"] = "eps_max=10.0, n_eps=12"
