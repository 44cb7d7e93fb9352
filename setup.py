"""The one thing pyproject.toml cannot say: the bundled layouts (the
repository's ``layouts/`` folder, which docs and tests read by that path)
ship inside the package as ``observa/layouts``, so that ``observa
examples`` and ``observa rank robosub`` work from any folder."""

from pathlib import Path

from setuptools import find_packages, setup

LAYOUTS = Path(__file__).parent / "layouts"
folders = sorted({p.parent.relative_to(LAYOUTS).as_posix() for p in LAYOUTS.rglob("*") if p.is_file()})
bundled = {".".join(["observa.layouts", *Path(f).parts]): f"layouts/{f}".rstrip("/.") for f in folders}
bundled = {name.rstrip("."): path for name, path in bundled.items()}

setup(
    packages=find_packages(include=["observa*"]) + sorted(bundled),
    package_dir={"": ".", **bundled},
    package_data={"observa.report": ["schemas/*.json"], "observa.render": ["templates/*.j2", "templates/*.css"],
                  **{name: ["*"] for name in bundled}},
)
