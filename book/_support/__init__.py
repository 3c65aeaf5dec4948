"""The book's machinery beside the chapters: the nbgrader course, the PDF edition and the
interactive figures.

Importable from the chapters (which run in ``book/``) and from the tests; excluded from the
book's own build in ``_config.yml``. ``wristlib`` holds the implementation only.
"""
