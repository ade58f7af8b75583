"""Explorer test arguments of nvlib.widgets.m6_applications.mdof (see __init__)."""
import nvlib as nv  # noqa: F401

EXPLORERS = {
    "nnm": lambda w: w.nnm_explorer(kc_values=(1.0,), n_harmonics=3),
    "nonlinear_absorber": lambda w: w.nonlinear_absorber_explorer(F_values=(0.005, 0.02), n_harmonics=3),
}
FIGURE_ARGS = {
    "nnm": "kc_values=(1.0,), n_harmonics=3",
    "nonlinear_absorber": "F_values=(0.005, 0.02), n_harmonics=3",
}
