"""Small helpers shared by test modules."""

from __future__ import annotations

import re


def strip_xml_comments(text: str) -> str:
    """A net without netconvert's header comment (which holds dates and paths)."""
    return re.sub(r"<!--.*?-->", "", text, flags=re.S).strip()
