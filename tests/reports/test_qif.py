"""QIF 3.0 Results export: schema-valid, counts, ids and unit vectors right, decisions honest.

Every document written here is validated against gmpc's XSD for the subset of QIF it
emits (gmpc/reports/qif_subset.xsd), and against the official QIFDocument.xsd when the
environment variable GMPC_QIF_SCHEMA gives its path (the official schema is not
shipped with gmpc).
"""

from __future__ import annotations

import os
import re

import numpy as np
import pytest
from lxml import etree

import gmpc
from gmpc import reports
from gmpc.errors import InvalidInputError

OFFICIAL = os.environ.get("GMPC_QIF_SCHEMA")
Q = {"q": reports.QIF_NAMESPACE}
QPID = "3f2504e0-4f89-41d3-9a0c-0305e82c3301"


def circle_points(roundness=0.01):
    # a 10 mm hole with a 3-lobe form of known amplitude: MZ roundness = 2 * amplitude
    # for a pure lobing at many points (the MZ circles are concentric with the centre)
    t = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    r = 5.0 + 0.5 * roundness * np.cos(3 * t)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def every_feature():
    rng = np.random.default_rng(11)
    x = np.linspace(0, 100, 20)
    line = np.column_stack([x, 0.001 * rng.standard_normal(20)])
    gx, gy = np.meshgrid(np.linspace(0, 50, 5), np.linspace(0, 30, 4))
    plane = np.column_stack([gx.ravel(), gy.ravel(), 0.001 * rng.standard_normal(20)])
    u = rng.standard_normal((40, 3))
    sphere = 12.5 * u / np.linalg.norm(u, axis=1)[:, None] + [1, 2, 3]
    t = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    cyl = np.array([[4 * np.cos(a), 4 * np.sin(a), z] for z in (0, 10, 20) for a in t])
    return [
        reports.qif_feature(gmpc.fit_line(line, method="minimum_zone"), name="LINE1",
                            tolerance=0.01),
        reports.qif_feature(gmpc.fit_plane(plane, method="minimum_zone"), name="PLANE1",
                            tolerance=0.01),
        reports.qif_feature(gmpc.fit_circle(circle_points(), method="minimum_zone"),
                            name="CIR1", tolerance=0.02, diameter=10.0,
                            diameter_tolerance=0.05, side="internal"),
        reports.qif_feature(gmpc.fit_sphere(sphere), name="SPH1", diameter=25.0,
                            diameter_tolerance=0.01),
        reports.qif_feature(gmpc.fit_cylinder(cyl), name="CYL1", tolerance=0.005),
    ]


def schema_problems(doc):
    return reports.validate_qif(doc, schema=OFFICIAL).problems


def test_every_feature_kind_validates(tmp_path):
    path = tmp_path / "all.qif"
    reports.write_qif(path, every_feature(), qpid=QPID)
    check = reports.validate_qif(path, schema=OFFICIAL)
    assert check.valid, check.problems
    assert any("subset" in s for s in check.schemas)
    root = etree.parse(str(path)).getroot()
    assert root.get("versionQIF") == "3.0.0"
    assert root.findtext("q:QPId", namespaces=Q) == QPID
    ids = [int(e.get("id")) for e in root.iter() if e.get("id") is not None]
    assert len(ids) == len(set(ids)) and int(root.get("idMax")) == max(ids)
    # the minimum content of languages.md §4.1
    for xpath in ("q:FileUnits", "q:StandardsDefinitions/q:Standard",
                  "q:Features/q:FeatureDefinitions", "q:Features/q:FeatureNominals",
                  "q:Features/q:FeatureItems", "q:Characteristics/q:FormalStandardId",
                  "q:Characteristics/q:CharacteristicDefinitions",
                  "q:Characteristics/q:CharacteristicNominals",
                  "q:Characteristics/q:CharacteristicItems",
                  "q:Results/q:MeasurementResultsSet/q:MeasurementResults/q:MeasuredFeatures",
                  "q:Results/q:MeasurementResultsSet/q:MeasurementResults/"
                  "q:MeasuredCharacteristics/q:CharacteristicMeasurements",
                  "q:Results/q:MeasurementResultsSet/q:MeasurementResults/"
                  "q:InspectionStatus/q:InspectionStatusEnum"):
        assert root.find(xpath, Q) is not None, xpath
    assert len(root.findall(".//q:CharacteristicMeasurements/*", Q)) == 6


def test_values_and_statuses_round_trip():
    fit = gmpc.fit_circle(circle_points(0.01), method="minimum_zone")
    # the construction: 3 lobes of +-0.005 mm about r = 5 give an MZ roundness of 0.01
    assert fit.form_error == pytest.approx(0.01, rel=1e-9)
    cases = [(0.02, 0.0, "PASS"), (0.005, 0.0, "FAIL"), (0.0105, 0.001, "INDETERMINATE")]
    for tol, u, status in cases:
        feat = reports.qif_feature(fit, name="CIR1", tolerance=tol, uncertainty=u)
        root = etree.fromstring(reports.qif_document(feat, qpid=QPID))
        m = root.find(".//q:CircularityCharacteristicMeasurement", Q)
        assert m.findtext("q:Status/q:CharacteristicStatusEnum", namespaces=Q) == status
        assert float(m.findtext("q:Value", namespaces=Q)) == fit.form_error  # exact repr
        overall = root.findtext(".//q:InspectionStatusEnum", namespaces=Q)
        assert overall == {"PASS": "PASS", "FAIL": "FAIL"}.get(status, "UNKNOWN")
        d = root.find(".//q:CircularityCharacteristicDefinition/q:ToleranceValue", Q)
        assert float(d.text) == tol
        assert schema_problems(etree.tostring(root)) == ()


def test_diameter_tolerance_and_measured_diameter():
    fit = gmpc.fit_circle(circle_points())
    feat = reports.qif_feature(fit, name="HOLE", diameter=10.0, diameter_tolerance=0.05,
                               side="internal")
    root = etree.fromstring(reports.qif_document(feat, qpid=QPID))
    assert root.findtext(".//q:DiameterCharacteristicNominal/q:TargetValue",
                         namespaces=Q) == "10.0"
    assert root.findtext(".//q:Tolerance/q:MaxValue", namespaces=Q) == "0.05"
    assert root.findtext(".//q:Tolerance/q:MinValue", namespaces=Q) == "-0.05"
    assert root.findtext(".//q:InternalExternal", namespaces=Q) == "INTERNAL"
    measured = float(root.findtext(".//q:CircleFeatureMeasurement/q:Diameter", namespaces=Q))
    assert measured == fit.diameter
    assert root.findtext(".//q:DiameterCharacteristicMeasurement//q:CharacteristicStatusEnum",
                         namespaces=Q) == "PASS"


def tampered(doc: bytes, old: str, new: str) -> bytes:
    text = doc.decode()
    assert old in text
    return text.replace(old, new, 1).encode()


@pytest.fixture
def doc():
    return reports.qif_document(every_feature(), qpid=QPID)


def test_python_rules_catch_what_the_schema_cannot(doc):
    bad_n = tampered(doc, '<FeatureItems n="5">', '<FeatureItems n="4">')
    assert any("n = 4 but it has 5" in p for p in reports.validate_qif(bad_n).problems)
    id_max = re.search(rb'idMax="(\d+)"', doc).group(1).decode()
    low = tampered(doc, f'idMax="{id_max}"', 'idMax="3"')
    assert any("exceeds idMax = 3" in p for p in reports.validate_qif(low).problems)
    bent = tampered(doc, "<Normal>0.0 0.0 1.0</Normal>", "<Normal>0.0 0.0 1.1</Normal>")
    assert any("length 1" in p for p in reports.validate_qif(bent).problems)


def test_schema_catches_broken_references(doc):
    root = etree.fromstring(doc)
    ref = root.find(".//q:CharacteristicMeasurements/*/q:CharacteristicItemId", Q)
    ref.text = "999999"
    root.set("idMax", "999999")
    check = reports.validate_qif(etree.tostring(root))
    assert not check.valid
    assert any("MeasuredCharacteristicRef" in p or "key" in p.lower()
               for p in check.problems)
    dup = etree.fromstring(doc)
    items = dup.findall(".//q:FeatureItems/*", Q)
    items[1].set("id", items[0].get("id"))
    assert not reports.validate_qif(etree.tostring(dup)).valid


def test_schema_rejects_a_missing_status(doc):
    root = etree.fromstring(doc)
    status = root.find(".//q:CharacteristicMeasurements/*/q:Status", Q)
    status.getparent().remove(status)
    assert not reports.validate_qif(etree.tostring(root)).valid


def test_not_xml():
    check = reports.validate_qif(b"<QIFDocument")
    assert not check.valid and "well-formed" in check.problems[0]


@pytest.mark.skipif(OFFICIAL is None, reason="set GMPC_QIF_SCHEMA to the official "
                                             "QIFDocument.xsd to validate against it")
def test_official_schema(doc):
    check = reports.validate_qif(doc, schema=OFFICIAL)
    assert any("official" in s for s in check.schemas)
    assert check.valid, check.problems


def test_bad_arguments():
    fit = gmpc.fit_circle(circle_points())
    with pytest.raises(InvalidInputError, match="needs at least one characteristic"):
        reports.qif_document(reports.qif_feature(fit, name="C"))
    with pytest.raises(InvalidInputError, match="name must be a non-empty word"):
        reports.qif_feature(fit, name="my hole", tolerance=0.1)
    with pytest.raises(InvalidInputError, match="diameter and diameter_tolerance go "
                                                "together"):
        reports.qif_feature(fit, name="C", diameter=10.0)
    line = gmpc.fit_line([[0, 0], [1, 0.001], [2, 0]])
    with pytest.raises(InvalidInputError, match="not to a line"):
        reports.qif_feature(line, name="L", diameter=1.0, diameter_tolerance=0.1)
    with pytest.raises(InvalidInputError, match="tolerance"):
        reports.qif_feature(fit, name="C", tolerance=-1)
    with pytest.raises(InvalidInputError, match="unit"):
        reports.qif_document(reports.qif_feature(fit, name="C", tolerance=0.1), unit="ft")
    feat = reports.qif_feature(fit, name="C", tolerance=0.1)
    with pytest.raises(InvalidInputError, match="feature names must be unique"):
        reports.qif_document([feat, feat])
    with pytest.raises(InvalidInputError, match="fit must be a LineFit"):
        reports.qif_feature(object(), name="C", tolerance=0.1)
