# The documentation site: the pages in docs/ and an API reference generated
# from the docstrings. `mkdocs build --strict` (run by tests/integration/test_docs.py)
# fails on any warning; `mkdocs serve` previews it.
site_name: morphwing
site_description: Flight dynamics and actuator loads of morphing-wing aircraft
docs_dir: docs
site_dir: site
strict: true
theme:
  name: mkdocs
nav:
  - Home: index.md
  - Workflows:
      - Steady analysis: workflows/steady-analysis.md
      - Your own aircraft: workflows/own-aircraft.md
      - Flying a maneuver: workflows/maneuver.md
      - Loads at an instant: workflows/loads.md
      - Sweeps on a cluster: workflows/sweeps.md
      - Closing the loop: workflows/closing-the-loop.md
      - The unsteady lattice: workflows/unsteady.md
      - Servos, springs and sizing: workflows/drives.md
      - Worked examples: examples.md
  - Reference:
      - Physics: physics.md
      - Aircraft file: aircraft-format.md
      - Maneuver file: maneuver-format.md
      - Outputs: outputs.md
      - Stability and modes: stability.md
      - The gull-wing: gull-wing.md
      - The paper's study: paper-reproduction.md
      - Architecture: ARCHITECTURE.md
  - API:
      - Aircraft and files: api/aircraft.md
      - Aerodynamics: api/aero.md
      - Flight, trim and loads: api/flight.md
      - Simulation: api/simulation.md
      - Stability: api/stability.md
      - Sweeps: api/sweep.md
      - Actuator sizing and structural modes: api/sizing.md
      - Errors: api/errors.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            extensions:
              - scripts/griffe_roles.py:SphinxRoles
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            members_order: source
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
