"""The real-LLM tier (make test-llm): needs OSMAG_LLM_BASE_URL (set by tools/test_llm.sh)."""
import os
import sys

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SRC = os.path.join(REPO, "src")
if SRC not in sys.path:
    sys.path.append(SRC)
