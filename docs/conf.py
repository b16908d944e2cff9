"""Sphinx configuration of the granulex documentation: ``sphinx-build -W docs docs/_build/html``
(needs the docs extra: ``pip install ".[docs]"``)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "_ext"))

project = "granulex"
author = "the granulex developers"
extensions = ["myst_parser", "sphinx.ext.autodoc", "granulex_docs"]
source_suffix = {".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_generated/*.md"]
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": False}
html_theme = "alabaster"
html_title = "granulex"
