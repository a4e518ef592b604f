"""YOLO-World (ultralytics) with local weights and a local CLIP text encoder.

YOLO-World turns the object name into class embeddings with CLIP ViT-B/32; ultralytics'
``set_classes`` loads (and, when it is not cached, downloads) that encoder.  This backend
loads the encoder from ``clip_model`` - a local checkpoint file such as ``ViT-B-32.pt`` - and
hands it to the model before ``set_classes``, so nothing is downloaded.  ``YOLO_OFFLINE=1`` is
set (unless already set) before ultralytics is imported.  docs/detection.md: how to get both
files onto the robot.

Needs: ``ultralytics``, ``torch``, ``clip`` (pip install git+https://github.com/ultralytics/CLIP.git).
"""
import os

from ..boxes import Box, Detection
from ..detector import Detector, require
from ..outcome import DetectorError


def load_text_encoder(clip_path, device):
    """The CLIP text encoder from a local checkpoint, in the form the installed ultralytics
    expects as ``WorldModel.clip_model``: its ``ultralytics.nn.text_model.CLIP`` wrapper
    (ultralytics >= 8.3) or, for older versions, the raw ``clip`` model."""
    clip = require('clip', 'yolo_world', 'pip install git+https://github.com/ultralytics/CLIP.git')
    try:
        from ultralytics.nn.text_model import CLIP as UltralyticsClip
    except ImportError:
        UltralyticsClip = None
    try:
        if UltralyticsClip is not None:
            return UltralyticsClip(clip_path, device)   # clip.load() accepts a checkpoint path
        return clip.load(clip_path, device=device)[0]
    except Exception as exc:  # noqa: BLE001 - any loading failure is a detector error
        raise DetectorError('could not load the CLIP text encoder %s: %s: %s'
                            % (clip_path, type(exc).__name__, exc))


class YoloWorldDetector(Detector):
    name = 'yolo_world'

    def __init__(self, weights='', clip_model='', device='cpu', imgsz=640, conf=0.05, iou=0.5,
                 max_det=20, offline=True):
        super(YoloWorldDetector, self).__init__()
        self.weights = os.path.expanduser(weights or '')
        self.clip_model = os.path.expanduser(clip_model or '')
        self.device = device
        self.imgsz = int(imgsz)
        self.conf = float(conf)
        self.iou = float(iou)
        self.max_det = int(max_det)
        self.offline = bool(offline)
        self._model = None
        self._classes = None

    def _load(self):
        if not self.weights:
            raise DetectorError('detector/yolo_world/weights is not set: the path of a local YOLO-World '
                                'checkpoint (e.g. yolov8s-worldv2.pt)')
        if not os.path.isfile(self.weights):
            raise DetectorError('YOLO-World weights not found: %s' % self.weights)
        if not self.clip_model:
            raise DetectorError('detector/yolo_world/clip_model is not set: the path of a local CLIP ViT-B/32 '
                                'checkpoint (ViT-B-32.pt); without it set_classes downloads one')
        if not os.path.isfile(self.clip_model):
            raise DetectorError('CLIP text encoder checkpoint not found: %s' % self.clip_model)
        if self.offline:
            os.environ.setdefault('YOLO_OFFLINE', '1')
        require('torch', self.name, 'pip install torch')
        ultralytics = require('ultralytics', self.name, 'pip install ultralytics')
        try:
            model = ultralytics.YOLOWorld(self.weights)
        except Exception as exc:  # noqa: BLE001
            raise DetectorError('could not load YOLO-World weights %s: %s: %s'
                                % (self.weights, type(exc).__name__, exc))
        world = getattr(model, 'model', None)
        if world is None or not hasattr(world, 'set_classes'):
            raise DetectorError('%s is not a YOLO-World checkpoint (no set_classes)' % self.weights)
        try:
            world.to(self.device)
        except Exception as exc:  # noqa: BLE001
            raise DetectorError('could not move YOLO-World to device %r: %s' % (self.device, exc))
        world.clip_model = load_text_encoder(self.clip_model, self.device)
        self._model = model

    def _set_classes(self, names):
        if names != self._classes:
            try:
                self._model.set_classes(list(names))
            except Exception as exc:  # noqa: BLE001
                raise DetectorError('YOLO-World set_classes(%r) failed: %s: %s' % (names, type(exc).__name__, exc))
            self._classes = list(names)

    def _detect(self, capture, object_name):
        self._set_classes([object_name])
        try:
            results = self._model.predict(capture.rgb[:, :, ::-1], imgsz=self.imgsz, conf=self.conf, iou=self.iou,
                                          max_det=self.max_det, device=self.device, verbose=False)
        except Exception as exc:  # noqa: BLE001
            raise DetectorError('YOLO-World inference failed: %s: %s' % (type(exc).__name__, exc))
        out = []
        for r in results[:1]:
            boxes = r.boxes
            if boxes is None:
                continue
            xyxy = boxes.xyxy.cpu().numpy()
            conf = boxes.conf.cpu().numpy()
            for (x1, y1, x2, y2), c in zip(xyxy, conf):
                out.append(Detection(object_name, float(c), Box.from_xyxy(x1, y1, x2, y2), self.name))
        return out
