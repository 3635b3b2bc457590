"""Every deployment file of the project is an Orocos cpf file: it validates against Orocos' own DTD."""
import shutil
import subprocess

import pytest

from conftest import ROOT

DTD = ROOT.parent / "shared" / "reference" / "cpf.dtd"


@pytest.mark.skipif(not DTD.exists() or shutil.which("xmllint") is None, reason="cpf.dtd or xmllint not available")
@pytest.mark.parametrize("path", sorted((ROOT / "deployment").glob("*.xml")), ids=lambda p: p.name)
def test_validates_against_cpf_dtd(path):
    r = subprocess.run(["xmllint", "--noout", "--dtdvalid", str(DTD), str(path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
