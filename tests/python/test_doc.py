"""doc/python.md's tour runs: its python code blocks, in order, as one program."""
import os
import re
import subprocess
import sys
from pathlib import Path

DOC = Path(os.environ.get("CSPZ_SOURCE_DIR", Path(__file__).parents[2])) / "doc" / "python.md"


def test_tour_runs(tmp_path):
    blocks = re.findall(r"^```python\n(.*?)^```$", DOC.read_text(), flags=re.S | re.M)
    assert len(blocks) == 4
    run = subprocess.run([sys.executable, "-c", "\n".join(blocks)], cwd=tmp_path, capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "inchworm4.cspz").stat().st_size > 0
    assert (tmp_path / "slice.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
