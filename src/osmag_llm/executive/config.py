"""Parameters of the search executive (``config/executive.yaml``, docs/executive.md lists every one)."""
import math
from dataclasses import dataclass


@dataclass
class ExecutiveConfig:
    retrieve_timeout_s: float = 30.0        # per retrieve_nodes call
    approach_timeout_s: float = 5.0         # per approach pose
    navigation_timeout_s: float = 120.0     # per move_base goal
    detection_timeout_s: float = 60.0       # per detect_object goal
    total_timeout_s: float = 0.0            # whole goal (0 = none)
    max_nodes: int = 0                      # search at most this many response nodes (0 = all)
    skip_other_levels: bool = True          # nodes not on the robot's level are skipped (no level change)
    revisit_radius_m: float = 0.3           # skip a node whose approach pose is this close to one searched already
    revisit_yaw_rad: float = 0.8            # ... and turned less than this from it
    viewpoint_hint_distance_m: float = 1.5  # look hint of a viewpoint: this far ahead of its pose
    hint_height_m: float = 0.75             # height of viewpoint look hints, and of object hints without z
    object_look_hint: bool = True           # object nodes: look at the node first
    # ---- search past the first answer (docs/executive.md, "Rounds and budget")
    budget_rooms: int = 15                  # rooms the search may visit (a goal's 0 = this; 0 here = no limit)
    budget_distance_m: float = 0.0          # metres the search may drive (a goal's 0 = this; 0 here = no limit)
    max_rounds: int = 2                     # retrieval rounds before the sweep (1 = the first answer only)
    later_round_rooms: int = 3              # rooms asked for in rounds 2.. (0 = the retriever's default, 3)
    sweep: bool = True                      # a last round over the remaining rooms by room-type probability
    sweep_points_per_room: int = 4          # stops that search a swept room (coverage.py; 1 = its centre only)
    sweep_view_radius_m: float = 3.5        # a stop sees this far around it (coverage grid spacing r * sqrt 2)
    sweep_corridors: bool = False           # sweep corridors too (else only without the watch on the way)
    sweep_moved_early: bool = True          # every map node of the object searched, not there: on to the sweep
    sweep_moved_by_cost: bool = False       # a moved object: the sweep's rooms are not cut to the most probable first
    twin_rooms: int = 5                     # rooms with other instances of an answer's object (twins.py; 0 = off)
    order: str = 'cost'                     # cost: likelihood against travel cost; rank: the answer's order
    rank_decay: float = 0.6                 # likelihood of the answer's k-th room ~ rank_decay ** (k - 1)
    room_search_cost_m: float = 8.0         # cost of searching a room, in metres of travel (cost order)
    level_change_cost_m: float = 30.0       # extra cost of a room on another level (cost order)
    on_the_way: bool = True                 # watch the camera while driving (when the detector can)
    system_wait_s: float = 30.0             # bounded wait for tf / map / servers before a search
    record_observations: bool = True        # tell the observation sink (when there is one) what was seen / missed

    @classmethod
    def from_dict(cls, d):
        cfg = cls()
        for k, v in (d or {}).items():
            if not hasattr(cfg, k):
                raise ValueError('unknown executive parameter %r' % k)
            cur = getattr(cfg, k)
            try:
                setattr(cfg, k, type(cur)(v) if not isinstance(cur, bool) else _as_bool(v, k))
            except (TypeError, ValueError):
                raise ValueError('executive parameter %s: %r is not a %s' % (k, v, type(cur).__name__))
        for k in ('retrieve_timeout_s', 'approach_timeout_s', 'navigation_timeout_s', 'detection_timeout_s'):
            if getattr(cfg, k) <= 0:
                raise ValueError('executive parameter %s must be > 0' % k)
        for k in ('budget_rooms', 'budget_distance_m', 'max_rounds', 'later_round_rooms', 'room_search_cost_m',
                  'level_change_cost_m', 'system_wait_s', 'total_timeout_s', 'max_nodes', 'sweep_points_per_room',
                  'sweep_view_radius_m', 'twin_rooms'):
            v = getattr(cfg, k)
            if not math.isfinite(v) or v < 0:
                raise ValueError('executive parameter %s must be finite and >= 0, got %r' % (k, v))
        if cfg.order not in ('cost', 'rank'):
            raise ValueError("executive parameter order must be 'cost' or 'rank', got %r" % cfg.order)
        if not 0.0 < cfg.rank_decay <= 1.0:
            raise ValueError('executive parameter rank_decay must be in (0, 1], got %r' % cfg.rank_decay)
        return cfg


def _as_bool(v, k):
    if isinstance(v, bool):
        return v
    if isinstance(v, str) and v.lower() in ('true', 'false', '1', '0', 'yes', 'no'):
        return v.lower() in ('true', '1', 'yes')
    if isinstance(v, int):
        return bool(v)
    raise ValueError(k)
