#!/usr/bin/env python3
"""Differential check of the C++ and Python map models on a fuzz corpus (or any files): for each file both must
refuse it (same error, or both "not well-formed XML") or both load it (same canonical model, same warnings).

    PATH=/usr/bin:$PATH python3 test/fuzz/differential_corpus.py [--bin DIR] FILE_OR_DIR...

Prints one line per disagreement and a summary; exit 1 when any.  Uses the comparison of
test/python/test_map_agreement.py.
"""
import argparse
import os
import signal
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(REPO, "src"))
sys.path.insert(0, os.path.join(REPO, "test", "python"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", help="directory of osmag_dump (default: the agreement test's search)")
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds per file for the Python model")
    ap.add_argument("paths", nargs="+")
    args = ap.parse_args()
    if args.bin:
        os.environ["OSMAG_LLM_BIN_DIR"] = args.bin
    import test_map_agreement as T  # noqa: E402  (reads OSMAG_LLM_BIN_DIR at import)
    from osmag_llm.map.canonical import dump_model
    if T.DUMP is None:
        sys.exit("osmag_dump not found")
    files = []
    for p in args.paths:
        if os.path.isdir(p):
            files += sorted(os.path.join(p, f) for f in os.listdir(p) if not f.startswith("."))
        else:
            files.append(p)

    def alarm(*_):
        raise TimeoutError()
    signal.signal(signal.SIGALRM, alarm)
    stats = {"loaded": 0, "refused": 0, "disagree": 0, "python_timeout": 0}
    for f in files:
        try:
            signal.setitimer(signal.ITIMER_REAL, args.timeout)
            try:
                m, err = T._py_outcome(f)
                py = dump_model(m) if m is not None else None
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0)
        except TimeoutError:
            stats["python_timeout"] += 1
            print("PYTHON TIMEOUT %s" % f)
            continue
        except Exception as e:  # a Python crash on the input (not a MapError) is a finding too
            stats["disagree"] += 1
            print("PYTHON %s %s: %s" % (type(e).__name__, f, e))
            continue
        try:
            if err is not None:
                stats["refused"] += 1
                T.assert_errors_agree(f, err, T._cpp_error(f))
            else:
                stats["loaded"] += 1
                T.assert_models_agree(py, T._cpp_model(f))
                assert T._cpp_warnings(f) == T._py_warnings(m), "warnings differ"
        except AssertionError as e:
            stats["disagree"] += 1
            print("DISAGREE %s: %s" % (f, str(e)[:300].replace("\n", " ")))
    print("%d files: %s" % (len(files), ", ".join("%s %d" % kv for kv in sorted(stats.items()))))
    return 1 if stats["disagree"] else 0


if __name__ == "__main__":
    sys.exit(main())
