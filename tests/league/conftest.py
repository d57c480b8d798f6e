"""Fixtures of the league tests (helpers in league_helpers.py)."""

from league_helpers import nets_file, plugin_file  # noqa: F401
