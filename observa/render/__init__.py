"""Turning result objects into rich tables.  No analysis happens here, and
no JSON: that is :mod:`observa.report`.

=================  ==========================================================
``terminal``       the consoles (stdout, stderr), JSON printing, errors
``text``           text helpers every renderer shares (``linear_text``)
``rank``           ``observa rank``: emission, local and dynamic reports
``deps``           ``observa deps``
``verify``         ``observa verify``
``minimum``        ``observa minimum`` for a TYPE or a LAYOUT
``matrix``         ``observa matrix``: table, Markdown, LaTeX
``sensors``        ``observa sensors``
``plot``           ``observa verify --plot`` (matplotlib, optional)
=================  ==========================================================
"""
