"""Experiment design, thesis Chapter 7: the design criteria of §7.1-§7.2 as unit-checked
functions (:mod:`granulex.apps.design.criteria`) and the figures that follow from them
(:mod:`granulex.apps.design.figures`). docs/design.md explains each criterion."""
