"""Explorer test arguments of nvlib.widgets.m6_applications.primary_resonance (see __init__)."""
import nvlib as nv  # noqa: F401

EXPLORERS = {}
FIGURE_ARGS = {}
