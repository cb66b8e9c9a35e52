title: "Robot Kinematics, Executable"
author: "The book's contributors"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: ["_build", "**.ipynb_checkpoints"]

execute:
  # Executed through jupyter-cache, which keys a notebook on its code cells; the Makefile
  # empties the cache whenever lib or the lock changes (tools/execution_cache.py), so a
  # change in lib is never hidden by a cached output, and make pdf reuses what make book ran.
  execute_notebooks: cache
  # the watchdog: a cell that runs longer than this fails the build at once, naming the
  # notebook and the cell (the longest cell of the book takes a few seconds)
  timeout: 120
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

# The PDF edition (make pdf): xelatex, for the Unicode in the text (degrees, Greek letters)
latex:
  latex_engine: xelatex
  use_jupyterbook_latex: true
  latex_documents:
    targetname: book.tex

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  thebe: false

sphinx:
  recursive_update: true
  local_extensions:
    offline_assets: _ext
    print_edition: _ext
    zmq_wakeup: _ext  # the stall's fix: a send on a kernel's socket wakes a wait on it
    reading: _ext
    lib_reference: _ext  # autodoc and numpydoc, and lib's constants in the reference
  extra_extensions:
    - sphinx-mathjax-offline
  config:
    # jupyter-book's own list without sphinx_thebe, which loads its scripts from the network
    # on every page; live code belongs in JupyterLab (make lab), not in the page
    extensions:
      - sphinx_togglebutton
      - sphinx_copybutton
      - myst_nb
      - jupyter_book
      - sphinx_external_toc
      - sphinx_comments
      - sphinx.ext.intersphinx
      - sphinx_design
      - sphinx_book_theme
      - sphinx-mathjax-offline
      - sphinxcontrib.bibtex
      - sphinx_jupyterbook_latex
      - sphinx_multitoc_numbering
      - sphinx_exercise
      - offline_assets
      - print_edition
      - zmq_wakeup
      - reading
      - lib_reference
    # readable by assistive technology and on a phone: the theme's search and colour-mode
    # buttons named as they read (_templates), blocks that fit the column (_static/reading.css),
    # the citation list's entries list items (_ext/reading.py)
    templates_path: ["_templates"]
    html_static_path: ["_static"]
    html_css_files: ["reading.css"]
    # a display formula that scrolls in its own box becomes a Tab stop, a fold's button is named
    # by its claim, a long signature's arguments are a list (_static/reading.js)
    html_js_files: ["reading.js"]
    # no module index page: the lib reference is the index (its page lists every module)
    html_domain_indices: false
    # copy buttons on code only: every printed output had one too, 32 Tab stops before
    # chapter 1's first slider
    copybutton_selector: "div.cell_input div.highlight pre"
    nb_render_markdown_format: myst
    html_context:
      default_mode: light  # an empty mode makes the theme log an error on a first visit
    # Formulas stay out of the Tab order (MathJax 3 puts every one in it by default: 268 stops
    # before chapter 1's first slider); the math menu still opens on a right click or a long
    # press, and the accessibility explorer is off (README says so)
    mathjax3_config:
      options:
        menuOptions:
          settings:
            inTabOrder: false
    # the lib reference (appendix/lib_reference.md): every public name of each module, in
    # the order of its source; the types are the numpydoc sections', not the signatures'
    # annotations (which would be links to numpy's and Python's pages, off the book)
    autodoc_default_options:
      members: true
      undoc-members: true
      member-order: bysource
    autodoc_typehints: none
    toc_object_entries: false  # the page's contents list its modules, not its 400 names
    # a signature longer than this takes one line per argument (in the page and in print)
    python_maximum_signature_line_length: 72
    numpydoc_show_class_members: false  # autodoc lists a class's members itself
    numpydoc_class_members_toctree: false
    numfig: true
    numfig_secnum_depth: 1
    bibtex_reference_style: author_year
    nb_execution_raise_on_error: true
    nb_execution_show_tb: true
    nb_merge_streams: true
    # A panel offers the live widget and its static form (lib.widgets.Panel): Jupyter shows
    # the widget, the book's page the static form, which answers its sliders with no kernel.
    # The LaTeX builder (a lower number wins) takes a panel's widget view, whose stored state
    # holds its starting figure, over its static HTML form, and an animation's player
    # (text/html) over its text/plain fallback; print_edition turns both into images.
    nb_mime_priority_overrides:
      - ["html", "application/vnd.jupyter.widget-view+json", null]
      - ["latex", "application/vnd.jupyter.widget-view+json", 54]
      - ["latex", "text/html", 55]
    html_show_copyright: false
    suppress_warnings: ["mystnb.unknown_mime_type"]
    latex_use_xindy: false  # makeindex is part of TeX Live's base; xindy is another package
    latex_additional_files: ["_ext/latex/bbm.sty"]
    latex_elements:
      papersize: a4paper
      pointsize: 10pt
      # FreeSerif and FreeSans as Sphinx's xelatex default; DejaVu Sans Mono for code, since
      # outputs print box drawing and subscript letters that FreeMono lacks
      fontpkg: |
        \setmainfont{FreeSerif}[Extension=.otf, UprightFont=*, ItalicFont=*Italic,
          BoldFont=*Bold, BoldItalicFont=*BoldItalic]
        \setsansfont{FreeSans}[Extension=.otf, UprightFont=*, ItalicFont=*Oblique,
          BoldFont=*Bold, BoldItalicFont=*BoldOblique]
        \setmonofont{DejaVu Sans Mono}[Scale=0.9]
      preamble: |
        % tables ragged right and a size smaller, so that code names fit their columns
        \newcolumntype{T}{L}
        \AtBeginEnvironment{tabulary}{\small}
        % the introduction, printed between the contents and Part I, under its own heading
        \makeatletter
        \g@addto@macro\sphinxtableofcontents{\cleardoublepage\phantomsection
          \addcontentsline{toc}{chapter}{Introduction}\chapter*{Introduction}%
          \markboth{Introduction}{Introduction}}
        % Sphinx gathers the citations at the end, which is the References appendix: the list
        % goes under that heading instead of opening a chapter of its own
        \renewenvironment{sphinxthebibliography}[1]
          {\let\chapter\@gobbletwo\renewcommand{\bibname}{References}%
           \begin{thebibliography}{#1}}
          {\end{thebibliography}}
        \makeatother
      # code wraps at the margin, breaking even a long token rather than running off the page
      sphinxsetup: "verbatimwrapslines=true, verbatimforcewraps=true, verbatimmaxoverfull=0"
