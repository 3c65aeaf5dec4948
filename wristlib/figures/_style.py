"""Sizes that keep a figure's text legible in the book's text column.

The book's column is 688 px wide at a 1280 px window, and the notebooks' inline backend draws
at 100 dpi: a figure up to :data:`COLUMN_WIDTH_IN` wide is shown at its own size, a wider one is
scaled down and its text with it. :data:`LEGEND_PT` at that size is 14.6 px, no smaller than the
body's smallest text (code and outputs, 14 px).
"""

#: The widest figure (inches) that the book's column shows unscaled at 100 dpi.
COLUMN_WIDTH_IN = 6.8
#: The legends' font size (points).
LEGEND_PT = 10.5
