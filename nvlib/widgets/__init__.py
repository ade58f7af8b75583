"""Interactive explorers for class and self-study: sliders around the figures of
:mod:`nvlib.figures`.

One module per course module (:mod:`~nvlib.widgets.m1_introduction`,
:mod:`~nvlib.widgets.m2_equations_of_motion`, :mod:`~nvlib.widgets.m3_perturbation_methods`,
:mod:`~nvlib.widgets.m4_stability_bifurcation`,
:mod:`~nvlib.widgets.m5_numerical_techniques`, :mod:`~nvlib.widgets.m6_applications`: the
equation workbench) and :mod:`~nvlib.widgets.core` with
:class:`Explorer` and the sliders.  Every explorer ``<name>_explorer(...)`` wraps the
figure ``nvlib.figures.<name>_figure(...)`` and tells its lecture (``explorer.lecture``,
"Lecture NN · M.k").  The flat names stay: ``nv.widgets.frf_explorer()``,
``e.update(zeta=0.05)`` returns the figure, ``e.draw(axes, ...)``, ``e.widget()``.

ipywidgets is imported only when a widget is built or displayed.
"""
from . import core
from .core import (Explorer, damping_slider, forcing_slider, frequency_ratio_slider,
                   nonlinearity_slider, slider)
from .m1_introduction import *          # noqa: F401,F403
from .m2_equations_of_motion import *   # noqa: F401,F403
from .m3_perturbation_methods import *  # noqa: F401,F403
from .m4_stability_bifurcation import *  # noqa: F401,F403
from .m5_numerical_techniques import *  # noqa: F401,F403
from .m6_applications import *          # noqa: F401,F403
from . import (m1_introduction, m2_equations_of_motion, m3_perturbation_methods,
               m4_stability_bifurcation, m5_numerical_techniques, m6_applications)

__all__ = (core.__all__ + m1_introduction.__all__ + m2_equations_of_motion.__all__
           + m3_perturbation_methods.__all__ + m4_stability_bifurcation.__all__
           + m5_numerical_techniques.__all__ + m6_applications.__all__)

