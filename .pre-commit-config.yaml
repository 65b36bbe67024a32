# Hooks run from PyPI packages (language: python), not hook repositories: nothing here
# fetches from elsewhere. `pre-commit install` once, or `pre-commit run --all-files`.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check --force-exclude
        language: python
        additional_dependencies: ["ruff==0.17.7"]
        types_or: [python, pyi]
      - id: snakefmt
        name: snakefmt
        entry: snakefmt --check
        language: python
        additional_dependencies: ["snakefmt==2.1.0"]
        files: (^Snakefile$|\.smk$)
      - id: codespell
        name: codespell
        entry: codespell
        language: python
        additional_dependencies: ["codespell==2.4.3"]
        types_or: [python, markdown, yaml]
