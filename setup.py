"""The compiled kernels of the 1-D model, built when granulex is installed.

Everything else is declared in pyproject.toml. The extension is optional: without a C
compiler granulex installs all the same and the models evaluate their Python residuals with
complex-step Jacobians (a solution's provenance says which kernel it used).
"""

from setuptools import Extension, setup

setup(ext_modules=[Extension("granulex.models._fv1d_native", sources=["granulex/models/_native/fv1d_native.c"],
                             depends=["granulex/models/_generated/fv1d_kernels.h"], optional=True)])
