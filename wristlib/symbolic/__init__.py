"""SymPy twins of wristlib's numeric functions, for the chapters' derivations and identity tests.

One submodule per numeric module: :mod:`wristlib.symbolic.lie`, :mod:`wristlib.symbolic.conics`,
:mod:`wristlib.symbolic.joints`, :mod:`wristlib.symbolic.jacobian`. Import from the submodule:
``from wristlib.symbolic.lie import hat``. Bad input raises
:class:`~wristlib.errors.WristlibError`, a ``ValueError``.
"""

__all__: list[str] = []
