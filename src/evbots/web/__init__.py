"""A local browser app: watch runs live, replay games, play as a human (dissertation 7.3.2).

``evbots serve RUN_OR_STUDY ...`` starts it (:mod:`evbots.cli.serve_cmd`). The routes are
thin (:mod:`.app`); what they do lives here, callable from Python:

==================  =====================================================================
module              contents
==================  =====================================================================
:mod:`.runs`        the runs and studies served (ids, never paths), training curves
:mod:`.players`     the controllers a page may name (``kb``, ``run:ID@GEN``, ``spec:K``)
:mod:`.replay`      one game recorded by the engine for the canvas, LRU-cached
:mod:`.human`       human games on the engine's step API, demonstrations, results table
:mod:`.app`         the FastAPI application (``create_app``)
``static/``         the page: plain JavaScript and canvas, no build step, nothing fetched
==================  =====================================================================
"""

from evbots.web.app import create_app

__all__ = ["create_app"]
