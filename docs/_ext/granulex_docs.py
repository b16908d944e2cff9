"""Sphinx extension of the granulex documentation: what the build generates from the code,
so that it cannot drift from it.

* At the start of a build, every thesis figure of ``granulex figure`` (the FIGURES table of
  granulex.apps.figures) is drawn into ``docs/_generated/figures/`` (the Chapter 6 study
  figures from their stored results, docs/measurement_validation.json); the directive
  ``{granulex-gallery}`` shows them all, each with its description.
* The directive ``{granulex-examples}`` is the table of the bundled example scenes (name,
  geometry, model, title), read from the scenes themselves.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import Directive

FIGURES_DIR = Path(__file__).resolve().parent.parent / "_generated" / "figures"


def figure_file(number: str) -> Path:
    return FIGURES_DIR / f"figure_{number.replace('.', '_')}.png"


#: the stored results of the Chapter 6 studies (their figures rerun them in tens of minutes)
STUDY_RESULTS = Path(__file__).resolve().parent.parent / "measurement_validation.json"


def draw_figures(app) -> None:
    from granulex.apps.figures import FIGURES, figure
    from granulex.apps.measure.figures import FIGURES as STUDY_FIGURES
    from granulex.apps.progress import steps

    FIGURES_DIR.mkdir(parents=True, exist_ok=True)
    for number in steps(FIGURES, "docs: drawing the thesis figures"):
        figure(number, figure_file(number), STUDY_RESULTS if number in STUDY_FIGURES else None)


class GalleryDirective(Directive):
    """Every thesis figure the build drew, under its number and description."""

    def run(self):
        from granulex.apps.figures import FIGURES

        out = []
        for number, (_, _, what, *_) in FIGURES.items():
            section = nodes.section(ids=[f"figure-{number.replace('.', '-')}"])
            section += nodes.title(text=f"Fig. {number}: {what}")
            section += nodes.image(uri=f"_generated/figures/{figure_file(number).name}", alt=f"Fig. {number}")
            out.append(section)
        return out


class ExamplesDirective(Directive):
    """The bundled example scenes as a table: name, geometry, model, title."""

    def run(self):
        from granulex.io.examples import example_names, example_text

        table = nodes.table()
        group = nodes.tgroup(cols=4)
        table += group
        for width in (22, 12, 18, 48):
            group += nodes.colspec(colwidth=width)
        head = nodes.thead()
        group += head
        head += self._row(("example", "geometry", "model", "title"))
        body = nodes.tbody()
        group += body
        for name in example_names():
            d = tomllib.loads(example_text(name))
            model = d.get("solver", {}).get("model", "binary_mixture_1d" if "species" in d else "fully_developed_1d")
            body += self._row((name, d["geometry"]["type"], model, str(d.get("title", ""))))
        return [table]

    @staticmethod
    def _row(cells):
        row = nodes.row()
        for cell in cells:
            entry = nodes.entry()
            entry += nodes.paragraph(text=cell)
            row += entry
        return row


def setup(app):
    app.connect("builder-inited", draw_figures)
    app.add_directive("granulex-gallery", GalleryDirective)
    app.add_directive("granulex-examples", ExamplesDirective)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
