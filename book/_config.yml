title: "Robot Kinematics, Executable"
author: "The book's contributors"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: ["_build", "**.ipynb_checkpoints"]

execute:
  # Every build runs every notebook afresh, so a change in lib is never hidden by a cache.
  execute_notebooks: force
  timeout: 300
  allow_errors: false
  stderr_output: warn

parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist

bibtex_bibfiles:
  - references.bib

html:
  use_issues_button: false
  use_repository_button: false
  use_edit_page_button: false

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  thebe: false

sphinx:
  extra_extensions:
    - sphinx-mathjax-offline
  config:
    nb_render_markdown_format: myst
    numfig: true
    numfig_secnum_depth: 1
    bibtex_reference_style: author_year
    nb_execution_raise_on_error: true
    nb_execution_show_tb: true
    nb_merge_streams: true
    html_show_copyright: false
    suppress_warnings: ["mystnb.unknown_mime_type"]
