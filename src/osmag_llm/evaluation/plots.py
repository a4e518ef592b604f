"""Pictures of evaluations (docs/evaluation.md): ``osmag eval --plots DIR`` (success@k per query kind, MRR, the
latency histogram) and ``eval_sim_search --png DIR`` (one floor plan per episode: the start, the path driven, the
response nodes visited coloured by outcome, the object).

matplotlib is imported only here and only when a plot is drawn (Agg canvas, no display).  Inputs are plain data:
a retrieval report dict (``RetrievalReport.to_dict()``) and episode records (dicts, :func:`check_episode`); the
floor plan comes from :func:`floor_plan`.  Every PNG is written atomically (temp file + rename) and never over
one of the run's inputs.  Colours: :mod:`osmag_llm.monitoring.colors`.
"""
import math
import os
import re
from typing import Any, Dict, List, Optional, Sequence

from ..monitoring.colors import rgb, status_rgb

KIND_ORDER = ("static", "constrained", "viewpoint_only", "unmapped", "relocated", "all")


class PlotError(ValueError):
    pass


def _figure(w_in: float, h_in: float):
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise PlotError('plots need matplotlib (apt-get install python3-matplotlib, or pip install "matplotlib<3.8" '
                        'on Python 3.8): tools/setup.sh installs it')
    fig = Figure(figsize=(w_in, h_in), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.abspath(a) == os.path.abspath(b)


def save_png(fig, path: str, inputs: Sequence[str] = ()) -> str:
    """``fig`` as PNG at ``path`` via a temp file and a rename; refuses to write over an input file."""
    for i in inputs:
        if i and os.path.exists(path) and _same_file(path, i):
            raise PlotError('%s: is an input of this run; not writing a plot over it' % path)
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise PlotError('%s: directory %s does not exist' % (path, d))
    tmp = os.path.join(d, '.%s.tmp%d.png' % (os.path.basename(path), os.getpid()))
    try:
        fig.savefig(tmp, format='png')
        os.replace(tmp, path)
    except OSError as e:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise PlotError('%s: cannot write: %s' % (path, e.strerror or e))
    return path


def _out_dir(out_dir: str) -> str:
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        raise PlotError('%s: exists and is not a directory' % out_dir)
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise PlotError('%s: cannot create the directory: %s' % (out_dir, e.strerror or e))
    return out_dir


# ---------------------------------------------------------------- retrieval
def _kinds(summary: Dict[str, Any]) -> List[str]:
    known = [k for k in KIND_ORDER if k in summary]
    return known + sorted(k for k in summary if k not in known)


def check_report(report: Any) -> Dict[str, Any]:
    """The fields of a retrieval report the plots use, or PlotError naming the missing one."""
    if not isinstance(report, dict):
        raise PlotError('retrieval report: not a JSON object')
    for key, typ in (('summary', dict), ('ks', list), ('queries', list)):
        if not isinstance(report.get(key), typ):
            raise PlotError('retrieval report: "%s" missing or not a %s' % (key, typ.__name__))
    for kind, row in report['summary'].items():
        if not isinstance(row, dict):
            raise PlotError('retrieval report: summary/%s is not an object' % kind)
        for k in report['ks']:
            v = row.get('success@%d' % k)
            if v is not None and not isinstance(v, (int, float)):
                raise PlotError('retrieval report: summary/%s/success@%d is not a number' % (kind, k))
    for i, q in enumerate(report['queries']):
        if not isinstance(q, dict) or not isinstance(q.get('latency_s', 0.0), (int, float)):
            raise PlotError('retrieval report: queries[%d]/latency_s is not a number' % i)
    return report


def retrieval_plots(report: Dict[str, Any], out_dir: str, inputs: Sequence[str] = ()) -> List[str]:
    """success@k per query kind, MRR per kind, and the latency histogram of ``report`` (``RetrievalReport
    .to_dict()``) as ``retrieval_success_at_k.png``, ``retrieval_mrr.png``, ``retrieval_latency.png``."""
    rep = check_report(report)
    _out_dir(out_dir)
    summary, ks = rep['summary'], [int(k) for k in rep['ks']]
    kinds = _kinds(summary)
    title = os.path.basename(str((rep.get('meta') or {}).get('map', ''))) or 'retrieval'
    out = []

    fig = _figure(8.0, 4.0)
    ax = fig.add_subplot(1, 1, 1)
    width = 0.8 / max(1, len(ks))
    shades = [rgb('plan'), rgb('searched'), rgb('current'), rgb('failed')]
    for j, k in enumerate(ks):
        vals = [100.0 * (summary[kd].get('success@%d' % k) or 0.0) for kd in kinds]
        xs = [i + (j - (len(ks) - 1) / 2.0) * width for i in range(len(kinds))]
        ax.bar(xs, vals, width * 0.95, label='success@%d' % k, color=shades[j % len(shades)])
    ax.set_xticks(range(len(kinds)))
    ax.set_xticklabels(['%s\n(n=%d)' % (kd.replace('_', ' '), int(summary[kd].get('n', 0))) for kd in kinds])
    ax.set_ylim(0, 105)
    ax.set_ylabel('%')
    ax.set_title('%s: success@k by query kind' % title)
    ax.legend(loc='lower right')
    ax.grid(axis='y', alpha=0.3)
    fig.tight_layout()
    out.append(save_png(fig, os.path.join(out_dir, 'retrieval_success_at_k.png'), inputs))

    fig = _figure(8.0, 3.6)
    ax = fig.add_subplot(1, 1, 1)
    mrr = [summary[kd].get('mrr') or 0.0 for kd in kinds]
    ax.bar(range(len(kinds)), mrr, 0.6, color=rgb('plan'))
    for i, v in enumerate(mrr):
        ax.text(i, v + 0.02, '%.2f' % v, ha='center', fontsize=9)
    ax.set_xticks(range(len(kinds)))
    ax.set_xticklabels([kd.replace('_', ' ') for kd in kinds])
    ax.set_ylim(0, 1.1)
    ax.set_ylabel('MRR')
    ax.set_title('%s: mean reciprocal rank of the right room' % title)
    ax.grid(axis='y', alpha=0.3)
    fig.tight_layout()
    out.append(save_png(fig, os.path.join(out_dir, 'retrieval_mrr.png'), inputs))

    fig = _figure(8.0, 3.6)
    ax = fig.add_subplot(1, 1, 1)
    lat = [1000.0 * float(q.get('latency_s', 0.0)) for q in rep['queries']]
    if lat:
        ax.hist(lat, bins=min(30, max(5, len(lat) // 3)), color=rgb('searched'))
        lat_sorted = sorted(lat)
        med = lat_sorted[len(lat_sorted) // 2]
        ax.axvline(med, color=rgb('failed'), linestyle='--', label='median %.1f ms' % med)
        ax.legend()
    ax.set_xlabel('latency per query (ms)')
    ax.set_ylabel('queries')
    ax.set_title('%s: retrieval latency (%d queries)' % (title, len(lat)))
    fig.tight_layout()
    out.append(save_png(fig, os.path.join(out_dir, 'retrieval_latency.png'), inputs))
    return out


# ---------------------------------------------------------------- episodes
def floor_plan(m, level: str) -> Dict[str, Any]:
    """The outlines of ``level`` of an :class:`osmag_llm.map.OsmagMap` for :func:`episode_plot`."""
    areas = [{'name': a.name or a.sid, 'polygon': [tuple(p) for p in a.polygon], 'structure': a.is_structure}
             for a in m.areas_on_level(level) if len(a.polygon) >= 3]
    if not areas:
        raise PlotError('%s: no area on level %r (levels: %s)' % (m.path, level, ', '.join(m.levels())))
    passages = []
    for p in m.passages_on_level(level):
        if getattr(p, 'a', None) is not None and getattr(p, 'b', None) is not None:
            passages.append([tuple(p.a), tuple(p.b)])
    return {'level': level, 'areas': areas, 'passages': passages}


def _xy(v, where):
    try:
        x, y = float(v[0]), float(v[1])
    except (TypeError, ValueError, IndexError, KeyError):
        raise PlotError('%s: not a point [x, y]: %r' % (where, v))
    if not (math.isfinite(x) and math.isfinite(y)):
        raise PlotError('%s: not finite: %r' % (where, v))
    return x, y


def check_episode(ep: Any, index: int = 0) -> Dict[str, Any]:
    """An episode record, checked: ``name`` (str), ``found`` (bool), ``start`` [x, y(, yaw)], ``path`` [[x, y], ...]
    (the path driven), ``visits`` [{x, y, status, rank, label, level}], ``objects`` [[x, y], ...] (where the object
    really is), optional ``found_at`` [x, y], ``level``, ``query``.  PlotError names the episode and the field."""
    if not isinstance(ep, dict):
        raise PlotError('episode %d: not an object' % index)
    name = str(ep.get('name', '') or ep.get('query', '') or 'episode %d' % index)
    where = 'episode %d (%s)' % (index, name)
    out = {'name': name, 'found': bool(ep.get('found', False)), 'level': str(ep.get('level', '') or ''),
           'query': str(ep.get('query', '') or name)}
    if 'start' not in ep:
        raise PlotError('%s: start: missing' % where)
    out['start'] = _xy(ep['start'], where + ': start')
    for key in ('path', 'objects'):
        v = ep.get(key, [])
        if not isinstance(v, list):
            raise PlotError('%s: %s: not a list of [x, y]' % (where, key))
        out[key] = [_xy(p, '%s: %s[%d]' % (where, key, i)) for i, p in enumerate(v)]
    visits = ep.get('visits', [])
    if not isinstance(visits, list):
        raise PlotError('%s: visits: not a list' % where)
    out['visits'] = []
    for i, v in enumerate(visits):
        if not isinstance(v, dict):
            raise PlotError('%s: visits[%d]: not an object' % (where, i))
        x, y = _xy((v.get('x'), v.get('y')), '%s: visits[%d]' % (where, i))
        out['visits'].append({'x': x, 'y': y, 'status': str(v.get('status', 'pending')),
                              'rank': int(v.get('rank', i + 1) or i + 1), 'label': str(v.get('label', '')),
                              'level': str(v.get('level', '') or '')})
    out['found_at'] = _xy(ep['found_at'], where + ': found_at') if ep.get('found_at') is not None else None
    return out


def episode_plot(episode: Dict[str, Any], floor: Dict[str, Any], out_path: str, inputs: Sequence[str] = (),
                 index: int = 0) -> str:
    """One episode on its floor plan: areas, passages, start, path driven, visited nodes by outcome, the object."""
    ep = check_episode(episode, index)
    if not isinstance(floor, dict) or not floor.get('areas'):
        raise PlotError('episode %d (%s): no floor plan' % (index, ep['name']))
    xs = [p[0] for a in floor['areas'] for p in a['polygon']]
    ys = [p[1] for a in floor['areas'] for p in a['polygon']]
    w, h = max(xs) - min(xs), max(ys) - min(ys)
    fig = _figure(min(14.0, 2.0 + w / 3.0), min(11.0, 1.5 + h / 3.0))
    ax = fig.add_subplot(1, 1, 1)
    for a in floor['areas']:
        poly = list(a['polygon']) + [a['polygon'][0]]
        ax.plot([p[0] for p in poly], [p[1] for p in poly], color=rgb('structure' if a['structure'] else 'room'),
                linewidth=0.8 if a['structure'] else 1.2, zorder=1)
        if not a['structure']:
            cx = sum(p[0] for p in a['polygon']) / len(a['polygon'])
            cy = sum(p[1] for p in a['polygon']) / len(a['polygon'])
            ax.text(cx, cy, a['name'], fontsize=7, color=rgb('area_name'), ha='center', va='center', alpha=0.6,
                    zorder=2)
    for pa, pb in floor.get('passages', []):
        ax.plot([pa[0], pb[0]], [pa[1], pb[1]], color='0.55', linewidth=3.0, solid_capstyle='butt', zorder=1)
    if ep['path']:
        pts = [ep['start']] + ep['path']
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=rgb('plan'), linewidth=2.0, zorder=3,
                label='path driven')
    lv = ep['level']
    others = [v for v in ep['visits'] if lv and v['level'] and lv not in v['level'].split(';')]
    ep['visits'] = [v for v in ep['visits'] if v not in others]    # nodes of other levels: counted in the title
    for v in ep['visits']:
        ax.scatter([v['x']], [v['y']], s=70, color=status_rgb(v['status']), edgecolors='k', linewidths=0.6,
                   zorder=4)
        ax.annotate('#%d %s' % (v['rank'], v['status'].replace('_', ' ')), (v['x'], v['y']), fontsize=7,
                    xytext=(4, 4), textcoords='offset points', zorder=5)
    for o in ep['objects']:
        ax.scatter([o[0]], [o[1]], s=160, marker='*', color=rgb('found') if ep['found'] else rgb('passage_closed'),
                   edgecolors='k', linewidths=0.6, zorder=6)
    if ep['found_at'] is not None:
        ax.scatter([ep['found_at'][0]], [ep['found_at'][1]], s=220, facecolors='none', edgecolors=rgb('found'),
                   linewidths=2.0, zorder=6, label='found here')
    ax.scatter([ep['start'][0]], [ep['start'][1]], s=90, marker='s', color=rgb('robot'), edgecolors='k', zorder=6,
               label='start')
    # legend of the outcomes that occur
    seen = []
    for v in ep['visits']:
        if v['status'] not in seen:
            seen.append(v['status'])
    for st in seen:
        ax.scatter([], [], s=60, color=status_rgb(st), edgecolors='k', label=st.replace('_', ' '))
    ax.scatter([], [], s=120, marker='*', color=rgb('found') if ep['found'] else rgb('passage_closed'),
               edgecolors='k', label='the object (truth)')
    ax.set_aspect('equal')
    ax.set_xlabel('x (m)')
    ax.set_ylabel('y (m)')
    ax.set_title('%s - %s%s%s' % (ep['query'], 'found' if ep['found'] else 'NOT found',
                                  (' (level %s)' % ep['level']) if ep['level'] else '',
                                  '; %d answer node(s) on other levels' % len(others) if others else ''))
    ax.legend(loc='upper left', bbox_to_anchor=(1.01, 1.0), fontsize=8)
    fig.tight_layout()
    return save_png(fig, out_path, inputs)


def slug(text: str) -> str:
    s = re.sub(r'[^A-Za-z0-9]+', '_', str(text)).strip('_').lower()
    return s[:40] or 'episode'


def episode_plots(episodes: Sequence[Dict[str, Any]], floors, out_dir: str, inputs: Sequence[str] = ()) -> List[str]:
    """:func:`episode_plot` of every episode as ``OUT/episode_NNN_<query>.png``; ``floors`` maps a level to its
    :func:`floor_plan` (an episode without ``level`` takes the only / first one)."""
    _out_dir(out_dir)
    if not floors:
        raise PlotError('no floor plan given')
    out = []
    for i, ep in enumerate(episodes):
        lv = str(ep.get('level', '') or '') if isinstance(ep, dict) else ''
        floor = floors.get(lv) if lv else None
        if floor is None:
            if lv:
                raise PlotError('episode %d: level %r has no floor plan (have: %s)' % (i, lv, ', '.join(floors)))
            floor = floors[sorted(floors)[0]]
        name = ep.get('query') or ep.get('name') if isinstance(ep, dict) else ''
        path = os.path.join(out_dir, 'episode_%03d_%s.png' % (i + 1, slug(name or '')))
        out.append(episode_plot(ep, floor, path, inputs, index=i))
    return out


def plots_available(out_dir: str = '') -> Optional[str]:
    """None when plots can be drawn into ``out_dir``, else why not (matplotlib missing, ``out_dir`` a file): a
    CLI's clear error before a long run."""
    if out_dir and os.path.exists(out_dir) and not os.path.isdir(out_dir):
        return '%s: exists and is not a directory' % out_dir
    try:
        import matplotlib  # noqa: F401
    except ImportError as e:
        return 'matplotlib is not installed (%s): apt-get install python3-matplotlib or pip install "matplotlib<3.8"' \
            % e
    return None


def search_record(name: str, query: str, start, trace, result, goals, level: str = '') -> Dict[str, Any]:
    """The episode record of one simulated search for :func:`episode_plot`: ``start`` (x, y, ...), ``trace`` the
    points driven, ``result`` an executive ``SearchResult`` (found, visits, detection), ``goals`` the world
    objects (x, y) of the episode."""
    visits = [{'x': v.node.x, 'y': v.node.y, 'status': v.status, 'rank': v.node.rank or i + 1,
               'label': v.node.label, 'level': v.node.level} for i, v in enumerate(result.visits)]
    det = result.detection
    found_at = list(det.position[:2]) if result.found and det is not None and det.position is not None else None
    return {'name': name, 'query': query, 'found': bool(result.found), 'level': str(level),
            'start': [float(start[0]), float(start[1])], 'path': [[float(p[0]), float(p[1])] for p in trace],
            'visits': visits, 'objects': [[float(g[0]), float(g[1])] for g in goals], 'found_at': found_at}
