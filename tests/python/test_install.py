"""`cmake --install` puts the package into the interpreter's layout under the prefix, where
it imports from anywhere and finds the installed plugins."""
import os
import re
import subprocess
import sys

from conftest import BUILD_DIR


def test_the_installed_package_imports_and_finds_its_plugins(tmp_path):
    prefix = tmp_path / "prefix"
    cmake = os.environ.get("DECANT_CMAKE_COMMAND", "cmake")
    subprocess.run([cmake, "--install", BUILD_DIR, "--prefix", str(prefix)], check=True, capture_output=True)
    cache = open(os.path.join(BUILD_DIR, "CMakeCache.txt")).read()
    site = prefix / re.search(r"^DECANT_PYTHON_INSTALL_DIR:STRING=(.*)$", cache, re.M).group(1)
    assert (site / "decant" / "__init__.py").exists() and (site / "decant" / "scenes" / "pour_water.json").exists()
    script = ("import decant; p = decant.plugins(); print(decant.__file__); print(*p['libraries'], sep='\\n');"
              "print('errors', len(p['errors'])); s = decant.Simulation(decant.scene_path()); s.step(2); print(s.steps)")
    env = dict(os.environ, PYTHONPATH=str(site), DECANT_PLUGIN_PATH="")
    out = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=env, check=True, capture_output=True,
                         text=True).stdout.splitlines()
    assert out[0].startswith(str(site / "decant"))
    libraries = out[1:-2]
    assert len(libraries) == 6 and all(lib.startswith(str(prefix)) for lib in libraries), libraries
    assert out[-2:] == ["errors 0", "2"]
