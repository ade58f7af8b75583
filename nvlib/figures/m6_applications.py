"""Figures of Module 6 -- Applications (lectures 31-42).

Empty for now.  The figures of these lectures will live here, one ``<name>_figure``
function each (see :mod:`nvlib.figures.core`): conservative SDOF with cubic (31 · 6.1) and
quadratic-cubic (32 · 6.2) nonlinearity, non-conservative SDOF (33 · 6.3), negative damping
(34 · 6.4), primary resonance (35 · 6.5), non-resonant hard excitation (36 · 6.6),
quadratic-cubic self-sustained oscillation (37 · 6.7), MDOF systems (38 · 6.8), parametric
excitation (39 · 6.9), the sandwich beam (40 · 6.10), the magneto-elastic cantilever
(41 · 6.11) and two-mode internal resonance (42 · 6.12).  Their explorers go to
:mod:`nvlib.widgets` in a module of the same name.
"""
from __future__ import annotations

__all__ = []
