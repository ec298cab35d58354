"""Builds the compiled core qmp._qmp with the library's CMake (see pyproject.toml).

The CMake build directory is build/ at the repository root (the README's), or $QMP_BUILD_DIR: it
is configured with -DQMP_BUILD_PYTHON=ON and only the target qmp_python is built, so that a tree
built for the C++ already costs nothing more. $QMP_CMAKE_ARGS adds configure arguments.
"""

import glob
import os
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.path.abspath(os.environ.get("QMP_BUILD_DIR", os.path.join(ROOT, "build")))
        configure = [
            "cmake",
            "-S",
            ROOT,
            "-B",
            build_dir,
            "-DQMP_BUILD_PYTHON=ON",
            # the interpreter itself, not a virtual environment of it: the module is the same, and
            # the build tree stays valid for the tests of ctest once the environment is gone
            f"-DPython3_EXECUTABLE={getattr(sys, '_base_executable', sys.executable)}",
        ] + shlex.split(os.environ.get("QMP_CMAKE_ARGS", ""))
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.run(["cmake", "--build", build_dir, "--target", "qmp_python", "-j", jobs], check=True)
        built = glob.glob(os.path.join(build_dir, "python", "qmp", "_qmp*.so"))
        if len(built) != 1:
            raise RuntimeError(f"expected one _qmp module in {build_dir}/python/qmp, found {built}")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copy2(built[0], target)
        # the STEP/IGES exporter, a shared library of the C++ build, found beside the module ($ORIGIN)
        # (under its soname, libqmp_bspline_occt.so.MAJOR, the name the module asks for)
        for library in glob.glob(os.path.join(build_dir, "libqmp_bspline_occt.so.*")):
            if "." not in library.rsplit(".so.", 1)[1]:
                shutil.copy2(library, os.path.dirname(target), follow_symlinks=True)


setup(
    ext_modules=[Extension("qmp._qmp", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    # setuptools' own build files apart from CMake's (both under the git-ignored build/)
    options={"build": {"build_base": os.path.join("build", "setuptools")}},
)
