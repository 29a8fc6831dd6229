site_name: farsa
site_description: A config-driven experiment compiler for evolutionary and adaptive robotics
docs_dir: docs
site_dir: outputs/site  # git-ignored with the rest of outputs/
strict: true
theme:
  name: material
  features: [navigation.sections, navigation.top, content.code.copy, search.highlight]
  palette: {primary: indigo}
markdown_extensions:
  - admonition
  - tables
  - toc: {permalink: true}
  - pymdownx.superfences
  - pymdownx.highlight
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options: {show_source: false, docstring_style: google, show_root_heading: true, members_order: source, show_signature_annotations: true, separate_signature: true}
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - The reach in ten minutes: tutorials/reach.md
      - A sweep and its plots: tutorials/sweep.md
      - The workbench: tutorials/workbench.md
      - Adding a sensor, a task, a network, an engine: tutorials/adding-a-component.md
      - Adding a robot: tutorials/adding-a-robot.md
      - A cluster: tutorials/cluster.md
  - Concepts:
      - The compiler: concepts/compiler.md
      - Contracts: concepts/contracts.md
      - Algorithms: concepts/algorithms.md
      - Neurons and networks: concepts/networks.md
      - Engines and speed: concepts/engines.md
      - The run log: concepts/run-log.md
      - Runs that survive: concepts/resume.md
      - Which genome is a run's result: concepts/selection.md
  - Guides:
      - Analysis and the workbench: guides/analysis.md
      - Scaling out: guides/scaling-out.md
      - Gymnasium and RL: guides/gymnasium.md
  - Studies:
      - Studies: studies/index.md
      - "The paper: Massera et al. 2014": studies/massera2014.md
      - Wheeled robots: studies/wheeled.md
      - Quality diversity: studies/quality-diversity.md
  - API reference:
      - farsa: reference/farsa.md
      - Interfaces: reference/interfaces.md
      - Analysis: reference/analysis.md
      - Registry and ranges: reference/registry.md
  - Tests and CI: development.md
