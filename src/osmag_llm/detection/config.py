"""Parameters of the detection server: defaults (equal to ``config/detection.yaml``, a test
checks it), merging the YAML / ROS parameters over them, and validation.  docs/detection.md has
one sentence per parameter.

Unknown keys raise ValueError naming them, except inside the per-backend sections
(``detector/<backend>``, ``verifier/<backend>``), which the backends check themselves.
Values are converted to the type of the default (int <-> float; a list stays a list).
"""
import copy
import math

from .schedule import ORDERS

DEFAULTS = {
    'action_name': 'detect_object',
    'map_frame': 'map',
    'base_frame': 'base_link',
    'timeout_s': 60.0,
    'on_the_way_rate_hz': 2.0,
    'camera': {
        'rgb_topic': '/head_camera/rgb/image_raw',
        'depth_topic': '/head_camera/depth_registered/image_raw',
        'camera_info_topic': '/head_camera/rgb/camera_info',
        'sync_slop_s': 0.05,
        'queue_size': 5,
        'timeout_s': 5.0,
        'capture_delay_s': 0.1,
    },
    'head': {
        'interface': 'auto',
        'point_head_action': 'head_controller/point_head',
        'point_head_wait_s': 2.0,
        'pointing_frame': '',
        'min_duration_s': 0.5,
        'max_velocity': 1.0,
        'command_topic': '/head_controller/command',
        'joint_states_topic': '/joint_states',
        'pan_joint': 'head_pan_joint',
        'tilt_joint': 'head_tilt_joint',
        'pan_limits': [-1.57, 1.57],
        'tilt_limits': [-0.76, 1.45],
        'target_height': 0.75,
        'look_distance': 1.5,
        'head_height': 1.1,
        'fixed_tilt': False,
        'tilt': 0.5,
        'move_duration_s': 1.0,
        'settle_tolerance': 0.03,
        'settle_velocity': 0.05,
        'settle_time_s': 0.2,
        'move_timeout_s': 6.0,
        'cmd_vel_topic': '/cmd_vel',
        'odom_frame': 'odom',
        'max_yaw_rate': 0.6,
        'yaw_gain': 1.5,
    },
    'schedule': {
        'pan_angles': [0.0, 0.785, -0.785, 1.57, -1.57],
        'order': 'nearest',
        'merge_tolerance': 0.1,
    },
    'detector': {
        'backend': 'yolo_world',
        'min_confidence': 0.05,
        'yolo_world': {'weights': '', 'clip_model': '', 'device': 'cpu', 'imgsz': 640, 'conf': 0.05, 'iou': 0.5,
                       'max_det': 20},
        'owl': {'model_dir': '', 'model_type': 'auto', 'device': 'cpu', 'threshold': 0.1, 'text_threshold': 0.25},
        'dinox': {'endpoint': 'https://api.deepdataspace.com', 'model': 'DINO-X-1.0',
                  'api_key_env': 'DDS_CLOUDAPI_TOKEN', 'bbox_threshold': 0.25, 'timeout_s': 15.0},
        'vlm_grounding': {'base_url': 'https://api.openai.com/v1', 'model': 'gpt-4o', 'api_key_env': 'OPENAI_API_KEY',
                          'timeout_s': 30.0, 'max_retries': 1, 'box_format': 'pixels', 'prompt_file': ''},
        'ground_truth': {'service': 'visible_objects', 'timeout_s': 2.0},
    },
    'verifier': {
        'backend': 'openai',
        'selection': 'first',
        'max_crops_per_view': 3,
        'crop_margin': 0.15,
        'on_error': 'abort',
        'on_unclear': 'reject',
        'openai': {'base_url': 'https://api.openai.com/v1', 'model': 'gpt-4o-mini', 'api_key_env': 'OPENAI_API_KEY',
                   'timeout_s': 20.0, 'max_retries': 1, 'max_tokens': 10, 'prompt_file': '', 'max_side_px': 512,
                   'image_format': 'jpeg'},
        'ground_truth': {'service': 'visible_objects', 'error_rate': 0.0, 'seed': 0, 'min_iou': 0.3},
    },
    'depth': {
        'box_fraction': 0.5,
        'min_valid_fraction': 0.05,
        'min_m': 0.1,
        'max_m': 10.0,
        'require': True,
    },
    'debug_image': {
        'enabled': True,
        'max_side_px': 640,
    },
}

HEAD_INTERFACES = ('auto', 'point_head', 'trajectory', 'base', 'none')
SELECTIONS = ('first', 'best')
ERROR_POLICIES = ('abort', 'reject')


def _convert(default, value, path):
    if isinstance(default, bool):
        if isinstance(value, bool):
            return value
        raise ValueError('%s must be true or false, got %r' % (path, value))
    if isinstance(default, (int, float)):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError('%s must be a number, got %r' % (path, value))
        if isinstance(default, int):
            if not float(value).is_integer():
                raise ValueError('%s must be an integer, got %r' % (path, value))
            return int(value)
        return float(value)
    if isinstance(default, str):
        if not isinstance(value, str):
            raise ValueError('%s must be a string, got %r' % (path, value))
        return value
    if isinstance(default, list):
        if not isinstance(value, (list, tuple)):
            raise ValueError('%s must be a list, got %r' % (path, value))
        try:
            return [float(v) for v in value]
        except (TypeError, ValueError):
            raise ValueError('%s must be a list of numbers, got %r' % (path, value))
    return value


def _merge(base, over, path):
    for key, value in over.items():
        here = path + (key,)
        name = '/'.join(here)
        if path in (('detector',), ('verifier',)) and (isinstance(base.get(key), dict) or key not in base):
            # backend options: merged as given, checked by the backend
            if not isinstance(value, dict):
                raise ValueError('%s must be a mapping of backend options, got %r' % (name, value))
            merged = dict(base.get(key) or {})
            merged.update(value)
            base[key] = merged
            continue
        if key not in base:
            raise ValueError('unknown detection parameter %s' % name)
        if isinstance(base[key], dict):
            if not isinstance(value, dict):
                raise ValueError('%s must be a mapping, got %r' % (name, value))
            _merge(base[key], value, here)
        else:
            base[key] = _convert(base[key], value, name)


def load_config(overrides=None):
    """DEFAULTS with ``overrides`` (a nested dict: YAML or ``rospy.get_param('~')``) merged in,
    validated.  Raises ValueError naming the bad parameter."""
    cfg = copy.deepcopy(DEFAULTS)
    if overrides:
        _merge(cfg, dict(overrides), ())
    validate(cfg)
    return cfg


def validate(cfg):
    head = cfg['head']
    if head['interface'] not in HEAD_INTERFACES:
        raise ValueError('head/interface %r is not one of %s' % (head['interface'], ', '.join(HEAD_INTERFACES)))
    for k in ('pan_limits', 'tilt_limits'):
        lim = head[k]
        if len(lim) != 2 or not lim[0] <= lim[1]:
            raise ValueError('head/%s must be [min, max], got %r' % (k, lim))
    if cfg['schedule']['order'] not in ORDERS:
        raise ValueError('schedule/order %r is not one of %s' % (cfg['schedule']['order'], ', '.join(ORDERS)))
    if not cfg['schedule']['pan_angles']:
        raise ValueError('schedule/pan_angles is empty')
    if any(not math.isfinite(a) for a in cfg['schedule']['pan_angles']):
        raise ValueError('schedule/pan_angles has a non-finite angle')
    ver = cfg['verifier']
    if ver['selection'] not in SELECTIONS:
        raise ValueError('verifier/selection %r is not one of %s' % (ver['selection'], ', '.join(SELECTIONS)))
    if ver['on_error'] not in ERROR_POLICIES:
        raise ValueError('verifier/on_error %r is not one of %s' % (ver['on_error'], ', '.join(ERROR_POLICIES)))
    if ver['on_unclear'] not in ('reject', 'accept'):
        raise ValueError('verifier/on_unclear %r is not reject or accept' % ver['on_unclear'])
    if ver['max_crops_per_view'] < 1:
        raise ValueError('verifier/max_crops_per_view must be >= 1')
    for path, value in (('timeout_s', cfg['timeout_s']), ('camera/timeout_s', cfg['camera']['timeout_s']),
                        ('on_the_way_rate_hz', cfg['on_the_way_rate_hz']),
                        ('head/move_timeout_s', head['move_timeout_s'])):
        if not value > 0:
            raise ValueError('%s must be > 0, got %r' % (path, value))
    if not 0.0 < cfg['depth']['box_fraction'] <= 1.0:
        raise ValueError('depth/box_fraction must be in (0, 1]')
    return cfg


def backend_options(cfg, section):
    """``(backend name, its options dict)`` of ``section`` ('detector' or 'verifier')."""
    name = cfg[section]['backend']
    opts = cfg[section].get(name)
    return name, dict(opts) if isinstance(opts, dict) else {}
