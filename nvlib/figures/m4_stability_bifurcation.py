"""Figures of Module 4 -- Stability and bifurcation (lectures 23-27).

Empty for now.  The figures of these lectures will live here, one ``<name>_figure``
function each (see :mod:`nvlib.figures.core`): stability of fixed points (23 · 4.1),
bifurcation of fixed points (24 · 4.2), stability of periodic response by Floquet theory
(25 · 4.3), limit cycles and bifurcation of periodic response (26 · 4.4), quasi-periodic
and chaotic response (27 · 4.5).  Their explorers go to :mod:`nvlib.widgets` in a module
of the same name.
"""
from __future__ import annotations

__all__ = []
