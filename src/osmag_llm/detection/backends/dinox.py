"""DINO-X (IDEA Research) through the DeepDataSpace cloud API (v2), with the standard library:
POST ``{endpoint}/v2/task/dinox/detection`` (header ``Token``, the image as a data URL, the
object name as text prompt), then poll ``{endpoint}/v2/task_status/{task_uuid}`` until the task
is done.  The token comes from the environment variable ``api_key_env`` (default
``DDS_CLOUDAPI_TOKEN``) and is never logged."""
import json
import os
import time

from ..boxes import Box, Detection
from ..detector import Detector
from ..image_codec import data_url
from ..outcome import DetectorError

from urllib.error import HTTPError, URLError
from urllib.request import Request, urlopen


class DinoxDetector(Detector):
    name = 'dinox'

    def __init__(self, endpoint='https://api.deepdataspace.com', model='DINO-X-1.0', api_key_env='DDS_CLOUDAPI_TOKEN',
                 bbox_threshold=0.25, iou_threshold=0.8, timeout_s=15.0, poll_interval_s=0.5, image_format='jpeg'):
        super(DinoxDetector, self).__init__()
        self.endpoint = endpoint.rstrip('/')
        self.model = model
        self.api_key_env = api_key_env
        self.bbox_threshold = float(bbox_threshold)
        self.iou_threshold = float(iou_threshold)
        self.timeout_s = float(timeout_s)
        self.poll_interval_s = float(poll_interval_s)
        self.image_format = image_format
        self._token = None

    def _load(self):
        token = os.environ.get(self.api_key_env, '')
        if not token:
            raise DetectorError('detector backend dinox needs a DINO-X API token in the environment variable %s'
                                % self.api_key_env)
        self._token = token

    def _call(self, method, path, body, deadline):
        data = json.dumps(body).encode('utf-8') if body is not None else None
        req = Request(self.endpoint + path, data=data, method=method,
                      headers={'Token': self._token, 'Content-Type': 'application/json'})
        timeout = max(0.1, deadline - time.monotonic())
        try:
            resp = urlopen(req, timeout=timeout)
            raw = resp.read()
        except HTTPError as exc:
            raise DetectorError('DINO-X %s %s failed: HTTP %d' % (method, path, exc.code))
        except (URLError, OSError) as exc:
            raise DetectorError('DINO-X request failed: %s' % (getattr(exc, 'reason', None) or exc))
        try:
            js = json.loads(raw.decode('utf-8'))
        except (ValueError, UnicodeDecodeError):
            raise DetectorError('DINO-X answered with something that is not JSON')
        if not isinstance(js, dict):
            raise DetectorError('DINO-X answered with unexpected JSON')
        if js.get('code', 0) not in (0, None):
            raise DetectorError('DINO-X error code %s: %s' % (js.get('code'), str(js.get('msg', ''))[:200]))
        return js.get('data') or {}

    def _detect(self, capture, object_name):
        deadline = time.monotonic() + self.timeout_s
        body = {
            'model': self.model,
            'image': data_url(capture.rgb, self.image_format),
            'prompt': {'type': 'text', 'text': object_name},
            'targets': ['bbox'],
            'bbox_threshold': self.bbox_threshold,
            'iou_threshold': self.iou_threshold,
        }
        data = self._call('POST', '/v2/task/dinox/detection', body, deadline)
        uuid = data.get('task_uuid')
        if not uuid:
            raise DetectorError('DINO-X did not return a task_uuid')
        while True:
            status = self._call('GET', '/v2/task_status/%s' % uuid, None, deadline)
            state = status.get('status')
            if state == 'success':
                objects = (status.get('result') or {}).get('objects') or []
                break
            if state not in ('waiting', 'running', None):
                raise DetectorError('DINO-X task %s: %s %s' % (uuid, state, str(status.get('error', ''))[:200]))
            if time.monotonic() + self.poll_interval_s > deadline:
                raise DetectorError('DINO-X task did not finish within %.1f s' % self.timeout_s)
            time.sleep(self.poll_interval_s)
        w, h = capture.width, capture.height
        out = []
        for obj in objects:
            bbox = obj.get('bbox') or []
            if len(bbox) != 4:
                continue
            out.append(Detection(str(obj.get('category') or object_name), float(obj.get('score', 0.0)),
                                 Box.from_xyxy(*bbox).clipped(w, h), self.name))
        return out
