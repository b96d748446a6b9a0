"""SSP archives through the `mimic` command and `mimic.System.load`.

The archive couples the test FMUs VanDerPol3 (osc) and Gain3 (gain) through a
LinearTransformation (gain.u = 3 osc.x0 + 0.25) and sets gain.k and osc.mu from a parameter
file; it has no step of its own, so runs give one.
"""

import csv
import json
import subprocess
import sys
import zipfile

import numpy as np
import pytest

import mimic
from conftest import REPO

EXIT_OK, EXIT_INVALID = 0, 3
NS = (
    'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
    'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"'
)
SSD = f"""<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription {NS} version="1.0" name="vdp_gain">
  <ssd:System name="root">
    <ssd:ParameterBindings><ssd:ParameterBinding source="resources/params.ssv"/></ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:Component name="osc" source="resources/VanDerPol3.fmu"/>
      <ssd:Component name="gain" source="resources/Gain3.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="osc" startConnector="x0" endElement="gain" endConnector="u">
        <ssc:LinearTransformation factor="3" offset="0.25"/>
      </ssd:Connection>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="2"/>
</ssd:SystemStructureDescription>
"""
SSV = """<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p">
  <ssv:Parameters>
    <ssv:Parameter name="gain.k"><ssv:Real value="4"/></ssv:Parameter>
    <ssv:Parameter name="osc.mu"><ssv:Real value="1.5"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"""


@pytest.fixture(scope="session")
def fmus(tmp_path_factory):
    out = tmp_path_factory.mktemp("fmus")
    subprocess.run([sys.executable, str(REPO / "tests" / "fmus" / "build.py"), str(out)], check=True, capture_output=True)
    return out


def write_ssp(path, fmus, ssd=SSD):
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd)
        z.writestr("resources/params.ssv", SSV)
        for name in ["VanDerPol3", "Gain3"]:
            z.write(fmus / f"{name}.fmu", f"resources/{name}.fmu")
    return path


def read_csv(path):
    rows = list(csv.reader(open(path)))
    return rows[0], np.array(rows[1:], dtype=float)


def test_mimic_run_an_ssp(run_mimic, fmus, tmp_path):
    ssp = write_ssp(tmp_path / "vdp.ssp", fmus)
    out = run_mimic("run", ssp, "--step", "10ms", "--algorithm", "gauss-seidel", "--out", tmp_path / "o", "--json")
    assert out.returncode == EXIT_OK, out.stderr
    assert json.loads(out.stdout)["steps"] == 200
    header, data = read_csv(tmp_path / "o" / "vdp_gain.csv")
    assert header == ["time [s]", "osc.x0", "osc.x1", "gain.y"]
    assert len(data) == 201 and data[-1, 0] == 2.0
    # y = k (3 x0 + 0.25) + c with x0(0) = 2, k = 4 from the parameter file, c = 0.5 (Gauss-Seidel:
    # gain sees this step's x0)
    assert data[0, 3] == 25.5
    assert np.allclose(data[:, 3], 4 * (3 * data[:, 1] + 0.25) + 0.5, rtol=0, atol=1e-12)
    ok = run_mimic("validate", ssp, "--step", "10ms")
    assert ok.returncode == EXIT_OK and "system 'vdp_gain', 2 units" in ok.stdout, ok.stderr


def test_mimic_reports_ssp_problems_with_exit_code_3(run_mimic, fmus, tmp_path):
    ssp = write_ssp(tmp_path / "vdp.ssp", fmus)
    out = run_mimic("run", ssp)
    assert out.returncode == EXIT_INVALID
    assert "vdp.ssp: SystemStructure.ssd: no step: give --step or the org.mimic.system annotation" in out.stderr
    bad = write_ssp(tmp_path / "bad.ssp", fmus, SSD.replace('startConnector="x0"', 'startConnector="y"'))
    out = run_mimic("validate", bad, "--step", "10ms")
    assert out.returncode == EXIT_INVALID
    assert "<ssd:Connection startElement=\"osc\" startConnector=\"y\">: component 'osc' has no connector 'y'" in out.stderr


def test_convert_round_trip_through_the_command(run_mimic, fmus, tmp_path):
    ssp = write_ssp(tmp_path / "vdp.ssp", fmus)
    assert run_mimic("run", ssp, "--step", "10ms", "--out", tmp_path / "a", "-q").returncode == EXIT_OK
    toml = tmp_path / "conv" / "vdp.toml"
    toml.parent.mkdir()
    out = run_mimic("convert", ssp, "-o", toml, "--step", "10ms")
    assert out.returncode == EXIT_OK, out.stderr
    assert (tmp_path / "conv" / "vdp_fmus" / "Gain3.fmu").is_file()
    assert run_mimic("run", toml, "--out", tmp_path / "b", "-q").returncode == EXIT_OK
    back = tmp_path / "back.ssp"
    assert run_mimic("convert", toml, "-o", back).returncode == EXIT_OK
    assert run_mimic("run", back, "--out", tmp_path / "c", "-q").returncode == EXIT_OK
    reference = (tmp_path / "a" / "vdp_gain.csv").read_text()
    assert (tmp_path / "b" / "vdp_gain.csv").read_text() == reference
    assert (tmp_path / "c" / "vdp_gain.csv").read_text() == reference


def test_system_load_an_ssp(run_mimic, fmus, tmp_path):
    ssp = write_ssp(tmp_path / "vdp.ssp", fmus)
    system = mimic.System.load(str(ssp), step="10ms")
    assert system.name == "vdp_gain" and system.units == ["osc", "gain"]
    rec = system.run(out=str(tmp_path / "py"))["recordings"]["vdp_gain.csv"]
    assert rec["gain.y"][0] == 25.5
    assert run_mimic("run", ssp, "--step", "10ms", "--out", tmp_path / "cli", "-q").returncode == EXIT_OK
    _, data = read_csv(tmp_path / "cli" / "vdp_gain.csv")
    assert np.array_equal(rec["gain.y"], data[:, 3])
    again = mimic.System.load(str(ssp), step=0.01, algorithm="jacobi", stop=1)
    assert again.algorithm == "jacobi"
    assert len(again.run(out=str(tmp_path / "py2"))["recordings"]["vdp_gain.csv"]["time"]) == 101
    with pytest.raises(mimic.SystemFileError, match="no step: give --step"):
        mimic.System.load(str(ssp))
