"""The course's figures as plain objects: ``draw(axes, **values)``, their data and parameters.

One module per course module (:mod:`~nvlib.figures.m1_introduction`,
:mod:`~nvlib.figures.m2_equations_of_motion`, :mod:`~nvlib.figures.m3_perturbation_methods`,
:mod:`~nvlib.figures.m4_stability_bifurcation`, :mod:`~nvlib.figures.m5_numerical_techniques`,
:mod:`~nvlib.figures.m6_applications`) and the shared :mod:`~nvlib.figures.core`.  Each
``<name>_figure(...)`` returns a :class:`~nvlib.figures.core.Figure`; one call gives a
static matplotlib figure for the book, the slides or a handout::

    import nvlib as nv
    fig = nv.figures.frf_figure().render(zeta=0.05)
    fig.savefig("frf.png")

Nothing here imports ipywidgets (and matplotlib only when a figure is drawn); the explorers
of :mod:`nvlib.widgets` put sliders around these same figures.
"""
from . import core
from .core import Choice, Control, Figure, Slider
from .m1_introduction import *          # noqa: F401,F403
from .m2_equations_of_motion import *   # noqa: F401,F403
from .m3_perturbation_methods import *  # noqa: F401,F403
from .m4_stability_bifurcation import *  # noqa: F401,F403
from .m5_numerical_techniques import *  # noqa: F401,F403
from .m6_applications import *          # noqa: F401,F403
from . import (m1_introduction, m2_equations_of_motion, m3_perturbation_methods,
               m4_stability_bifurcation, m5_numerical_techniques, m6_applications)

__all__ = (["Figure", "Control", "Slider", "Choice"] + m1_introduction.__all__
           + m2_equations_of_motion.__all__ + m3_perturbation_methods.__all__
           + m4_stability_bifurcation.__all__ + m5_numerical_techniques.__all__
           + m6_applications.__all__)
