"""Figures of Module 6, lectures 31-32: conservative oscillators with cubic, quadratic and cubic nonlinearity."""
from __future__ import annotations

__all__: list[str] = []
