"""Builds the quadctl Python module (quadctl._quadctl) with setuptools.

Used by `pip install --no-build-isolation .` (pyproject.toml holds the metadata). Nothing is
downloaded: the headers come from the system.
- Eigen 3: $EIGEN3_INCLUDE_DIR, else `pkg-config --cflags eigen3`, else /usr/include/eigen3,
  /usr/local/include/eigen3 (Debian: libeigen3-dev).
- pybind11: $PYBIND11_INCLUDE_DIR, else the `pybind11` Python package if installed, else
  /usr/include or /usr/local/include (Debian: pybind11-dev).
- Python.h: the interpreter's own (Debian: python3-dev).
$QUADCTL_BUILD_JOBS compiles that many translation units at once (default 1).
"""

import os
import shlex
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


def _first_dir(candidates, marker):
    for c in candidates:
        if c and os.path.isfile(os.path.join(c, *marker.split("/"))):
            return c
    return None


def eigen_include():
    candidates = [os.environ.get("EIGEN3_INCLUDE_DIR")]
    try:
        out = subprocess.run(["pkg-config", "--cflags-only-I", "eigen3"], capture_output=True,
                             text=True, check=False).stdout
        candidates += [flag[2:] for flag in shlex.split(out) if flag.startswith("-I")]
    except OSError:
        pass
    candidates += ["/usr/include/eigen3", "/usr/local/include/eigen3",
                   os.path.join(sys.prefix, "include", "eigen3")]
    found = _first_dir(candidates, "Eigen/Core")
    if found is None:
        sys.exit("quadctl: the Eigen 3 headers were not found (Debian/Ubuntu: apt-get install "
                 "libeigen3-dev), or set EIGEN3_INCLUDE_DIR to the folder holding Eigen/Core")
    return found


def pybind11_include():
    candidates = [os.environ.get("PYBIND11_INCLUDE_DIR")]
    try:
        import pybind11  # the pip/Debian (python3-pybind11) package, when there is one

        candidates.append(pybind11.get_include())
    except ImportError:
        pass
    candidates += [sysconfig.get_paths().get("include"), "/usr/include", "/usr/local/include",
                   os.path.join(sys.prefix, "include")]
    found = _first_dir(candidates, "pybind11/pybind11.h")
    if found is None:
        sys.exit("quadctl: the pybind11 headers were not found (Debian/Ubuntu: apt-get install "
                 "pybind11-dev), or set PYBIND11_INCLUDE_DIR to the folder holding "
                 "pybind11/pybind11.h")
    return found


class BuildExt(build_ext):
    def finalize_options(self):
        super().finalize_options()
        if self.parallel is None and os.environ.get("QUADCTL_BUILD_JOBS"):
            self.parallel = int(os.environ["QUADCTL_BUILD_JOBS"])

    def build_extensions(self):
        # Python.h must exist (Debian: python3-dev); say so instead of a compiler error.
        include = sysconfig.get_paths().get("include") or ""
        if not os.path.isfile(os.path.join(include, "Python.h")):
            sys.exit(f"quadctl: Python.h was not found in {include!r} (Debian/Ubuntu: apt-get "
                     f"install python3-dev)")
        super().build_extensions()


SOURCES = ["module.cpp", "bind_core.cpp", "bind_types.cpp", "bind_control.cpp",
           "bind_simulate.cpp"]

extension = Extension(
    "quadctl._quadctl",
    sources=[os.path.join("python", "src", s) for s in SOURCES],
    include_dirs=[os.path.join(HERE, "include"), eigen_include(), pybind11_include()],
    language="c++",
    # The CMake Release build's optimisation, no debug information (the module is large with
    # it), the same IEEE arithmetic as the C++ library (no -ffast-math, no FMA contraction
    # beyond the compiler's default on the target).
    extra_compile_args=["-std=c++17", "-O3", "-g0", "-DNDEBUG", "-fvisibility=hidden",
                        "-Wall", "-Wextra"],
)

# Scratch files under build/ (the CMake build folders are build/<preset>), none in the sources.
SCRATCH = os.path.join("build", "setuptools")
os.makedirs(os.path.join(HERE, SCRATCH), exist_ok=True)

setup(
    ext_modules=[extension],
    cmdclass={"build_ext": BuildExt},
    options={"build": {"build_base": SCRATCH}, "egg_info": {"egg_base": SCRATCH}},
)
