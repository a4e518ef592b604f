"""osmag_llm.evaluation.metrics on hand-computed cases: success@k, first-room accuracy, MRR, node hit, SR, SPL."""
import pytest

from osmag_llm.evaluation.metrics import (Episode, first_acceptable_rank, first_room_accuracy, label_matches,
                                          mean_reciprocal_rank, node_hit, nodes_visited_mean, per_kind, spl,
                                          success_at_k, success_rate)


def test_first_acceptable_rank():
    ranked = [("office 101", "1"), ("kitchen", "1"), ("2F restroom", "2")]
    assert first_acceptable_rank(ranked, ["kitchen"]) == 2
    assert first_acceptable_rank(ranked, ["2F restroom", "kitchen"]) == 2     # order of `rooms` does not matter
    assert first_acceptable_rank(ranked, ["lounge"]) is None
    assert first_acceptable_rank([], ["kitchen"]) is None
    # level constraint: the room must be on that level; multi-level rooms ("1;2") are on both
    assert first_acceptable_rank(ranked, ["kitchen"], "2") is None
    assert first_acceptable_rank([("stairs", "1;2")], ["stairs"], "2") == 1


def test_success_at_k_and_mrr_by_hand():
    ranks = [1, 2, None, 3]
    assert success_at_k(ranks, 1) == 0.25 == first_room_accuracy(ranks)
    assert success_at_k(ranks, 2) == 0.5
    assert success_at_k(ranks, 3) == 0.75
    assert success_at_k(ranks, 10) == 0.75
    # MRR = (1 + 1/2 + 0 + 1/3) / 4 = 11/24
    assert mean_reciprocal_rank(ranks) == pytest.approx(11.0 / 24.0)
    assert success_at_k([], 1) is None and mean_reciprocal_rank([]) is None
    with pytest.raises(ValueError):
        success_at_k(ranks, 0)


@pytest.mark.parametrize("obj,label,kind,want", [
    ("coffee machine", "coffee machine", "object", True),
    ("Coffee Machine", "coffee  machine", "object", True),
    ("chair", "office chair", "object", True),            # whole-word run
    ("chair", "armchair", "object", False),               # not a word of it
    ("TV", "TV", "object", True),
    ("TV", "TV screen, chairs", "viewpoint", True),
    ("screwdriver", "toolbox, screwdrivers, multimeter", "viewpoint", True),   # plural item
    ("box", "boxes", "object", True),
    ("battery", "spare batteries", "viewpoint", True),
    ("measuring cup", "cup, measuring tape", "viewpoint", False),  # words must be in one item, in order
    ("kitchen", "kitchen", "room", False),                # a bare room never names an object
    ("", "anything", "object", False),
])
def test_label_matches(obj, label, kind, want):
    assert label_matches(obj, label, kind) is want


def test_node_hit():
    nodes = [("lounge", "1", "object", "sofa"), ("kitchen", "1", "viewpoint", "fridge, kettles, toaster"),
             ("kitchen", "1", "object", "kettle")]
    assert node_hit(nodes, "kettle", ["kitchen"])
    assert not node_hit(nodes, "kettle", ["kitchen"], k=1)        # only the first node
    assert node_hit(nodes, "kettle", ["kitchen"], k=2)            # the viewpoint names it
    assert not node_hit(nodes, "kettle", ["pantry"])              # right label, wrong room
    assert not node_hit(nodes, "kettle", ["kitchen"], want_level="2")
    assert not node_hit(nodes, "sofa", ["kitchen"])


def test_per_kind_skips_not_applicable():
    recs = [("a", 1.0), ("a", 0.0), ("b", None), ("b", 1.0)]
    assert per_kind(recs, lambda r: r[0], lambda r: r[1]) == {"a": 0.5, "b": 1.0}
    assert per_kind([("c", None)], lambda r: r[0], lambda r: r[1]) == {"c": None}


def test_spl_worked_by_hand():
    eps = [Episode(True, 10.0, 12.5, 2),    # 10 / max(12.5, 10) = 0.8
           Episode(True, 8.0, 8.0, 1),      # the shortest path exactly: 1.0
           Episode(False, 5.0, 20.0, 6),    # failure: 0, however short
           Episode(True, 6.0, 4.0, 1)]      # p < l (odometry under-reads): capped at 1.0
    assert [e.spl_term() for e in eps] == [0.8, 1.0, 0.0, 1.0]
    assert spl(eps) == pytest.approx((0.8 + 1.0 + 0.0 + 1.0) / 4)   # 0.7
    assert success_rate(eps) == 0.75
    assert nodes_visited_mean(eps) == 2.5
    # SPL <= SR always
    assert spl(eps) <= success_rate(eps)


def test_spl_edge_cases():
    assert Episode(True, 0.0, 0.0).spl_term() == 1.0     # started at the goal, found it without driving
    assert Episode(True, 0.0, 3.0).spl_term() == 0.0     # l = 0 but drove 3 m
    assert Episode(True, 3.0, 9.0).spl_term() == pytest.approx(1.0 / 3.0)
    assert spl([]) is None and success_rate([]) is None
    with pytest.raises(ValueError):
        Episode(True, -1.0, 2.0)
    # two episodes worked by hand: (1 * 12/15 + 1 * 7/7) / 2 = 0.9
    assert spl([Episode(True, 12.0, 15.0), Episode(True, 7.0, 7.0)]) == pytest.approx(0.9)
