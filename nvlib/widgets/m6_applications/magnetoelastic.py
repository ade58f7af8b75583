"""Explorers of Module 6, lecture 41: the magneto-elastic cantilever (two-well Duffing), Melnikov, chaos."""
from __future__ import annotations

__all__: list[str] = []
