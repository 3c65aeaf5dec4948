"""The functions that draw the paper's figures, one submodule per chapter group.

:mod:`wristlib.figures.fitting` draws Figure 3, :mod:`wristlib.figures.joints` Figures 5–8 and
:mod:`wristlib.figures.tracking` Figure 9. They take computed results and return Matplotlib
figures; they compute nothing that the rest of wristlib does not already provide. For the 3-D
figures, ``figure3_data`` and ``figure8_data`` return the numbers drawn, so that an interactive
rendering (the book's) shows the same figure. An argument they cannot draw raises
:class:`~wristlib.errors.WristlibError`, a ``ValueError``.
"""
