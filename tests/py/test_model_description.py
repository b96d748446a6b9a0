"""Every unit kind's modelDescription.xml validates against the official FMI 3.0 schema
(the XSD shipped with fmpy, an independent implementation) and reads back with fmpy."""

import os
import xml.etree.ElementTree as ET

import fmpy
import pytest
from fmpy import read_model_description
from lxml import etree

SCHEMA = etree.XMLSchema(
    file=os.path.join(os.path.dirname(fmpy.__file__), "schema", "fmi3", "fmi3ModelDescription.xsd")
)


def kinds(run_mimic):
    out = run_mimic("list")
    assert out.returncode == 0, out.stderr
    return [line.split()[0] for line in out.stdout.splitlines() if line.startswith("  ")]  # group headers are not indented


def test_every_kind_is_listed(run_mimic):
    listed = kinds(run_mimic)
    for k in ["dahlquist", "msd_mass", "msd_coupled", "bouncing_ball", "feedthrough", "signal", "delay", "fault"]:
        assert k in listed


@pytest.mark.parametrize(
    "kind", ["dahlquist", "msd_mass", "msd_coupled", "bouncing_ball", "feedthrough", "signal", "delay", "fault"]
)
def test_description_validates_against_fmi3_schema(run_mimic, tmp_path, kind):
    out = run_mimic("describe", kind)
    assert out.returncode == 0, out.stderr
    path = tmp_path / "modelDescription.xml"
    path.write_text(out.stdout)
    doc = etree.parse(str(path))
    assert SCHEMA.validate(doc), SCHEMA.error_log
    md = read_model_description(str(path), validate=True)
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.coSimulation.modelIdentifier == kind
    names = [v.name for v in md.modelVariables]
    assert names[0] == "time" and len(names) == len(set(names))


def test_arrays_and_feedthrough_are_declared(run_mimic, tmp_path):
    out = run_mimic("describe", "feedthrough", "--param", "size=3")
    assert out.returncode == 0, out.stderr
    root = ET.fromstring(out.stdout)
    u = root.find("./ModelVariables/Float64[@name='u']")
    y = root.find("./ModelVariables/Float64[@name='y']")
    assert u.find("Dimension").get("start") == "3"
    assert y.find("Dimension").get("start") == "3"
    out_el = root.find(f"./ModelStructure/Output[@valueReference='{y.get('valueReference')}']")
    assert out_el.get("dependencies") == u.get("valueReference")
    path = tmp_path / "md.xml"
    path.write_text(out.stdout)
    assert SCHEMA.validate(etree.parse(str(path))), SCHEMA.error_log


def test_capabilities_are_declared(run_mimic):
    root = ET.fromstring(run_mimic("describe", "bouncing_ball").stdout)
    cs = root.find("CoSimulation")
    assert cs.get("canReturnEarlyAfterIntermediateUpdate") == "true"
    assert cs.get("canGetAndSetFMUState") == "true"
    assert cs.get("canHandleVariableCommunicationStepSize") == "true"


def test_spec_examples_are_current(run_mimic):
    """fmu-spec/examples/ holds what the units emit today (regenerate with `mimic describe`)."""
    from conftest import REPO

    cases = {
        "msd_coupled.xml": ("msd_coupled",),
        "bouncing_ball.xml": ("bouncing_ball",),
        "feedthrough_size3.xml": ("feedthrough", "--param", "size=3"),
    }
    for name, args in cases.items():
        expected = (REPO / "fmu-spec" / "examples" / name).read_text()
        assert run_mimic("describe", *args).stdout == expected, f"fmu-spec/examples/{name} is stale"
