"""Figures (SPEC 13): training curves, games, networks, bars, world thumbnails."""
