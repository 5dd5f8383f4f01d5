"""The documented way to use the module from another project: cmake --install into a prefix, then PYTHONPATH."""
import os
import subprocess
import sys
from pathlib import Path

import pytest


@pytest.mark.skipif("FRAMESIM_BUILD" not in os.environ, reason="needs the build directory (ctest sets FRAMESIM_BUILD)")
def test_cmake_install_puts_an_importable_package_and_the_cli_in_the_prefix(tmp_path):
    subprocess.run(["cmake", "--install", os.environ["FRAMESIM_BUILD"], "--prefix", str(tmp_path)], check=True,
                   capture_output=True)
    package = tmp_path / "lib" / "python3" / "dist-packages"
    assert (package / "framesim" / "__init__.py").exists()
    assert list((package / "framesim").glob("_framesim*.so"))
    assert (tmp_path / "bin" / "framesim").exists()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(package)
    out = subprocess.run([sys.executable, "-c", "import framesim; print(framesim.__file__); "
                          "print(framesim.frame_dof_count('affine'))"],
                         env=env, cwd=tmp_path, check=True, capture_output=True, text=True)
    file, dofs = out.stdout.split()
    assert Path(file).is_relative_to(package) and dofs == "12"
