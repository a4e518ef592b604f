"""The open-vocabulary detector interface and the backend factory.

A backend proposes labelled boxes for a free-text object name in one RGB frame.  Heavy
libraries (torch, ultralytics, transformers, ...) are imported only inside the backend that
needs them, in :meth:`Detector.load`; a missing package, weights file or model directory raises
:class:`~.outcome.DetectorError` whose message names it, and the search ends with
DETECTOR_ERROR instead of the node crashing.

Backends (``detector/backend``): ``yolo_world``, ``owl``, ``dinox``, ``vlm_grounding``,
``ground_truth``; see docs/detection.md.
"""
import importlib
from typing import Any, Callable, Dict, List, Optional

from .boxes import Detection
from .outcome import DetectorError

BACKENDS = {
    'yolo_world': ('osmag_llm.detection.backends.yolo_world', 'YoloWorldDetector'),
    'owl': ('osmag_llm.detection.backends.owl', 'OwlDetector'),
    'dinox': ('osmag_llm.detection.backends.dinox', 'DinoxDetector'),
    'vlm_grounding': ('osmag_llm.detection.backends.vlm_grounding', 'VlmGroundingDetector'),
    'ground_truth': ('osmag_llm.detection.backends.ground_truth', 'GroundTruthDetector'),
}


class Detector(object):
    """Base class of the backends."""

    name = 'detector'

    def __init__(self):
        self._loaded = False

    @property
    def loaded(self):
        return self._loaded

    def load(self):
        """Load models / check configuration; raises DetectorError naming what is missing.
        Idempotent; :meth:`detect` calls it when needed."""
        if not self._loaded:
            self._load()
            self._loaded = True

    def _load(self):
        pass

    def detect(self, capture, object_name):
        # type: (Any, str) -> List[Detection]
        """Boxes that may show ``object_name`` in ``capture.rgb`` (any order; the search sorts
        them by confidence).  Raises DetectorError."""
        self.load()
        return self._detect(capture, object_name)

    def _detect(self, capture, object_name):
        raise NotImplementedError

    def close(self):
        pass


def require(module, backend, hint=''):
    """``importlib.import_module(module)``, or DetectorError naming the package when it (or a
    library it needs) is missing."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise DetectorError('detector backend %r needs the Python package %r%s (%s)'
                            % (backend, module.split('.')[0], ' (%s)' % hint if hint else '', exc))


def create_detector(backend, options=None, ground_truth=None, chat_factory=None):
    # type: (str, Optional[Dict[str, Any]], Optional[Callable], Optional[Callable]) -> Detector
    """The backend named ``backend`` configured with ``options`` (the ``detector/<backend>``
    parameters).  ``ground_truth(capture) -> [Detection]`` serves the ``ground_truth`` backend
    (the ROS layer calls the VisibleObjects service); ``chat_factory(options) -> chat client``
    overrides how ``vlm_grounding`` builds its OpenAI-compatible client.  Unknown backend or bad
    options -> DetectorError (the packages are imported only by :meth:`Detector.load`)."""
    if backend not in BACKENDS:
        raise DetectorError('unknown detector backend %r (one of %s)' % (backend, ', '.join(sorted(BACKENDS))))
    module_name, class_name = BACKENDS[backend]
    cls = getattr(importlib.import_module(module_name), class_name)
    opts = dict(options or {})
    try:
        if backend == 'ground_truth':
            return cls(query=ground_truth, **opts)
        if backend == 'vlm_grounding':
            return cls(chat_factory=chat_factory, **opts)
        return cls(**opts)
    except TypeError as exc:
        raise DetectorError('bad detector/%s parameters: %s' % (backend, exc))
