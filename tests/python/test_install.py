"""The main job's install step: `cmake --install BUILD --component python` puts the module where
the system Python finds it (here under a DESTDIR), and it imports from any directory."""
import os
import subprocess
import sys
import sysconfig
from pathlib import Path


def test_install_component_puts_the_module_in_the_site_directory(tmp_path):
    env = dict(os.environ, DESTDIR=str(tmp_path / "root"))
    subprocess.run(["cmake", "--install", os.environ["CSPZ_BUILD_DIR"], "--component", "python"], env=env, check=True,
                   capture_output=True)
    site = tmp_path / "root" / Path(sysconfig.get_path("platlib")).relative_to("/")
    assert [p.name.split(".")[0] for p in site.iterdir()] == ["cspz"]
    env = dict(os.environ, PYTHONPATH=str(site))
    run = subprocess.run([sys.executable, "-c", "import cspz; print(cspz.__file__)"], cwd="/", env=env,
                         capture_output=True, text=True, check=True)
    assert run.stdout.startswith(str(site))
