"""Evaluation (ROS-free): query sets, the paper's metrics, reports, and the retrieval evaluation run.

    from osmag_llm.evaluation import load_queries, evaluate_retrieval
    from osmag_llm.retrieval import Retriever
    qs = load_queries("maps/demo_building_queries.json")
    report = evaluate_retrieval(Retriever("maps/demo_building.osm"), qs, ks=(1, 3))
    print(report_markdown(report))

Metrics and their formulas: docs/evaluation.md.  CLI: ``osmag eval MAP QUERIES``.
"""
from .metrics import (Episode, first_acceptable_rank, label_matches, mean_reciprocal_rank, node_hit,
                      nodes_visited_mean, spl, success_at_k, success_rate)
from .queries import KINDS, Query, QueryFileError, check_against_map, load_queries, parse_queries
from .report import report_json, report_markdown
from .retrieval_eval import QueryScore, RetrievalReport, evaluate_retrieval, score_result

__all__ = ["Episode", "first_acceptable_rank", "label_matches", "mean_reciprocal_rank", "node_hit",
           "nodes_visited_mean", "spl", "success_at_k", "success_rate", "KINDS", "Query", "QueryFileError",
           "check_against_map", "load_queries", "parse_queries", "report_json", "report_markdown", "QueryScore",
           "RetrievalReport", "evaluate_retrieval", "score_result"]
