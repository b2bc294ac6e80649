"""Jinja2 environment for the templates.

The templates live in the repository's top-level `templates/` (c/, python/, latex/). A wheel carries
them inside the package as `ikgen/templates/` (pyproject.toml force-includes them); an editable
install or a source checkout reads them from the repository.
"""

from __future__ import annotations

import os
from functools import lru_cache

import jinja2


class TemplatesNotFound(RuntimeError):
    """Neither the installed package nor the source tree holds the templates."""


def template_dir() -> str:
    here = os.path.dirname(os.path.abspath(__file__))
    packaged = os.path.join(os.path.dirname(here), "templates")  # <site-packages>/ikgen/templates
    source = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(here))), "templates")  # <repo>/templates
    for path in (packaged, source):
        if os.path.isdir(os.path.join(path, "python")):
            return path
    raise TemplatesNotFound(f"ikgen templates not found in {packaged} or {source}; reinstall ikgen")


@lru_cache(maxsize=1)
def _env() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(template_dir()),
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        undefined=jinja2.StrictUndefined,
        autoescape=False,
    )


def render(template: str, context: dict) -> str:
    return _env().get_template(template).render(**context)
