"""Semantic benchmarks from any osmAG map (ROS-free): ``osmag benchmark make MAP --seed N --out DIR``.

    from osmag_llm.benchmark import make_benchmark, write_benchmark
    b = make_benchmark("../shared/maps/shanghaitech_d2_1_2F_3F.osm", seed=11)
    write_benchmark(b, "/tmp/bench11", "../shared/maps/shanghaitech_d2_1_2F_3F.osm")

Independent of ``osmag_llm.retrieval`` (never imports it; the retriever never reads this package's tables).
Distributions and formats: docs/evaluation.md, "Benchmarks".
"""
from .errors import BenchmarkError
from .generator import Benchmark, make_benchmark
from .output import check_out_dir, write_benchmark

__all__ = ["BenchmarkError", "Benchmark", "make_benchmark", "check_out_dir", "write_benchmark"]
