"""User text (configuration, source and file names, notes) written into an exported XML file. Pure, stdlib.

XML 1.0 (W3C, 5th ed., 2008) §2.2 allows only Tab, LF, CR and U+0020-U+D7FF, U+E000-U+FFFD and U+10000-U+10FFFF
as characters; §2.4 reserves ``<`` and ``&`` in character data (and ``>`` in ``]]>``); §2.5 forbids ``--`` inside
a comment and a comment ending in ``-``. So a name goes into element text or an attribute, escaped (``text``,
``attr``), and a comment carries only text passed through ``comment``, in which ``--`` cannot occur.
"""

from __future__ import annotations

import re
from xml.sax.saxutils import escape, quoteattr

# every character XML 1.0 §2.2 does not allow (lone surrogates included)
_NOT_XML = re.compile("[^\t\n\r\u0020-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def allowed(s: str) -> str:
    """``s`` with every character XML cannot carry replaced by U+FFFD (the replacement character)."""
    return _NOT_XML.sub("\ufffd", s)


def text(s: str) -> str:
    """``s`` as element content: ``&``, ``<`` and ``>`` escaped (so ``]]>`` cannot end anything), and CR as a
    character reference (a parser would read a bare one as LF, §2.11)."""
    return escape(allowed(s), {"\r": "&#13;"})


def attr(s: str) -> str:
    """``s`` as a quoted attribute value, quotes included."""
    return quoteattr(allowed(s))


def comment(s: str) -> str:
    """``s`` for the inside of a comment: every hyphen followed by a hyphen, or last, gets a space after it, so
    neither ``--`` nor a final ``-`` (which would make ``--->``) can occur."""
    return re.sub(r"-(?=-|$)", "- ", allowed(s))
