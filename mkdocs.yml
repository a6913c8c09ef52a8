# The documentation site: `pip install -e '.[docs]' && mkdocs build --strict` (site/).
# MkDocs: docs/method.md is Markdown and is used as it is; mkdocstrings reads the numpy-style
# docstrings; mkdocs-gallery runs examples/gallery/ (sphinx-gallery's MkDocs equivalent).
# docs/hooks/: the maths rendered by KaTeX at build time (no script runs in the reader's
# browser, nothing is fetched), Sphinx roles in docstrings rendered as code, a check that no
# page keeps raw TeX or a raw role (a warning, so --strict fails), and the pages generated at
# build time (the CLI reference from the argparse parser, the bench's tables from its JSON).
site_name: dualgrasp
site_description: Planar two-finger grasp analysis with the dual-space test and the Grasp Stability Index, cross-checked against force-closure programs
repo_url: https://github.com/dualgrasp/dualgrasp
edit_uri: ""
docs_dir: docs
site_dir: site
strict: true
# docs/hooks/ is code, and KaTeX's script runs at build time only (docs/hooks/rendered.py).
exclude_docs: |
  hooks/
  assets/katex/katex.min.js
hooks:
  - docs/hooks/generated.py
  - docs/hooks/rendered.py
extra_css:
  - assets/katex/katex.min.css
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true
plugins:
  - search
  - gallery:
      examples_dirs: examples/gallery
      gallery_dirs: docs/generated/gallery
      filename_pattern: /plot_
      download_all_examples: false
      show_memory: false
      remove_config_comments: true
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            show_signature_annotations: false
            heading_level: 2
nav:
  - Home: index.md
  - User guide:
      - Planar shapes: guide/planar.md
      - Auditing your code: guide/auditing-your-code.md
      - n-contact grasps: guide/grasps.md
      - Meshes: guide/meshes.md
      - Benchmark scores: guide/scores.md
      - Comparison of measures: guide/compare.md
      - Auditing many shapes: guide/audit.md
      - Verification campaign: guide/verify.md
      - Input bounds and output safety: guide/safety.md
      - Performance: guide/performance.md
      - Reports: reports.md
      - Command-line reference: cli.md
  - The method: method.md
  - Gallery: generated/gallery
  - API reference:
      - Analysis and cross-check: api/compare.md
      - The paper's method: api/dual.md
      - Force-closure oracles: api/closure.md
      - Oracles and methods: api/methods.md
      - Diagnosis: api/diagnosis.md
      - Reports and figures: api/report.md
      - Shapes and files: api/geometry.md
      - Audits: api/audit.md
      - Configuration: api/config.md
