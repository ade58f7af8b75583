"""Figures of Module 6, lecture 35: primary resonance of the Duffing oscillator, the linked dashboard."""
from __future__ import annotations

__all__: list[str] = []
