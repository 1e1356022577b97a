site_name: adaptarm
site_description: >-
  Adaptive computed-torque control of robot arms with on-line supervision of the
  adaptation's free parameters and of the sampling period (De la Sen & Almansa, 2002).
docs_dir: docs
site_dir: site
strict: true

# The scripts that regenerate README/docs tables live beside the pages; not site pages.
exclude_docs: |
  *.py

theme:
  name: material
  features:
    - content.code.copy
    - navigation.sections
    - navigation.top
    - search.highlight

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - Reproduce the paper: tutorials/reproduce.md
      - Your own URDF arm: tutorials/urdf-arm.md
      - A sweep: tutorials/sweep.md
      - A tune: tutorials/tune.md
      - The step API in your own loop: tutorials/step-api.md
      - MuJoCo as the plant: tutorials/mujoco.md
      - Your own motions, exciting ones: tutorials/motions.md
      - The controller live in the browser: tutorials/explore.md
  - Readings of the paper: readings.md
  - Design: design.md
  - Results: results.md
  - Paper reproduction: paper-reproduction.md
  - Robot descriptions: robots.md
  - Benchmarks: benchmarks.md
  - API reference:
      - Overview: api/index.md
      - Running: api/running.md
      - Configuration: api/config.md
      - Robots: api/robots.md
      - Trajectories and control kernels: api/control.md
      - Results and sweeps: api/results-sweep.md

markdown_extensions:
  - admonition
  - attr_list
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.superfences
  - tables
  - toc:
      permalink: true

hooks:
  - docs/hooks.py

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2
            merge_init_into_class: true

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
