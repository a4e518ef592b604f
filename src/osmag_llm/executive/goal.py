"""What a FindObject goal asks (ROS-free): the object named in a query, and whether the goal's fields are usable
(BAD_GOAL before anything moves)."""
import math

from osmag_llm.detection.goal_check import MAX_OBJECT_CHARS


def object_of_query(query: str, room_names=()) -> str:
    """The object to look for in a query: fillers and levels removed, and a trailing room phrase ("in the kitchen")
    when it names one of ``room_names`` or shares a word with one: "find the pillow in the living room" -> "pillow".
    """
    from osmag_llm.retrieval.query import BadQuery, accept_room, parse_query, reject_rooms
    try:
        pq = parse_query(query)
    except BadQuery:
        return query.strip()
    names = [n.lower().replace('_', ' ') for n in room_names if n]
    room_words = set(w for n in names for w in n.split() if len(w) > 2)
    generic = {'room', 'rooms', 'area', 'the', 'floor', 'level'}
    for start, phrase in pq.candidates:
        low = phrase.lower()
        words = set(low.split())
        if any(low == n or low in n or n in low for n in names) or (words & room_words) - generic:
            accept_room(pq, start, phrase)
            break
    else:
        reject_rooms(pq)        # no tail names a room: "cup of coffee" stays whole
    return pq.object.strip() or query.strip()


def goal_problem(budget_rooms, budget_distance_m, timeout_s=0.0, object_name='') -> str:
    """'' when the goal is usable, else why not (BAD_GOAL): a budget or timeout that is not a finite number >= 0,
    or an object name longer than the detector takes (it goes to every detection goal and log line)."""
    for name, v in (('budget_rooms', budget_rooms), ('budget_distance_m', budget_distance_m),
                    ('timeout_s', timeout_s)):
        try:
            f = float(v)
        except (TypeError, ValueError):
            return '%s must be a number, got %r' % (name, v)
        if not math.isfinite(f) or f < 0:
            return '%s must be finite and >= 0 (0 = the default), got %r' % (name, v)
    if len(object_name or '') > MAX_OBJECT_CHARS:
        return 'object must be at most %d characters, got %d' % (MAX_OBJECT_CHARS, len(object_name))
    return ''
