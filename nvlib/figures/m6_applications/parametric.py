"""Figures of Module 6, lectures 39-40: parametric excitation, the sandwich beam."""
from __future__ import annotations

__all__: list[str] = []
