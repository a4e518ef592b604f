#!/usr/bin/env python3
"""bench_search: SR / SPL / distance per query kind of the search past the first answer (issue 11), ROS-free, on
the benchmarks of ``osmag benchmark make`` (docs/evaluation.md), against the paper's one-answer executive and a
baseline sweep, in the same run.  Not part of ``make test`` (minutes per benchmark).

Per query with a goal object on the start level (others are skipped, counted): the robot starts at the world's
start pose; the real ``SearchExecutive`` runs with the offline retriever in-process (``LocalRetriever``: rounds
with exclusions, the sweep by room-type probability), ``MapApproacher`` poses, a navigator that teleports along the
**door graph** (shortest path through the level's passage midpoints; straight lines inside an area: an
approximation of the planner, no osmag_plan needed), the same lengths for the cost order, and a ground-truth
detector (a goal object of the query within ``--range`` m of the robot, on its level, not behind a wall).
l_i = the door-graph length from the start to the approach pose of the nearest goal instance.

Arms: ``search`` (the defaults: cost order, rounds, sweep, budget_rooms 15), ``first`` (one answer in rank order,
no budget: the executive before issue 11), ``sweep`` (every room of the level nearest first, within the same room
budget).  For each moved (``relocated``) object the search found, a **second search** runs on the map merged with
the observations the first one wrote (``ObservationRecorder``): did it succeed at its first node?

    nice .ws/venv/bin/python bench/bench_search.py /tmp/b11 [/tmp/b12 ...] [--kinds static relocated unmapped]
"""
import argparse
import heapq
import json
import math
import os
import shutil
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), 'src'))

from osmag_llm.evaluation.cli import refuse_inputs  # noqa: E402
from osmag_llm.evaluation.metrics import Episode, spl, success_rate  # noqa: E402
from osmag_llm.evaluation.queries import KINDS  # noqa: E402
from osmag_llm.executive import types as t  # noqa: E402
from osmag_llm.executive.approach import MapApproacher  # noqa: E402
from osmag_llm.executive.config import ExecutiveConfig  # noqa: E402
from osmag_llm.executive.interfaces import Detector, Navigator, PathLengths, Retriever  # noqa: E402
from osmag_llm.executive.local import LocalRetriever, room_response_node  # noqa: E402
from osmag_llm.executive.observe import ObservationRecorder  # noqa: E402
from osmag_llm.map.xml_io import output_problem, write_atomic  # noqa: E402
from osmag_llm.executive.search import SearchExecutive  # noqa: E402
from osmag_llm.map.walls import segment_blocked  # noqa: E402
from osmag_llm.sim.world import load_world  # noqa: E402


class DoorGraph(object):
    """Shortest paths on one level through passage midpoints (straight inside an area)."""

    def __init__(self, osm_map, level):
        self.m, self.level = osm_map, level
        self.doors = []         # (x, y, area a, area b)
        self.by_area = {}
        for p in osm_map.passages_on_level(level):
            if p.from_area and p.to_area:
                i = len(self.doors)
                self.doors.append((p.midpoint[0], p.midpoint[1], p.from_area, p.to_area))
                self.by_area.setdefault(p.from_area, []).append(i)
                self.by_area.setdefault(p.to_area, []).append(i)
        self.cache = {}

    def _area(self, x, y):
        a = self.m.area_at((x, y), self.level)
        return a.id if a is not None else None

    def length(self, a, b):
        key = (round(a[0], 2), round(a[1], 2), round(b[0], 2), round(b[1], 2))
        if key in self.cache:
            return self.cache[key]
        aa, ab = self._area(*a), self._area(*b)
        direct = math.hypot(a[0] - b[0], a[1] - b[1])
        if aa is not None and aa == ab:
            self.cache[key] = direct
            return direct
        dist = {}
        heap = []
        for i in self.by_area.get(aa, []):
            d = math.hypot(self.doors[i][0] - a[0], self.doors[i][1] - a[1])
            heapq.heappush(heap, (d, i))
        best = None
        targets = set(self.by_area.get(ab, []))
        while heap:
            d, i = heapq.heappop(heap)
            if i in dist:
                continue
            dist[i] = d
            x, y, p, q = self.doors[i]
            if i in targets:
                total = d + math.hypot(b[0] - x, b[1] - y)
                if best is None or total < best:
                    best = total
            if best is not None and d > best:
                break
            for area in (p, q):
                for j in self.by_area.get(area, []):
                    if j not in dist:
                        heapq.heappush(heap, (d + math.hypot(self.doors[j][0] - x, self.doors[j][1] - y), j))
        if best is None:
            best = direct * 1.5 if aa is None or ab is None else -1.0
        self.cache[key] = best
        return best


class Robot(object):
    def __init__(self, x, y, level):
        self.x, self.y, self.level, self.odo = x, y, level, 0.0


class GraphNav(Navigator):
    def __init__(self, robot, graph):
        self.robot, self.graph = robot, graph

    def navigate(self, pose, timeout_s, should_stop):
        d = self.graph.length((self.robot.x, self.robot.y), (pose.x, pose.y))
        if d < 0:
            return t.NavResult(False, 'no door path to (%.2f, %.2f)' % (pose.x, pose.y))
        self.robot.odo += d
        self.robot.x, self.robot.y = pose.x, pose.y
        return t.NavResult(True)

    def robot_pose(self):
        return t.Pose2D(self.robot.x, self.robot.y, 0.0)


class GraphLengths(PathLengths):
    def __init__(self, graph):
        self.graph = graph

    def lengths(self, start, goals, start_level='', goal_levels=None, timeout_s=5.0):
        return [self.graph.length((start.x, start.y), (g.x, g.y)) for g in goals]


class TruthDetector(Detector):
    def __init__(self, robot, world, goal_ids, max_range):
        self.robot, self.world, self.goal_ids, self.max_range = robot, world, set(goal_ids), max_range

    def detect(self, object_name, look_hint, timeout_s, should_stop):
        walls = self.world.walls(self.robot.level)
        p = (self.robot.x, self.robot.y)
        for o in self.world.objects_on(self.robot.level):
            if o.id in self.goal_ids and math.hypot(o.x - p[0], o.y - p[1]) <= self.max_range and \
                    not segment_blocked(walls, p, (o.x, o.y), end_margin=0.3):
                return t.DetectResult(True, True, 'SUCCESS', 'saw %s' % o.id, (o.x, o.y, o.z), 'osmag', 1.0, 1)
        return t.DetectResult(False, True, 'NOT_FOUND', '', None, '', 0.0, 1)


class RoomSweep(Retriever):
    """The baseline: every room of the level as a room node (equal likelihood: nearest first)."""

    def __init__(self, osm_map, level):
        from osmag_llm.executive.local import CONNECTORS
        self.nodes = [room_response_node(a) for a in osm_map.areas_on_level(level)
                      if a.sid and not a.is_structure and a.area_type != 'outside' and len(a.polygon) >= 3
                      and a.usage not in CONNECTORS]

    def retrieve(self, query, mode, timeout_s, should_stop):
        return t.Answer(list(self.nodes), True, 'sweep', 'sweep')


def shortest(world, approacher, graph, goal_ids, start, level):
    best = None
    for o in world.objects_on(level):
        if o.id not in goal_ids:
            continue
        node = t.ResponseNode('', o.room, level, '', 'object', o.label, o.x, o.y, o.z)
        try:
            pose = approacher.approach(node)
        except t.StepError:
            continue
        d = graph.length(start, (pose.x, pose.y))
        if d >= 0 and (best is None or d < best):
            best = d
    return best


RUN_ARMS = ['search', 'first', 'sweep']
ARMS = {
    'search': ExecutiveConfig(),
    'first': ExecutiveConfig(max_rounds=1, sweep=False, order='rank', budget_rooms=0, on_the_way=False),
    'sweep': ExecutiveConfig(max_rounds=1, sweep=False, order='cost', rank_decay=1.0),
}


def run_arm(arm, retriever, world, approacher, graph, q, start, level, rng, path_lengths=True):
    robot = Robot(start[0], start[1], level)
    ex = SearchExecutive(retriever, approacher, GraphNav(robot, graph), TruthDetector(robot, world, q['goals'], rng),
                         ARMS[arm], odometer=lambda: robot.odo, current_level=lambda: robot.level,
                         path_lengths=GraphLengths(graph) if path_lengths else None)
    return ex.run(q['query'], object_name=q['object']), robot


def bench(d, kinds, rng, out_rows, second_rows, log):
    from osmag_llm.retrieval import RetrievalConfig, Retriever as OsmRetriever
    world = load_world(os.path.join(d, 'world.yaml'))
    qs = json.load(open(os.path.join(d, 'queries.json')))
    qs = qs if isinstance(qs, list) else qs['queries']
    level = world.start.level or world.levels()[0]
    start = (world.start.x, world.start.y)
    graph = DoorGraph(world.osm_map, level)
    approacher = MapApproacher(world.osm_map)
    rt = OsmRetriever(world.osm_map, RetrievalConfig(response_cache=False))
    rt.warm_up()
    local = LocalRetriever(rt, world.osm_map)
    sweep = RoomSweep(world.osm_map, level)
    skipped = 0
    for q in qs:
        if q['kind'] not in kinds:
            continue
        l_i = shortest(world, approacher, graph, q['goals'], start, level)
        if l_i is None:
            skipped += 1
            continue
        for arm, retr in [(n, sweep if n == 'sweep' else local) for n in RUN_ARMS]:
            res, robot = run_arm(arm, retr, world, approacher, graph, q, start, level, rng)
            out_rows.append({'bench': os.path.basename(d), 'kind': q['kind'], 'arm': arm, 'query': q['query'],
                             'found': res.found, 'l': l_i, 'p': res.path_length_m, 'rooms': res.rooms_visited,
                             'outcome': res.outcome_name, 'rounds': len(res.rounds)})
            if arm == 'search' and res.found and q['kind'] == 'relocated':
                second_rows.append(second_search(d, world, approacher, graph, q, start, level, rng, res))
        log('%s %-10s %-45s %s' % (os.path.basename(d), q['kind'], q['query'][:45],
                                    ' '.join('%s:%s' % (r['arm'], 'Y' if r['found'] else '-')
                                             for r in out_rows[-len(RUN_ARMS):])))
    return skipped


def second_search(d, world, approacher, graph, q, start, level, rng, first):
    """Record the first search's observations in a fresh file, then search again on the merged map."""
    from osmag_llm.map.observations import load_map_with_observations
    from osmag_llm.retrieval import RetrievalConfig, Retriever as OsmRetriever
    tmp = tempfile.mkdtemp(prefix='bench_search_obs_')
    try:
        obs = os.path.join(tmp, 'obs.osm')
        rec = ObservationRecorder(world.map_path, obs, 0.5, 'bench')
        for v in first.visits:
            if v.status == t.SEARCHED:
                rec.missed(v.node, q['object'])
        det = first.detection
        rec.seen(first.node, q['object'], det.position, level, det.confidence)
        err = rec.commit()
        merged = load_map_with_observations(world.map_path, obs)
        rt = OsmRetriever(merged, RetrievalConfig(response_cache=False))
        res, robot = run_arm('search', LocalRetriever(rt, merged), world, MapApproacher(merged), graph, q, start,
                             level, rng)
        first_node = bool(res.found and res.visits and res.visits[0].status == t.FOUND or
                          (res.found and res.nodes_visited == 1))
        return {'bench': os.path.basename(d), 'query': q['query'], 'write_error': err, 'found': res.found,
                'first_node': first_node, 'nodes_visited': res.nodes_visited}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def summary(rows, second):
    out = []
    kinds = sorted(set(r['kind'] for r in rows))
    out.append('| kind | arm | n | SR | SPL | distance (m, mean) | rooms (mean) |')
    out.append('|---|---|---|---|---|---|---|')
    for k in kinds + ['all']:
        for arm in ('search', 'first', 'sweep'):
            rs = [r for r in rows if r['arm'] == arm and (k == 'all' or r['kind'] == k)]
            if not rs:
                continue
            eps = [Episode(r['found'], r['l'], r['p']) for r in rs]
            out.append('| %s | %s | %d | %.2f | %.2f | %.1f | %.1f |' % (
                k, arm, len(rs), success_rate(eps), spl(eps), sum(r['p'] for r in rs) / len(rs),
                sum(r['rooms'] for r in rs) / len(rs)))
    if second:
        n = len(second)
        out.append('')
        out.append('second search for a found moved object: %d/%d succeed at the first node (%.2f), %d found'
                   % (sum(1 for s in second if s['first_node']), n, sum(1 for s in second if s['first_node']) / n,
                      sum(1 for s in second if s['found'])))
    return '\n'.join(out)


BENCH_FILES = ('map.osm', 'queries.json', 'manifest.json', 'world.yaml')


def _range(text):
    v = float(text)
    if not math.isfinite(v) or v <= 0:
        raise argparse.ArgumentTypeError('must be a finite number > 0, got %r' % text)
    return v


def _check_args(a):
    """ValueError (one line) for a directory that is no benchmark, or a --json that is an input or cannot be
    written: checked before the minutes of the run, not after."""
    for d in a.dirs:
        missing = [f for f in ('queries.json', 'world.yaml') if not os.path.isfile(os.path.join(d, f))]
        if missing:
            raise ValueError('%s: not a benchmark directory of osmag benchmark make (no %s)' % (d, ', '.join(missing)))
    if a.json:
        if output_problem(a.json):
            raise ValueError('--json %s: %s' % (a.json, output_problem(a.json)))
        for d in a.dirs:
            refuse_inputs({'--json': a.json}, dict(("benchmark's %s" % f, os.path.join(d, f)) for f in BENCH_FILES))


def main(argv=None):
    try:
        return _main(argv)
    except KeyboardInterrupt:
        sys.stderr.write('bench_search: interrupted\n')
        return 130
    except (ValueError, OSError) as e:
        sys.stderr.write('bench_search: error: %s\n' % e)
        return 2


def _main(argv):
    ap = argparse.ArgumentParser(prog='bench_search', description=__doc__.split('\n')[0])
    ap.add_argument('dirs', nargs='+', help='benchmark directories of osmag benchmark make')
    ap.add_argument('--kinds', nargs='+', default=['static', 'relocated', 'unmapped'], choices=KINDS,
                    help='query kinds (default: static relocated unmapped)')
    ap.add_argument('--range', type=_range, default=4.0, help='detector range, m (default 4)')
    ap.add_argument('--json', help='write every episode as JSON')
    ap.add_argument('--set', action='append', default=[], metavar='KEY=VALUE',
                    help='executive parameter of the search arm (repeatable), e.g. --set max_rounds=2')
    ap.add_argument('--arms', nargs='+', default=['search', 'first', 'sweep'], choices=sorted(ARMS))
    a = ap.parse_args(argv)
    bad = [kv for kv in a.set if '=' not in kv]
    if bad:
        raise ValueError('--set %s: expected KEY=VALUE' % bad[0])
    _check_args(a)
    over = dict(kv.split('=', 1) for kv in a.set)
    ARMS['search'] = ExecutiveConfig.from_dict(over)
    global RUN_ARMS
    RUN_ARMS = list(a.arms)
    import logging
    logging.basicConfig(level=logging.ERROR)
    rows, second = [], []
    t0 = time.monotonic()
    skipped = 0
    for d in a.dirs:
        skipped += bench(d, set(a.kinds), a.range, rows, second, lambda s: (sys.stdout.write(s + '\n'),
                                                                            sys.stdout.flush()))
    print()
    print(summary(rows, second))
    print('\n%d episodes per arm, %d queries skipped (no goal object on the start level), %.0f s'
          % (len([r for r in rows if r['arm'] == 'search']), skipped, time.monotonic() - t0))
    if a.json:
        write_atomic(a.json, json.dumps({'episodes': rows, 'second': second}, indent=1).encode())
    return 0


if __name__ == '__main__':
    sys.exit(main())
