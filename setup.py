"""The compiled kernels of the 1-D model, built when granulex is installed.

Everything else is declared in pyproject.toml. The extension is optional: without a C
compiler granulex installs all the same and the models evaluate their Python residuals with
complex-step Jacobians (a solution's provenance says which kernel it used). The extension
records the SHA-256 of the sources it was built from, so a source checkout whose generated
kernels changed since is not served by a stale build (granulex.models.compiled).
"""

import hashlib
from pathlib import Path

from setuptools import Extension, setup

SOURCES = ["granulex/models/_native/fv1d_native.c", "granulex/models/_generated/fv1d_kernels.h"]
HERE = Path(__file__).resolve().parent
digest = hashlib.sha256(b"".join((HERE / f).read_bytes() for f in SOURCES)).hexdigest()

setup(ext_modules=[Extension("granulex.models._fv1d_native", sources=SOURCES[:1], depends=SOURCES[1:],
                             define_macros=[("SOURCES_SHA256", f'"{digest}"')], optional=True)])
