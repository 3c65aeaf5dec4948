# Jupyter Book 1 configuration of the wrist ellipsoid-joint book.
title: "The ellipsoid wrist joint"
author: "The wristlib authors"
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [".venv/*", "_build/*", ".pytest_cache/*", ".hypothesis/*", "**/.ipynb_checkpoints/*", "wristlib/*", ".ci/*", "tests/*", "bench/*", "data/*", "book/_support/*", "README.md", "CONTRIBUTING.md"]

execute:
  # Every chapter runs at build time and a failing cell fails the build. The cache keeps a warm
  # rebuild fast; `make test` clears it so that CI always executes everything afresh.
  execute_notebooks: cache
  cache: _build/.jupyter_cache
  timeout: 600
  allow_errors: false
  stderr_output: show

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - dollarmath
    - deflist
    - substitution

bibtex_bibfiles:
  - book/references.bib

html:
  use_issues_button: false
  use_repository_button: false
  use_edit_page_button: false
  use_download_button: true
  home_page_in_navbar: true
  # No launch buttons, no comments, no analytics: the book is read offline.
  comments:
    hypothesis: false
    utterances: false

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  jupyterhub_url: ""
  thebe: false
  colab_url: ""

latex:
  latex_documents:
    targetname: wrist-ellipsoid-joint.tex

sphinx:
  extra_extensions:
    - sphinx-mathjax-offline
    - sphinx_exercise
    - sphinx_proof
  local_extensions:
    paper_equations: book/_ext
    offline_assets: book/_ext
    # the instructors' table of run times, in words (see book/_ext/run_times.py)
    run_times: book/_ext
    # MyST-NB's folded inputs in the single-page build of the PDF edition
    singlehtml_nodes: book/_ext
    # plotly.js from the plotly wheel, served from _static on the pages with a 3-D figure
    _support.interactive: book
    # Exercises numbered chapter.exercise (5.2), the chapter's place in _toc.yml
    _support.numbering: book
    # The student HTML book (`make student`): solutions and the self-checks' outputs removed
    _support.student_book: book
    # {chapter-objectives}: the instructors' page collects each chapter's objectives
    _support.syllabus: book
  config:
    # Equations carry the paper's numbers (see book/_ext/paper_equations.py), not Sphinx's.
    math_numfig: false
    math_eqref_format: "({number})"
    numfig: true
    html_static_path: ["book/_static"]
    html_css_files: ["wristbook.css"]
    html_show_copyright: true
    html_last_updated_fmt: ""
    nb_execution_show_tb: true
    # A failing cell fails the build, with or without -W.
    nb_execution_raise_on_error: true
    nb_merge_streams: true
    # Markdown that a cell displays (tables of radii, eigenvalues) is parsed as MyST, which has
    # tables; CommonMark, the default, would show them as text.
    nb_render_markdown_format: myst
    bibtex_reference_style: author_year
    suppress_warnings: ["mystnb.unknown_mime_type"]
    mathjax3_config:
      tex:
        tags: none
    html_theme_options:
      use_download_button: true
      search_bar_text: "Search the book…"
