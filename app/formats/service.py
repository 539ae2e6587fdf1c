"""The formats use cases, one door: import (DATCOM, DAVE-ML, AVL) and export (DAVE-ML, JSBSim).

Each use case lives in its own module (``import_datcom``, ``import_daveml``, ``import_avl``, ``export``);
what they share is in ``common``. Every import writes through ``common.store``, the ingestion path.
"""

from __future__ import annotations

from collections.abc import Callable

from app.formats.common import ImportOptions, ImportResult, slug_ends, slugify
from app.formats.export import escape_comment, export_daveml, export_jsbsim, with_notes
from app.formats.export_mat import export_mat
from app.formats.import_avl import import_avl
from app.formats.import_datcom import import_datcom
from app.formats.import_daveml import import_daveml

IMPORTERS: dict[str, Callable[[bytes, str, ImportOptions, str], ImportResult]] = {
    "datcom": import_datcom, "daveml": import_daveml, "avl": import_avl}

__all__ = ["IMPORTERS", "ImportOptions", "ImportResult", "escape_comment", "export_daveml", "export_jsbsim", "export_mat",
           "import_avl", "import_datcom", "import_daveml", "slug_ends", "slugify", "with_notes"]
