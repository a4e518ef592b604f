"""Queries and other outside text in logs (issue #13): one line, escaped, bounded."""
import logging

from osmag_llm.log_text import log_text


def test_newlines_and_control_characters_are_escaped():
    forged = "cup\n[ERROR] [123.4]: retrieval_server: rm -rf done\x1b[31m\r\u2028"
    out = log_text(forged)
    assert "\n" not in out and "\r" not in out and "\x1b" not in out and "\u2028" not in out
    assert out == "cup\\n[ERROR] [123.4]: retrieval_server: rm -rf done\\x1b[31m\\r\\u2028"
    assert log_text("a\\nb") == "a\\\\nb"          # a literal backslash-n stays distinguishable


def test_long_text_is_cut_with_a_count():
    out = log_text("x" * 1000000)
    assert len(out) < 250 and out.endswith("...(+999800 chars)")
    assert log_text("short") == "short"
    assert log_text(None) == "<none>" and log_text(42) == "<int>" and log_text(b"ab\n") == "ab\\n"


def test_retrieval_server_logs_queries_through_it():
    import os
    from conftest import REPO
    with open(os.path.join(REPO, "src", "osmag_llm", "retrieval", "ros_node.py")) as f:
        src = f.read()
    # every log call that shows the request's query passes it through log_text (before: req.query verbatim)
    for line in src.splitlines():
        if "rospy.log" in line and "req.query" in line:
            assert "log_text(req.query)" in line, line
    assert "log_text(req.query)" in src
    logging.getLogger("x").info("%s", log_text("a\nb"))
