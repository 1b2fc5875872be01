"""Run a script in FreeCAD's console (``freecadcmd``), the CAD program many of
scanblock's users open STEP files in: each test reads back what it claims."""

from __future__ import annotations

import json
import shutil
import subprocess
import textwrap
from pathlib import Path

import pytest

#: FreeCAD's importer (Import.insert) crashes headless on assemblies read as link groups.
PRELUDE = """
import json, FreeCAD, Import, Part
FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/Import").SetBool("UseLinkGroup", False)
"""


def run_freecad(body: str, tmp_path: Path, timeout: int = 300) -> dict:
    """Run ``body`` (Python, FreeCAD's modules imported, ``out`` a dict it
    fills) in freecadcmd and return ``out``."""
    exe = shutil.which("freecadcmd")
    if exe is None:
        pytest.fail("FreeCAD's freecadcmd is needed: tests/setup.sh installs Debian's freecad")
    script = tmp_path / "fc_script.py"
    result = tmp_path / "fc_out.json"
    script.write_text(PRELUDE + "out = {}\n" + textwrap.dedent(body)
                      + f"\nopen({str(result)!r}, 'w').write(json.dumps(out))\n")
    p = subprocess.run([exe, "-c", f"exec(open({str(script)!r}).read())"], capture_output=True, text=True,
                       timeout=timeout)
    assert result.is_file(), p.stdout[-2000:] + p.stderr[-2000:]
    return json.loads(result.read_text())
