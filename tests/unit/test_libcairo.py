"""libcairo found by its usual name: cairocffi imported without running a process."""

import subprocess
import sys

import pytest

from lsyspipe.pictures import libcairo

from ..conftest import SPECS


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
        "from lsyspipe.pictures import libcairo\n"
        "cairo = libcairo.cairocffi()\n"
        "assert ctypes.util.find_library is asked and cairo.find_library is asked\n"
        "print(cairo.cairo_version_string())\n"
    )
    assert in_a_fresh_python(script) == in_a_fresh_python(
        "import cairocffi; print(cairocffi.cairo_version_string())"
    )


def test_cairocffi_is_imported_once():
    assert libcairo.cairocffi() is libcairo.cairocffi() is sys.modules["cairocffi"]


MISSING_CAIRO = """
import sys
import cffi
import ctypes

def missing(self, name, *args, **kwargs):  # what a machine without libcairo answers
    raise OSError(f"cannot load library '{name}': {name}: cannot open shared object file")

cffi.FFI.dlopen = missing
real = ctypes.CDLL

class CDLL(real):
    def __init__(self, name, *args, **kwargs):
        if name and "cairo" in str(name):
            raise OSError(f"{name}: cannot open shared object file")
        super().__init__(name, *args, **kwargs)

ctypes.CDLL = CDLL
from lsyspipe import cli
sys.exit(cli.main(sys.argv[1:]))
"""


def test_a_machine_without_libcairo_is_told_how_to_install_it(tmp_path):
    script = tmp_path / "without_cairo.py"
    script.write_text(MISSING_CAIRO)
    command = [sys.executable, str(script), "render", str(SPECS / "koch-curve.yaml")]
    done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, check=False)
    assert done.returncode == 1, done.stderr
    [line] = done.stderr.splitlines()
    assert line.startswith("error: libcairo, the system library that draws lsyspipe's pictures")
    assert "apt-get install libcairo2" in line and "internal error" not in line
