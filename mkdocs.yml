# The documentation site: `make docs` builds it into site/ with --strict (any warning fails the
# build: a broken internal link, an unresolved cross-reference, a docstring griffe cannot parse).
# Why MkDocs and not Sphinx: docs/index.md, "About this site".
site_name: mrkit
site_description: The mathematics of Modern Robotics (Lynch & Park) with a Rust core and a NumPy API
copyright: MIT License, the mrkit developers
docs_dir: docs
site_dir: site
# The site is read from files as well as served: links end in .html and work without a server.
use_directory_urls: false
strict: true
# docs/_ext holds the build's own Python code (the griffe extension, the figure hook).
exclude_docs: |
  _ext/

theme:
  name: material
  # System fonts: the pages load nothing from other hosts (read offline from site/ too).
  font: false
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo

hooks:
  - docs/_ext/figures.py

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true

plugins:
  - search
  - autorefs
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            # Types come from the signatures (annotations, and the stubs of mrkit._core).
            docstring_options:
              warn_missing_types: false
            extensions:
              - docs/_ext/griffe_runtime.py:Runtime
            filters: public
            members_order: source
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            inherited_members: true
            merge_init_into_class: true
            show_if_no_docstring: true
            heading_level: 2

nav:
  - Home: index.md
  - Getting started: getting_started.md
  - The book, chapter by chapter:
      - book/index.md
      - "2 Configuration space": book/ch02.md
      - "3 Rigid-body motions": book/ch03.md
      - "4 Forward kinematics": book/ch04.md
      - "5 Velocity kinematics and statics": book/ch05.md
      - "6 Inverse kinematics": book/ch06.md
      - "7 Closed chains": book/ch07.md
      - "8 Dynamics of open chains": book/ch08.md
      - "9 Trajectory generation": book/ch09.md
      - "10 Motion planning": book/ch10.md
      - "11 Robot control": book/ch11.md
      - "12 Grasping and manipulation": book/ch12.md
      - "13 Wheeled mobile robots": book/ch13.md
  - How-to guides:
      - "Load a URDF and check it": howto/urdf.md
      - "IK with joint limits": howto/ik_limits.md
      - "Plan and time-scale a motion": howto/plan_and_time_scale.md
      - "Simulate a controller": howto/simulate_controller.md
      - "Pinocchio, OMPL and TOPP-RA data": howto/interop.md
  - User guide:
      - "Rigid-body motions": rigid_body.md
      - "Kinematics": kinematics.md
      - "Dynamics": dynamics.md
      - "Derivatives": derivatives.md
      - "Closed chains": closed_chains.md
      - "Trajectories": trajectory.md
      - "Motion planning": planning.md
      - "Control": control.md
      - "Grasping": grasping.md
      - "Mobile robots": mobile.md
      - "Symbolic dynamics": symbolic.md
      - "Robot models and URDF": robots.md
      - "Drawings": plotting.md
      - "The 3D viewer": viewer.md
      - "The exercise book": exercises.md
  - API reference:
      - api/index.md
      - mrkit: api/mrkit.md
      - mrkit.so3: api/so3.md
      - mrkit.se3: api/se3.md
      - mrkit.spatial: api/spatial.md
      - mrkit.inertia: api/inertia.md
      - mrkit.robots: api/robots.md
      - mrkit.urdf: api/urdf.md
      - mrkit.urdf_geometry: api/urdf_geometry.md
      - mrkit.closed_chains: api/closed_chains.md
      - mrkit.trajectory: api/trajectory.md
      - mrkit.planning: api/planning.md
      - mrkit.control: api/control.md
      - mrkit.grasp: api/grasp.md
      - mrkit.mobile: api/mobile.md
      - mrkit.symbolic: api/symbolic.md
      - "mrkit.plot and drawings": api/plot.md
      - mrkit.modern_robotics: api/modern_robotics.md
      - mrkit.exercises: api/exercises.md
      - mrkit.viewer: api/viewer.md
      - mrkit.errors: api/errors.md
      - Command line: api/cli.md
  - Migrating from modern_robotics:
      - migrating.md
      - "Deliberate differences": modern_robotics_differences.md
  - Contributors:
      - "Architecture and decisions": architecture.md
      - "Performance": performance.md
      - "Status by issue": status.md
