"""Explorers of Module 6, lecture 38: nonlinear normal modes, the nonlinear absorber."""
from __future__ import annotations

__all__: list[str] = []
