"""Sphinx configuration of mjship's documentation site: the README's sections and the API from the docstrings.

Build (CI does, warnings as errors): ``sphinx-build -W --keep-going -b html docs docs/_build/html``
after ``pip install 'mjship[docs]'``.  No internet is needed: no intersphinx, no remote images.
"""

from __future__ import annotations

import importlib.metadata as md

project = "mjship"
author = "The mjship authors"
release = md.version("mjship")
version = release
copyright = "The mjship authors, Apache-2.0"

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build"]
myst_heading_anchors = 3
myst_enable_extensions = ["colon_fence"]
# Nothing is suppressed: a broken internal link or cross-reference (myst.xref_missing) fails the build.

autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": True}
napoleon_numpy_docstring = True
napoleon_google_docstring = False

html_theme = "alabaster"
html_title = f"mjship {release}"
napoleon_use_ivar = True  # dataclass fields are documented once, as fields of the class
autodoc_inherit_docstrings = False  # Gymnasium's own docstrings are not ours to lint


# mjship's docstrings write a parameter as ``name : what it is`` (the description on the name's line,
# no type), where numpydoc reads the text after the colon as a type; and a paragraph may follow the
# list.  Rewrite both into numpydoc before napoleon reads them: ``name`` then the description
# indented, and a "Notes" heading before a trailing paragraph.
import re  # noqa: E402

_FIELD_SECTIONS = {"Parameters", "Other Parameters", "Attributes", "Keyword Arguments"}
_FIELD = re.compile(r"^(\*{0,2}[A-Za-z_][\w, .*]*?) : (.+)$")


def _numpydoc_fields(app, what, name, obj, options, lines):
    out, section, i = [], None, 0
    while i < len(lines):
        line = lines[i]
        underline = lines[i + 1] if i + 1 < len(lines) else ""
        if line.strip() and underline.strip() and set(underline.strip()) == {"-"}:
            section = line.strip()
            out += [line, underline]
            i += 2
            continue
        if section in _FIELD_SECTIONS and line and not line.startswith(" "):
            m = _FIELD.match(line)
            if m:
                out += [m.group(1), "    " + m.group(2)]
            else:  # a paragraph after the list ends it
                out += ["Notes", "-----", line]
                section = "Notes"
        else:
            out.append(line)
        i += 1
    lines[:] = out


def setup(app):
    app.connect("autodoc-process-docstring", _numpydoc_fields, priority=400)
