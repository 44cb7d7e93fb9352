# observa check as a pre-commit hook: the layouts a commit touches are judged
# against their [requirements] (exit 1 blocks the commit, exit 2 names the bad file).
- id: observa-check
  name: observa check (sensor layout requirements)
  description: Judge sensor layouts against their [requirements] (observable states, redundancy, max_sigma).
  entry: observa check
  language: python
  files: \.toml$
  exclude: ^(pyproject|Cargo|poetry|\.?ruff|setup)\.toml$
  types: [toml]
  require_serial: true
