"""OWLv2 or Grounding DINO through Hugging Face ``transformers``, from a local model directory
(loaded with ``local_files_only=True``: nothing is downloaded).

``model_type``: ``owlv2``, ``grounding_dino`` or ``auto`` (the ``model_type`` of the directory's
config.json).  Needs: ``transformers``, ``torch``, ``Pillow``.
"""
import json
import os

from ..boxes import Box, Detection
from ..detector import Detector, require
from ..outcome import DetectorError

MODEL_TYPES = ('auto', 'owlv2', 'grounding_dino')


def model_type_of(model_dir):
    """``owlv2`` / ``grounding_dino`` from ``model_dir/config.json``; DetectorError otherwise."""
    path = os.path.join(model_dir, 'config.json')
    try:
        with open(path) as f:
            mtype = str(json.load(f).get('model_type', ''))
    except (OSError, ValueError) as exc:
        raise DetectorError('cannot read the model type from %s: %s' % (path, exc))
    if mtype in ('owlv2', 'owlvit'):
        return 'owlv2'
    if mtype in ('grounding-dino', 'grounding_dino', 'mm-grounding-dino'):
        return 'grounding_dino'
    raise DetectorError('%s: model_type %r is neither OWLv2 nor Grounding DINO' % (path, mtype))


class OwlDetector(Detector):
    name = 'owl'

    def __init__(self, model_dir='', model_type='auto', device='cpu', threshold=0.1, text_threshold=0.25,
                 prompt_template='a photo of a {object}'):
        super(OwlDetector, self).__init__()
        if model_type not in MODEL_TYPES:
            raise DetectorError('detector/owl/model_type %r is not one of %s' % (model_type, ', '.join(MODEL_TYPES)))
        self.model_dir = os.path.expanduser(model_dir or '')
        self.model_type = model_type
        self.device = device
        self.threshold = float(threshold)
        self.text_threshold = float(text_threshold)
        self.prompt_template = prompt_template
        self._processor = None
        self._model = None
        self._torch = None
        self._image_cls = None

    def _load(self):
        if not self.model_dir:
            raise DetectorError('detector/owl/model_dir is not set: a local OWLv2 or Grounding DINO model directory '
                                '(e.g. a snapshot of google/owlv2-base-patch16-ensemble)')
        if not os.path.isdir(self.model_dir):
            raise DetectorError('OWL / Grounding DINO model directory not found: %s' % self.model_dir)
        if self.model_type == 'auto':
            self.model_type = model_type_of(self.model_dir)
        self._torch = require('torch', self.name, 'pip install torch')
        transformers = require('transformers', self.name, 'pip install transformers')
        self._image_cls = require('PIL.Image', self.name, 'pip install Pillow')
        try:
            if self.model_type == 'owlv2':
                self._processor = transformers.Owlv2Processor.from_pretrained(self.model_dir, local_files_only=True)
                self._model = transformers.Owlv2ForObjectDetection.from_pretrained(self.model_dir,
                                                                                   local_files_only=True)
            else:
                self._processor = transformers.AutoProcessor.from_pretrained(self.model_dir, local_files_only=True)
                self._model = transformers.AutoModelForZeroShotObjectDetection.from_pretrained(
                    self.model_dir, local_files_only=True)
            self._model.to(self.device).eval()
        except Exception as exc:  # noqa: BLE001
            raise DetectorError('could not load %s from %s: %s: %s'
                                % (self.model_type, self.model_dir, type(exc).__name__, exc))

    def _detect(self, capture, object_name):
        torch = self._torch
        image = self._image_cls.fromarray(capture.rgb)
        h, w = capture.rgb.shape[:2]
        try:
            with torch.no_grad():
                if self.model_type == 'owlv2':
                    text = [[self.prompt_template.replace('{object}', object_name)]]
                    inputs = self._processor(text=text, images=image, return_tensors='pt').to(self.device)
                    outputs = self._model(**inputs)
                    side = max(h, w)   # OWLv2 pads the image to a square before resizing
                    res = self._processor.post_process_object_detection(
                        outputs, threshold=self.threshold, target_sizes=torch.tensor([[side, side]]))[0]
                else:
                    text = object_name.lower().strip().rstrip('.') + '.'
                    inputs = self._processor(images=image, text=text, return_tensors='pt').to(self.device)
                    outputs = self._model(**inputs)
                    try:
                        res = self._processor.post_process_grounded_object_detection(
                            outputs, inputs.input_ids, threshold=self.threshold, text_threshold=self.text_threshold,
                            target_sizes=[(h, w)])[0]
                    except TypeError:  # transformers < 4.47 calls it box_threshold
                        res = self._processor.post_process_grounded_object_detection(
                            outputs, inputs.input_ids, box_threshold=self.threshold,
                            text_threshold=self.text_threshold, target_sizes=[(h, w)])[0]
        except Exception as exc:  # noqa: BLE001
            raise DetectorError('%s inference failed: %s: %s' % (self.model_type, type(exc).__name__, exc))
        out = []
        for box, score in zip(res['boxes'].tolist(), res['scores'].tolist()):
            out.append(Detection(object_name, float(score), Box.from_xyxy(*box).clipped(w, h), self.name))
        return out
