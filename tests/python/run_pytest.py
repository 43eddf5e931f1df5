"""CTest entry of the Python tests: runs pytest on this folder against build/python.

pytest's exit code 5 ("no tests collected") means the suite did not load (a wrong folder, a
renamed file): that is reported as a setup failure, never as a pass. A missing pytest or numpy
is a setup failure too (scripts/install_deps.sh installs python3-pytest and python3-numpy).
"""
import os
import sys

NO_TESTS_COLLECTED = 5


def main() -> int:
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        import numpy  # noqa: F401
        import pytest
    except ImportError as error:
        print(f"python tests: setup failure: {error} (install python3-pytest python3-numpy)")
        return 1
    code = pytest.main(["-q", "-p", "no:cacheprovider", here])
    if code == NO_TESTS_COLLECTED:
        print(f"python tests: setup failure: pytest collected no tests in {here}")
        return 1
    return int(code)


if __name__ == "__main__":
    sys.exit(main())
