"""Sphinx configuration: ``sphinx-build -b html docs docs/_build/html`` (extra ``docs``)."""
from planetherm import __version__

project = "planetherm"
author = "The planetherm developers"
copyright = "2026, The planetherm developers"
release = version = __version__
extensions = ["myst_parser", "numpydoc", "sphinx.ext.autodoc", "sphinx.ext.autosummary",
              "sphinx.ext.mathjax"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
autosummary_generate = True
numpydoc_show_class_members = False
numpydoc_validation_checks = set()
exclude_patterns = ["_build"]
html_theme = "alabaster"
suppress_warnings = ["myst.header"]
