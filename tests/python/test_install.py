"""`cmake --install build --prefix P` puts the package into P's site-packages (the posix_prefix scheme's platlib),
where a fresh python3 imports it and finds the installed plugins (not the build tree's)."""
import shutil
import subprocess
import sys
import sysconfig

import pytest

from conftest import BUILD, CONFIGS


@pytest.mark.skipif(shutil.which("cmake") is None, reason="needs cmake")
def test_install_into_a_prefix(tmp_path):
    prefix = tmp_path / "prefix"
    done = subprocess.run(["cmake", "--install", str(BUILD), "--prefix", str(prefix)], capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    site = sysconfig.get_path("platlib", "posix_prefix", vars={"platbase": str(prefix), "base": str(prefix)})
    code = ("import drillsim, sys; "
            "print(drillsim.__file__); print(drillsim.plugin('coulomb')['path']); "
            f"s = drillsim.Study.from_toml(r'{CONFIGS / 'quickstart.toml'}'); "
            "s.set('solver.samples', 50).set('solver.duration', 2.0); "
            "print(s.run(progress=False).summary['base']['samples'])")
    env = {"PATH": "/usr/bin:/bin", "PYTHONPATH": site}
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    module, plugin, samples = run.stdout.split()
    assert module.startswith(str(prefix)) and plugin.startswith(str(prefix))
    assert float(samples) == 50
