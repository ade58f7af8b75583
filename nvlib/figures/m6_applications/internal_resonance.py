"""Figures of Module 6, lecture 42: internal resonance of two beam modes."""
from __future__ import annotations

__all__: list[str] = []
