"""Detector backends (see :mod:`osmag_llm.detection.detector`).  Importing a backend module
is cheap: each imports its heavy libraries only in ``_load``."""
