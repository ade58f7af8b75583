"""Figures of Module 6 -- Applications: one submodule per lecture group.

``workbench`` (lectures/workbench.ipynb), ``sdof_free`` (lectures 31-32), ``damping`` (33-34),
``primary_resonance`` (35), ``forced_resonances`` (36-37), ``mdof`` (38), ``parametric``
(39-40), ``magnetoelastic`` (41), ``internal_resonance`` (42).  The names are flat:
``nv.figures.<name>`` whichever submodule defines it.
"""
from . import (damping, forced_resonances, internal_resonance, magnetoelastic, mdof, parametric,
               primary_resonance, sdof_free, workbench)
from .workbench import *  # noqa: F401,F403
from .sdof_free import *  # noqa: F401,F403
from .damping import *  # noqa: F401,F403
from .primary_resonance import *  # noqa: F401,F403
from .forced_resonances import *  # noqa: F401,F403
from .mdof import *  # noqa: F401,F403
from .parametric import *  # noqa: F401,F403
from .magnetoelastic import *  # noqa: F401,F403
from .internal_resonance import *  # noqa: F401,F403

__all__ = (workbench.__all__
           + sdof_free.__all__
           + damping.__all__
           + primary_resonance.__all__
           + forced_resonances.__all__
           + mdof.__all__
           + parametric.__all__
           + magnetoelastic.__all__
           + internal_resonance.__all__)
