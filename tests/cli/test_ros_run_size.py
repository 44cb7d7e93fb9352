"""A run too large for observa ros names --duration, not a '--run' flag it does not have."""
from pathlib import Path

from helpers import run_cli

ROOT = Path(__file__).parents[2]


def test_a_run_too_large_names_duration(tmp_path):
    text = (ROOT / "layouts" / "ros" / "husky.yaml").read_text().replace("frequency: 50.0", "frequency: 500.0")
    path = tmp_path / "husky500.yaml"
    path.write_text(text)
    r = run_cli("ros", str(path), "--duration", "3600")
    assert r.returncode == 2 and "--run" not in r.stderr and "--duration 3600" in r.stderr
