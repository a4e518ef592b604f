"""Frames, levels, geometry helpers and the map -> osmag alignment."""
import math
import random

import pytest

from osmag_llm.align import Transform2D, estimate
from osmag_llm.map.geo import WGS84_A, WGS84_E2, LocalTangentPlane
from osmag_llm.map.levels import level_sort_key, same_level, sorted_levels, split_levels
from osmag_llm.map.stable_id import assign_ids, fnv1a64


def test_enu_matches_radii_of_curvature():
    lat0, lon0 = 31.1795, 121.591
    ltp = LocalTangentPlane(lat0, lon0)
    phi = math.radians(lat0)
    M = WGS84_A * (1 - WGS84_E2) / (1 - WGS84_E2 * math.sin(phi) ** 2) ** 1.5
    N = WGS84_A / math.sqrt(1 - WGS84_E2 * math.sin(phi) ** 2)
    x, y = ltp.forward(lat0 + math.degrees(10.0 / M), lon0)
    assert abs(x) < 1e-6 and abs(y - 10.0) < 1e-4
    x, y = ltp.forward(lat0, lon0 + math.degrees(10.0 / (N * math.cos(phi))))
    assert abs(x - 10.0) < 1e-4 and abs(y) < 2e-5     # east is x; a parallel curves slightly south
    assert ltp.forward(lat0, lon0) == (0.0, 0.0)


def test_inverse_roundtrip_to_a_tenth_of_a_millimetre():
    rnd = random.Random(1)
    for lat0 in (-60.0, 0.0, 31.18, 70.0):
        ltp = LocalTangentPlane(lat0, 121.0)
        for _ in range(50):
            x, y = rnd.uniform(-500, 500), rnd.uniform(-500, 500)
            lat, lon = ltp.inverse(x, y)
            fx, fy = ltp.forward(lat, lon)
            assert abs(fx - x) < 1e-4 and abs(fy - y) < 1e-4


def test_levels():
    assert split_levels("1;2") == ["1", "2"]
    assert split_levels(" 3 ; 3 ;") == ["3"]
    assert split_levels("") == []
    assert sorted_levels(["10", "2", "-1", "0.5", "B", "1"]) == ["-1", "0.5", "1", "2", "10", "B"]
    assert same_level("1", "1.0") and not same_level("1", "2")
    assert level_sort_key("x")[0] == 1


def test_fnv_reference_values():
    # FNV-1a 64 reference values (the C++ model must produce the same)
    assert fnv1a64("") == 0xCBF29CE484222325
    assert fnv1a64("a") == 0xAF63DC4C8601EC8C
    assert fnv1a64("foobar") == 0x85944171F73967E8


def test_stable_id_collisions_extend():
    keys = {"1": "k1", "2": "k2"}
    ids = assign_ids(keys, {"1": "o", "2": "o"})
    assert len(set(ids.values())) == 2 and all(len(v) == 7 for v in ids.values())
    same = assign_ids({"1": "k", "2": "k"}, {"1": "o", "2": "o"})
    assert len(set(same.values())) == 2


def test_align_recovers_transform():
    true = Transform2D(3.0, -2.0, math.radians(0.7), 1.0)
    rnd = random.Random(2)
    pts = [(rnd.uniform(-20, 20), rnd.uniform(-20, 20)) for _ in range(6)]
    obs = [true.apply(p) for p in pts]
    t, res = estimate(pts, obs)
    assert abs(t.x - 3.0) < 1e-9 and abs(t.y + 2.0) < 1e-9 and abs(t.yaw - math.radians(0.7)) < 1e-12
    assert max(res) < 1e-9
    back = t.inverse().apply(t.apply((1.0, 2.0)))
    assert abs(back[0] - 1.0) < 1e-9 and abs(back[1] - 2.0) < 1e-9
    ts, _ = estimate(pts, [Transform2D(0, 0, 0.1, 1.02).apply(p) for p in pts], with_scale=True)
    assert abs(ts.scale - 1.02) < 1e-9


def test_align_needs_two_points():
    with pytest.raises(ValueError):
        estimate([(0, 0)], [(1, 1)])
    with pytest.raises(ValueError):
        estimate([(0, 0), (0, 0)], [(1, 1), (2, 2)])


def _assign_ids_reference(keys, prefixes):
    """The plain statement of the id rule (every distinct key grows while any clash remains), for comparison."""
    unique = sorted(set((prefixes[e], keys[e]) for e in keys))
    full = {u: "%016x" % fnv1a64(u[1]) for u in unique}
    digits = {u: 6 for u in unique}
    while True:
        seen = {}
        for u in unique:
            seen.setdefault(u[0] + full[u][:digits[u]], []).append(u)
        grown = [u for us in seen.values() if len(us) > 1 for u in us if digits[u] < 16]
        for u in grown:
            digits[u] += 1
        if not grown:
            break
    base = {u: s if n == 0 else "%s~%d" % (s, n + 1) for s, us in seen.items() for n, u in enumerate(us)}
    out, groups = {}, {}
    for e in keys:
        groups.setdefault((prefixes[e], keys[e]), []).append(e)
    for u, members in groups.items():
        for n, e in enumerate(sorted(members, key=lambda i: (0, abs(int(i)), i))):
            out[e] = base[u] if n == 0 else "%s-%d" % (base[u], n + 1)
    return out


def test_stable_ids_of_many_keys_match_the_rule():
    """30,000 keys: dozens of six-digit clashes (birthday bound), duplicates, two prefixes."""
    rnd = random.Random(5)
    keys, prefixes = {}, {}
    for i in range(30000):
        e = str(rnd.randrange(-10 ** 6, 10 ** 6))
        keys[e] = "object|mug %d|1|%.7f,%.7f" % (rnd.randrange(40), rnd.uniform(30, 31), rnd.uniform(121, 122))
        if rnd.random() < 0.01:
            keys[e] = "object|dup|1|0.0,0.0"
        prefixes[e] = rnd.choice("ov")
    got = assign_ids(keys, prefixes)
    assert got == _assign_ids_reference(keys, prefixes)
    assert len(set(got.values())) == len(got) and any(len(v) > 7 and "-" not in v for v in got.values())
