name: observa check
description: Judge robot sensor layouts against their [requirements] (observable states, redundancy, max_sigma) with observa.
branding:
  icon: check-circle
  color: blue
inputs:
  layouts:
    description: Layout files, directories (their .toml files, recursively) or globs, separated by spaces.
    required: true
  format:
    description: text, json, junit, github (annotations on the pull request), markdown, sarif or html (a page, an artefact).
    required: false
    default: github
  baseline:
    description: A stored result (observa check --baseline FILE --update-baseline) to fail regressions against.
    required: false
    default: ""
  diff:
    description: A git ref (e.g. origin/main); only layouts changed since it are checked and compared with it.
    required: false
    default: ""
  output:
    description: Write the report to this file instead of the log (e.g. results.xml for junit).
    required: false
    default: ""
  python-version:
    description: The Python observa runs on.
    required: false
    default: "3.11"
runs:
  using: composite
  steps:
    - uses: actions/setup-python@v5
      with:
        python-version: ${{ inputs.python-version }}
    - name: Install observa
      shell: bash
      env:
        OBSERVA_FORMAT: ${{ inputs.format }}
      # --format html needs the report extra (jinja2, plotly); the other formats the core alone
      run: |
        extra=""; [ "$OBSERVA_FORMAT" = "html" ] && extra="[report]"
        python -m pip install --quiet "${{ github.action_path }}$extra"
    - name: observa check
      shell: bash
      env:
        OBSERVA_LAYOUTS: ${{ inputs.layouts }}
        OBSERVA_FORMAT: ${{ inputs.format }}
        OBSERVA_BASELINE: ${{ inputs.baseline }}
        OBSERVA_DIFF: ${{ inputs.diff }}
        OBSERVA_OUTPUT: ${{ inputs.output }}
      # inputs reach the command as environment variables, never pasted into the script
      run: |
        args=(check --format "$OBSERVA_FORMAT")
        [ -n "$OBSERVA_BASELINE" ] && args+=(--baseline "$OBSERVA_BASELINE")
        [ -n "$OBSERVA_DIFF" ] && args+=(--diff "$OBSERVA_DIFF")
        [ -n "$OBSERVA_OUTPUT" ] && args+=(--output "$OBSERVA_OUTPUT")
        read -r -a layouts <<< "$OBSERVA_LAYOUTS"
        observa "${args[@]}" "${layouts[@]}"
