"""Ground-truth "detector": the labelled boxes a simulator reports as visible (the ROS layer
calls the ``VisibleObjects`` service, srv/VisibleObjects.srv), filtered to those whose label
matches the object name (:func:`~osmag_llm.detection.boxes.label_matches`)."""
from ..boxes import label_matches
from ..detector import Detector
from ..outcome import DetectionFailure, DetectorError


class GroundTruthDetector(Detector):
    name = 'ground_truth'

    def __init__(self, query=None, service='visible_objects', timeout_s=2.0):
        super(GroundTruthDetector, self).__init__()
        self.query = query
        self.service = service
        self.timeout_s = float(timeout_s)

    def _load(self):
        if self.query is None:
            raise DetectorError('detector backend ground_truth needs the %s service client (run it in the ROS node)'
                                % self.service)

    def _detect(self, capture, object_name):
        try:
            visible = self.query(capture)
        except DetectionFailure:
            raise
        except Exception as exc:  # noqa: BLE001 - the service failed: a detector error
            raise DetectorError('ground truth service %s failed: %s: %s' % (self.service, type(exc).__name__, exc))
        return [d for d in visible if label_matches(object_name, d.label)]
