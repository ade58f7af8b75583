# Jupyter Book 1.x configuration (jupyter-book>=1,<2; see `make book`).
#
# The lecture notebooks are not copied: book/lectures is a committed relative symlink to
# ../lectures, so _toc.yml refers to them as lectures/m<d>-<slug>/l<NN>-<slug>.
title: Nonlinear Vibrations — interactive companion
author: The nvlib authors
copyright: "2026"
logo: ""

# Only pages listed in _toc.yml are built (scratch notebooks in lectures/ are ignored).
only_build_toc_files: true
exclude_patterns:
  - _build
  - "**.ipynb_checkpoints"
  - "**/.ipynb_checkpoints/**"
  - "**/__pycache__"
  - Thumbs.db
  - .DS_Store

# Every notebook is executed on every build (`make book` also passes --all), in its own folder.
# A cell that raises fails the build (allow_errors: false, plus nb_execution_raise_on_error
# below, which does not depend on -W).
execute:
  execute_notebooks: force
  timeout: 600
  allow_errors: false
  run_in_temp: false
  stderr_output: show

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - deflist
    - dollarmath
    - linkify
    - substitution
    - tasklist

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  use_multitoc_numbering: true
  home_page_in_navbar: true
  extra_footer: ""

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  jupyterhub_url: ""
  colab_url: ""
  deepnote_url: ""
  thebe: false

sphinx:
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
  # book/_ext/dedupe_scripts.py: each script once per page (sphinx-thebe adds its inline
  # configuration twice, a JavaScript error on every page).
  local_extensions:
    dedupe_scripts: _ext/
  config:
    # Notebook cells: stop at the first error and fail the build; show the traceback.
    nb_execution_raise_on_error: true
    nb_execution_show_tb: true
    nb_merge_streams: true
    # $$...$$ inside a paragraph or list item is display maths (as in JupyterLab), not two
    # $'s (Jupyter Book passes only some `parse:` keys on to Sphinx, so it is set here)
    myst_dmath_double_inline: true
    # Markdown printed by a code cell (display(Markdown(...))) is parsed as MyST, so its
    # $...$ maths is typeset as in the lecture's own markdown (commonmark left it raw TeX)
    nb_render_markdown_format: myst
    # Figures as PNG (matplotlib's inline default), preferred over SVG should both exist.
    nb_mime_priority_overrides:
      - [html, image/png, 35]
    # API reference (book/reference.md): numpydoc-style docstrings via napoleon.
    autodoc_member_order: bysource
    autodoc_typehints: description
    autodoc_default_options:
      members: true
      show-inheritance: true
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    napoleon_use_rtype: false
    napoleon_preprocess_types: true
    # Offline viewing: MathJax 3, RequireJS and the ipywidgets HTML manager are served from
    # _build/html/_vendor/ (fetched from the npm registry and copied there by `make book`;
    # kept out of _static/, which Jupyter Book loads wholesale). Paths are relative to
    # _static/. Without `make book` these files are missing: serve the pages over http.
    mathjax_path: ../_vendor/mathjax/tex-chtml.js
    nb_ipywidgets_js:
      ../_vendor/requirejs/require.js: {}
      ../_vendor/widgets-setup.js: {}
      ../_vendor/html-manager/embed-amd.js: {}
