"""Explorer test arguments of nvlib.widgets.m6_applications.internal_resonance (see __init__)."""
import nvlib as nv  # noqa: F401

EXPLORERS = {
    "mass_position": lambda w: w.mass_position_explorer(masses=(1.0, 8.0), n_positions=9),
    "internal_resonance": lambda w: w.internal_resonance_explorer(t_span=300.0),
}
FIGURE_ARGS = {"mass_position": "masses=(1.0, 8.0), n_positions=9",
               "internal_resonance": "t_span=300.0"}
