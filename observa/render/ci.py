"""``observa check`` for CI systems: JUnit XML (a testcase per layout and
requirement), GitHub workflow annotations at the TOML line that states a
failing requirement, and SARIF 2.1.0 for code-scanning dashboards.

Each takes the run and ``{source: file text}`` (for the line numbers) and
returns the report as text.
"""

from __future__ import annotations

import json
from pathlib import Path

from observa import __version__
from observa.layout.lines import key_lines, line_of

#: SARIF rules, one per kind of requirement.
RULES = {
    "observable": "a required state is not observable in the requirement's view",
    "redundancy": "losing these sensors breaks the observable requirement",
    "max_sigma": "a state's predicted standard deviation exceeds its bound",
    "regression": "worse than the baseline or the git ref compared with",
}


def _rule(requirement: str) -> str:
    return requirement.partition(".")[0]


def _failures(run, texts: dict):
    """``(check, outcome, failure, line)`` for every failure, in order."""
    for c in run.checks:
        lines = key_lines(texts.get(c.source, "")) if c.view != "ros" else {}  # a parameter file: its flag's line
        for o in c.outcomes:
            if o.status != "failed":
                continue
            for f in o.failures:
                yield c, o, f, f.line or line_of(lines, f.where or o.where)


def junit(run, texts: dict | None = None) -> str:
    """JUnit XML: one testsuite per layout, one testcase per requirement, a
    ``<failure>`` for each failed one (its failures in the text), skipped
    where not judged."""
    from junitparser import Failure, JUnitXml, Skipped, TestCase, TestSuite

    xml = JUnitXml("observa check")
    for c in run.checks:
        suite = TestSuite(c.source)
        for o in c.outcomes:
            case = TestCase(o.requirement, classname=c.source)
            if o.status == "failed":
                failure = Failure(o.summary)
                failure.text = "\n".join(f.text for f in o.failures)
                case.result = [failure]
            elif o.status == "skipped":
                case.result = [Skipped(o.summary)]
            suite.add_testcase(case)
        suite.update_statistics()
        xml.add_testsuite(suite)
    xml.update_statistics()
    return '<?xml version="1.0" encoding="utf-8"?>\n' + xml.tostring().decode("utf-8") + "\n"


def _escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(text: str) -> str:
    return _escape_data(text).replace(":", "%3A").replace(",", "%2C")


def github(run, texts: dict | None = None) -> str:
    """One ``::error file=…,line=…,title=…::message`` per failure, then the
    verdict as a plain log line.

    >>> from observa.analysis.check import CheckRun
    >>> github(CheckRun(()), {})
    'observa check: PASS: no layout to check\\n'
    """
    from observa.render.check import headline

    out = []
    for c, o, f, line in _failures(run, texts or {}):
        title = _escape_property(f"observa check: {o.requirement}")
        out.append(f"::error file={_escape_property(c.source)},line={line},title={title}::{_escape_data(f.text)}")
    out.append(f"observa check: {headline(run)}")
    return "\n".join(out) + "\n"


#: SARIF locations are relative to the working folder the run started in.
BASE = "%SRCROOT%"


def _uri(source: str) -> str:
    """A layout path as a relative URI reference (RFC 3986: percent-encoded,
    ``/`` kept), relative to :data:`BASE`; an absolute path outside it stays absolute."""
    from urllib.parse import quote

    path = Path(source)
    if path.is_absolute():
        try:
            path = path.resolve().relative_to(Path.cwd().resolve())
        except ValueError:
            return path.resolve().as_uri()
    return quote(path.as_posix(), safe="/")


def sarif(run, texts: dict | None = None) -> str:
    """SARIF 2.1.0: the rules, and a result per failure at its file and line."""
    results = []
    for c, o, f, line in _failures(run, texts or {}):
        results.append({
            "ruleId": _rule(o.requirement),
            "level": "error",
            "message": {"text": f"{o.requirement}: {f.text}"},
            "locations": [{"physicalLocation": {"artifactLocation": {"uri": _uri(c.source), "uriBaseId": BASE},
                                                "region": {"startLine": line}}}],
        })  # fmt: skip
    log = {
        "version": "2.1.0",
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "runs": [{
            "originalUriBaseIds": {BASE: {"uri": Path.cwd().resolve().as_uri() + "/"}},
            "tool": {"driver": {
                "name": "observa",
                "version": __version__,
                "rules": [{"id": rule, "shortDescription": {"text": text}} for rule, text in RULES.items()],
            }},
            "results": results,
        }],
    }  # fmt: skip
    return json.dumps(log, indent=2, sort_keys=True) + "\n"
