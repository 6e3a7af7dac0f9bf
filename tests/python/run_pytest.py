#!/usr/bin/env python3
"""Runs the Python module's pytest suite (tests/python) for CTest's python_test.

    run_pytest.py TESTDIR [pytest arguments...]

pytest missing: exit 1 under TERRAINFO_REQUIRE_TEST_DEPS=1 (bash setup.sh test installs
python3-pytest), else 77 (CTest's skip) with the reason printed.
"""
import os
import sys

try:
    import pytest
except ImportError:
    print("python_test: pytest not found (apt-get install python3-pytest, or bash setup.sh test)")
    sys.exit(1 if os.environ.get("TERRAINFO_REQUIRE_TEST_DEPS") == "1" else 77)

sys.exit(pytest.main(["-q", "-rs", "-p", "no:cacheprovider", sys.argv[1]] + sys.argv[2:]))
