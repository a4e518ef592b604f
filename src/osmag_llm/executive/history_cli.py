"""``osmag history MAP``: the observations merged into a map (what searches saw and missed) and the kept revisions
of the observations file; ``--revert N`` makes revision N current again (docs/executive.md, "Observations")."""
import os
import sys


def default_observations(map_path: str) -> str:
    base = map_path[:-4] if map_path.endswith('.osm') else map_path
    return base + '.observations.osm'


def add_parser(sub) -> None:
    sp = sub.add_parser('history', help='observations of a map (seen / missed by searches) and their revisions',
                        description='List the semantic nodes the observations file changed or added (last seen, '
                                    'last missed, missed count, seen by) and the kept revisions of the file; '
                                    '--revert N restores revision N (the current version is kept as a revision).')
    sp.add_argument('map', help='semantic-osmAG .osm file')
    sp.add_argument('--observations', metavar='FILE',
                    help='observations file (default: beside the map, MAP.observations.osm)')
    sp.add_argument('--revert', type=int, metavar='N', help='make revision N the current observations')
    sp.set_defaults(fn=cmd_history)


def cmd_history(args) -> int:
    from ..log_text import log_text
    from ..map.observations import MISSED_COUNT, list_observations, load_map_with_observations, missed_count, revert, \
        revisions
    obs = args.observations or default_observations(args.map)
    if args.revert is not None:
        try:
            src = revert(obs, args.revert, args.map)
        except OSError as exc:
            sys.stderr.write('osmag history: error: cannot revert %s to revision %d: %s: %s (the current version '
                             'is unchanged)\n' % (obs, args.revert, exc.filename or obs, exc.strerror or exc))
            return 1
        print('reverted %s to revision %d (%s)' % (obs, args.revert, src))
        return 0
    m = load_map_with_observations(args.map, obs)
    rows = list_observations(m)
    if not os.path.exists(obs):
        print('no observations file %s' % obs)
    print('%d observed node(s) in %s (map version %s)' % (len(rows), obs, m.content_hash[:12]))
    for d in rows:          # map text escaped (log_text): a label with a line break cannot forge a row
        d = dict((k, log_text(v)) for k, v in d.items())
        bits = []
        if d['last_seen']:
            bits.append('seen %s by %s' % (d['last_seen'], d['seen_by'] or '?'))
        missed = missed_count({MISSED_COUNT: d['missed_count']})
        if missed:          # as the retrieval counts it (a count that is no whole number >= 0 is none)
            bits.append('missed %d (last %s)' % (missed, d['last_missed']))
        if d['missed_items']:
            bits.append('not seen from here: %s (last %s)' % (d['missed_items'], d['last_missed']))
        print('  %-10s %-28s %-18s level %-4s (%s, %s): %s' % (d['id'], d['label'][:28], d['room'][:18],
                                                              d['level'], d['x'], d['y'], '; '.join(bits)))
    revs = revisions(obs)
    for n, path in revs:
        print('revision %d: %s (%d bytes)' % (n, path, os.path.getsize(path)))
    sys.stdout.flush()
    return 0
