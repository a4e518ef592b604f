# osmag_llm: build, test and demo entry points (see docs/building.md).
#   make build     system packages, venvs and catkin_make (tools/setup.sh; idempotent)
#   make test      build, then every test suite (tools/run_tests.sh); last line: N passed, N failed, N skipped
#   make demo      build, then tools/demo.sh
#   make test-llm  opt-in: retrieval against a real local LLM (llama.cpp + gemma-3-270m; tools/test_llm.sh)
#   make clean     remove the catkin build/devel spaces, test results, logs (keeps the venvs, .ws/models)
#   make distclean remove all of .ws/ (venvs too)
SHELL := /bin/bash
.DEFAULT_GOAL := build
.PHONY: setup build test test-llm demo clean distclean

setup build:
	@bash tools/setup.sh

# A failed catkin_make does not stop the test run: tools/run_tests.sh counts it as a failed
# suite and still runs the suites that can run.
test:
	@bash tools/setup.sh deps venv hooks
	@bash tools/setup.sh build || true
	@bash tools/run_tests.sh

test-llm: setup
	@bash tools/test_llm.sh

demo: setup
	@if [ ! -f tools/demo.sh ]; then \
	  echo "make demo: tools/demo.sh does not exist yet (nothing to demo)"; exit 1; fi
	@bash tools/demo.sh

clean:
	rm -rf .ws/catkin/build .ws/catkin/devel .ws/catkin/install .ws/test_results .ws/logs .ws/ros_home

distclean:
	rm -rf .ws
