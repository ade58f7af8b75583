"""Figures of Module 6, lectures 33-34: damping laws, their identification, negative damping."""
from __future__ import annotations

__all__: list[str] = []
