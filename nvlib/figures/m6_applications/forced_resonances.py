"""Figures of Module 6, lectures 36-37: super- and subharmonic resonance, forced self-sustained oscillators."""
from __future__ import annotations

__all__: list[str] = []
