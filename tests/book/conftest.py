"""The book's own machinery (``book/_support``): importable here as it is from the chapters."""

from __future__ import annotations

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
BOOK = REPO / "book"
if str(BOOK) not in sys.path:
    sys.path.insert(0, str(BOOK))
