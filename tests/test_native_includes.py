"""The C++ sources' quoted includes form no circle (scripts/check_includes.py), and the check
finds circles and includes of missing files where there are some."""

import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "scripts", "check_includes.py")


def check(folder):
    return subprocess.run([sys.executable, SCRIPT, str(folder)], capture_output=True, text=True, timeout=60)


def write(root, name, *includes):
    path = root / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("#pragma once\n" + "".join(f'#include "{i}"\n' for i in includes) + "#include <vector>\n")


def test_native_has_no_include_circle():
    r = check(os.path.join(ROOT, "native"))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "no include circle" in r.stdout


def test_a_circle_through_the_include_directories_is_named(tmp_path):
    # public header -> detail header -> public header, resolved through include/ and src/
    write(tmp_path, "include/coremorph/a.hpp", "detail/b.hpp")
    write(tmp_path, "src/detail/b.hpp", "detail/c.hpp")
    write(tmp_path, "src/detail/c.hpp", "coremorph/a.hpp")
    write(tmp_path, "src/a.cpp", "coremorph/a.hpp")  # includes the circle, is not on it
    write(tmp_path, "src/detail/d.hpp", "e.hpp")     # beside it: no circle
    write(tmp_path, "src/detail/e.hpp")
    r = check(tmp_path)
    assert r.returncode == 1, r.stdout
    circles = [line for line in r.stdout.splitlines() if line.startswith("include circle")]
    assert circles == ["include circle: include/coremorph/a.hpp -> src/detail/b.hpp -> src/detail/c.hpp -> "
                       "include/coremorph/a.hpp"], r.stdout


def test_a_header_that_includes_itself_and_a_missing_include_fail(tmp_path):
    write(tmp_path, "src/detail/self.hpp", "detail/self.hpp")
    r = check(tmp_path)
    assert r.returncode == 1 and "include circle: src/detail/self.hpp -> src/detail/self.hpp" in r.stdout, r.stdout
    (tmp_path / "src/detail/self.hpp").write_text('#include "detail/missing.hpp"\n')
    r = check(tmp_path)
    assert r.returncode == 1 and 'src/detail/self.hpp: #include "detail/missing.hpp" is no file' in r.stdout, r.stdout
    write(tmp_path, "src/detail/self.hpp")
    assert check(tmp_path).returncode == 0
