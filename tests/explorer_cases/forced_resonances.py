"""Explorer test arguments of nvlib.widgets.m6_applications.forced_resonances (see __init__)."""
import nvlib as nv  # noqa: F401

EXPLORERS = {
    "hard_excitation": lambda w: w.hard_excitation_explorer(),
    "subharmonic_region": lambda w: w.subharmonic_region_explorer(),
    "quadratic_resonance": lambda w: w.quadratic_resonance_explorer(),
    "entrainment": lambda w: w.entrainment_explorer(),
}
FIGURE_ARGS = {}
