"""Figures (docs/figures.md): training curves, games, networks, bars, world thumbnails."""
