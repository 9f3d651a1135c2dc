"""libcairo found by its usual name: cairocffi imported without running a process."""

import subprocess
import sys

import pytest

from lsyspipe import libcairo


def in_a_fresh_python(script):
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


@pytest.mark.skipif(libcairo.usual_name() is None, reason="libcairo has no usual name here")
def test_cairocffi_is_imported_without_a_process_and_loads_the_same_library():
    script = (
        "import ctypes.util, subprocess\n"
        "asked = ctypes.util.find_library\n"
        "def refused(*args, **kwargs):\n"
        "    raise AssertionError(f'a process was run: {args}')\n"
        "subprocess.Popen = refused\n"
        "from lsyspipe import libcairo\n"
        "cairo = libcairo.cairocffi()\n"
        "assert ctypes.util.find_library is asked and cairo.find_library is asked\n"
        "print(cairo.cairo_version_string())\n"
    )
    assert in_a_fresh_python(script) == in_a_fresh_python(
        "import cairocffi; print(cairocffi.cairo_version_string())"
    )


def test_cairocffi_is_imported_once():
    assert libcairo.cairocffi() is libcairo.cairocffi() is sys.modules["cairocffi"]
