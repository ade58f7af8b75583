"""Explorer test arguments of nvlib.widgets.m6_applications.primary_resonance (see __init__)."""
import nvlib as nv  # noqa: F401

EXPLORERS = {
    "primary_resonance": lambda w: w.primary_resonance_explorer(),
    "resonance_dashboard": lambda w: w.resonance_dashboard_explorer(
        data=nv.figures.default_resonance_dashboard(n_omega=21, basin_n=16, manifolds=False)),
}
FIGURE_ARGS = {
    "resonance_dashboard": "data=nv.figures.default_resonance_dashboard(n_omega=21, basin_n=16, "
                           "manifolds=False)",
}
