"""Matplotlib animations as HTML that plays with no network.

``FuncAnimation.to_jshtml()`` embeds every frame, but its player links Font Awesome 4 from a
CDN for the icons of its buttons. :func:`animation_html` drops that link and draws the buttons
with plain Unicode symbols, so the page asks for nothing outside itself.
"""

from __future__ import annotations

import re

from matplotlib.animation import Animation

__all__ = ["animation_html"]

_REMOTE_STYLESHEET = re.compile(r"<link[^>]*href=\"https?://[^\"]*\"[^>]*>", re.DOTALL)
_ICON = re.compile(r"<i class=\"fa ([a-z-]+)[^\"]*\"></i>")
# Symbols that common fonts (DejaVu, Liberation, Noto) all draw. Reverse playback uses the
# play icon flipped.
_SYMBOLS = {
    "fa-minus": "\u2212",
    "fa-plus": "+",
    "fa-fast-backward": "\u21e4",
    "fa-step-backward": "\u2039",
    "fa-play": "\u25b6",
    "fa-pause": "\u275a\u275a",
    "fa-step-forward": "\u203a",
    "fa-fast-forward": "\u21e5",
}


def animation_html(animation: Animation, **kwargs) -> str:
    """The animation as self-contained HTML (``to_jshtml`` without any remote asset).

    Parameters
    ----------
    animation : matplotlib.animation.Animation
    **kwargs
        Passed to ``Animation.to_jshtml`` (``fps``, ``embed_frames``, ``default_mode``).

    Returns
    -------
    str
        HTML with every frame embedded and no link outside itself.
    """
    html = _REMOTE_STYLESHEET.sub("", animation.to_jshtml(**kwargs))

    def symbol(match: re.Match) -> str:
        glyph = _SYMBOLS.get(match[1])
        if glyph is None:
            raise ValueError(f"the animation player uses an icon {match[1]!r} that has no "
                             "offline symbol; add one to book/_support/offline_html.py")
        if "fa-flip-horizontal" in match[0]:
            glyph = "\u25c0"
        return f"<span aria-hidden=\"true\">{glyph}</span>"

    html = _ICON.sub(symbol, html)
    if re.search(r"(src|href)=\"https?://", html):
        raise ValueError("the animation HTML still refers to the network")
    return html
