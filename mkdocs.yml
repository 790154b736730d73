site_name: slung-env
site_description: Two quadrotors carrying one cable-suspended payload in MuJoCo, with the AT-DEA fusion controller, a QP safety layer and RL training.
strict: true
# Every link and anchor checked; with strict, a broken one fails the build.
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
  not_found: warn
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_submodules: true
            show_source: false
            show_root_heading: true
            members_order: source
            merge_init_into_class: true
            show_if_no_docstring: false
            filters: ["!^_"]
            heading_level: 2
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tasks: tasks.md
  - Controllers: controllers.md
  - Safety layer: safety.md
  - Training: training.md
  - Training notes: training-notes.md
  - Evaluation: evaluation.md
  - Scaling out: scaling-out.md
  - Vector env: vector.md
  - Benchmarks: benchmarks.md
  - Robustness: robustness.md
  - Compiled model: compiled-model.md
  - Design: design.md
  - API:
      - slung_env.envs: api/envs.md
      - slung_env.vector: api/vector.md
      - slung_env.wrappers: api/wrappers.md
      - slung_env.safety: api/safety.md
      - slung_env.control: api/control.md
      - slung_env.scenarios: api/scenarios.md
      - slung_env.sim: api/sim.md
      - slung_env.model: api/model.md
      - slung_env.metrics: api/metrics.md
      - agents: api/agents.md
