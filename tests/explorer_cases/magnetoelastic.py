"""Explorer test arguments of nvlib.widgets.m6_applications.magnetoelastic (see __init__)."""
import nvlib as nv  # noqa: F401

_SMALL = ("sections=nv.figures.two_well_sections(deltas=(0.15,), gammas=(0.1, 0.3), "
          "omegas=(1.0,), n_transient=20, n_record=50)")

EXPLORERS = {
    "melnikov": lambda w: w.melnikov_explorer(
        sections=nv.figures.two_well_sections(deltas=(0.15,), gammas=(0.1, 0.3), omegas=(1.0,),
                                              n_transient=20, n_record=50)),
}
FIGURE_ARGS = {"melnikov": _SMALL}
