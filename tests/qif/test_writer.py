"""QIF 3.0 Results export: schema-valid, counts, ids and unit vectors right, decisions honest.

Every document written here is validated against gmpc's XSD for the subset of QIF it
emits (gmpc/qif/qif_subset.xsd), and against the official QIFDocument.xsd when the
environment variable GMPC_QIF_SCHEMA gives its path (see _schema.py).
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from lxml import etree

import gmpc
from gmpc import qif
from gmpc.errors import InvalidInputError

from ._schema import OFFICIAL, assert_valid

Q = {"q": qif.QIF_NAMESPACE}
QPID = "3f2504e0-4f89-41d3-9a0c-0305e82c3301"
# Elements QIF types as xs:decimal (or a restriction of it) that gmpc writes.
DECIMALS = ("Value", "ToleranceValue", "Diameter", "TargetValue", "MaxValue", "MinValue",
            "Form", "Factor")


def circle_points(roundness=0.01, n=360):
    # a 10 mm hole with a 3-lobe form of known amplitude: MZ roundness = 2 * amplitude
    # for a pure lobing at many points (the MZ circles are concentric with the centre)
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 5.0 + 0.5 * roundness * np.cos(3 * t)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def feature_cases():
    """One QifFeature per feature kind and characteristic the writer knows, with points."""
    rng = np.random.default_rng(11)
    x = np.linspace(0, 100, 20)
    line = np.column_stack([x, 0.001 * rng.standard_normal(20)])
    line3 = np.column_stack([x, 0.001 * rng.standard_normal(20), 0.001 * rng.standard_normal(20)])
    gx, gy = np.meshgrid(np.linspace(0, 50, 5), np.linspace(0, 30, 4))
    plane = np.column_stack([gx.ravel(), gy.ravel(), 0.001 * rng.standard_normal(20)])
    u = rng.standard_normal((40, 3))
    sphere = 12.5 * u / np.linalg.norm(u, axis=1)[:, None] + [1, 2, 3]
    t = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    cyl = np.array([[4 * np.cos(a), 4 * np.sin(a), z] for z in (0, 10, 20) for a in t])
    circle = circle_points()
    return {
        "line": qif.qif_feature(gmpc.fit_line(line, method="minimum_zone"), name="LINE1",
                                tolerance=0.01, points=line),
        "line3d": qif.qif_feature(gmpc.fit_line(line3), name="AXIS1", tolerance=0.01,
                                  points=line3),
        "plane": qif.qif_feature(gmpc.fit_plane(plane, method="minimum_zone"), name="PLANE1",
                                 tolerance=0.01, points=plane),
        "circle": qif.qif_feature(gmpc.fit_circle(circle, method="minimum_zone"), name="CIR1",
                                  tolerance=0.02, diameter=10.0, diameter_tolerance=0.05,
                                  side="internal", points=circle),
        "sphere": qif.qif_feature(gmpc.fit_sphere(sphere), name="SPH1", tolerance=0.01,
                                  diameter=25.0, diameter_tolerance=0.01, points=sphere),
        "cylinder": qif.qif_feature(gmpc.fit_cylinder(cyl), name="CYL1", tolerance=0.005,
                                    diameter=8.0, diameter_tolerance=0.02),
        "limacon": qif.qif_feature(gmpc.fit_circle(circle, method="limacon"), name="CIR2",
                                   tolerance=0.02),
        "mcc": qif.qif_feature(gmpc.fit_circle(circle, method="minimum_circumscribed"),
                               name="CIR3", diameter=10.0, diameter_tolerance=0.05),
    }


@pytest.fixture(scope="module")
def cases():
    return feature_cases()


@pytest.fixture
def doc(cases):
    return qif.qif_document(list(cases.values()), qpid=QPID)


@pytest.mark.parametrize("case", sorted(feature_cases()))
def test_each_feature_and_characteristic_validates(cases, case):
    assert_valid(qif.qif_document(cases[case], qpid=QPID))


@pytest.mark.parametrize("unit", ["mm", "um", "m", "in"])
def test_every_feature_kind_together_validates(cases, unit, tmp_path):
    path = tmp_path / "all.qif"
    qif.write_qif(path, list(cases.values()), unit=unit, qpid=QPID)
    assert_valid(path)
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
    n_chars = sum(len(f.characteristics) for f in cases.values())
    assert len(root.findall(".//q:CharacteristicMeasurements/*", Q)) == n_chars == 11
    factor = {"mm": 0.001, "um": 1e-6, "m": 1.0, "in": 0.0254}[unit]
    assert float(root.findtext(".//q:UnitConversion/q:Factor", namespaces=Q)) == factor


def test_feature_items_in_schema_order(doc):
    # FeatureItemBaseType: FeatureNominalId, optional ParentFeatureItemId, FeatureName;
    # then each item type's required DeterminationMode
    items = etree.fromstring(doc).findall(".//q:FeatureItems/*", Q)
    assert len(items) == 8
    for item in items:
        assert [etree.QName(c).localname for c in item] == [
            "FeatureNominalId", "FeatureName", "DeterminationMode"]
        assert item.find("q:DeterminationMode/q:Checked/q:CheckDetails/q:Measured",
                         Q) is not None


def test_straightness_has_its_zone_shape(cases):
    zones = {}
    for case in ("line", "line3d"):
        root = etree.fromstring(qif.qif_document(cases[case]))
        d = root.find(".//q:StraightnessCharacteristicDefinition", Q)
        assert [etree.QName(c).localname for c in d] == ["ToleranceValue", "ZoneShape"]
        zones[case] = etree.QName(d.find("q:ZoneShape", Q)[0]).localname
    # a 2-D line's zone lies between two lines; a 3-D line's form error is a diameter
    assert zones == {"line": "NonDiametricalZone", "line3d": "DiametricalZone"}


def test_decimals_are_positional_and_round_trip():
    # the example: a form error of 8.329134990241693e-06 written with an exponent
    fit = gmpc.fit_circle(circle_points(roundness=8.329134990241693e-06), method="minimum_zone")
    assert fit.form_error == pytest.approx(8.329134990241693e-06, rel=1e-6)
    feat = qif.qif_feature(fit, name="CIR1", tolerance=2.5e-05, diameter=10.0,
                           diameter_tolerance=1e-7)
    doc = qif.qif_document(feat, unit="m")
    root = etree.fromstring(doc)
    texts = {}
    for name in DECIMALS:
        for e in root.iter(f"{{{qif.QIF_NAMESPACE}}}{name}"):
            assert re.fullmatch(r"-?\d+\.\d+", e.text), (name, e.text)
            texts.setdefault(name, []).append(e.text)
    value = root.findtext(".//q:CircularityCharacteristicMeasurement/q:Value", namespaces=Q)
    assert value.startswith("0.00000")
    assert float(value) == fit.form_error  # the shortest digits that read back exactly
    assert float(root.findtext(".//q:Tolerance/q:MaxValue", namespaces=Q)) == 1e-7
    assert texts["Factor"] == ["1.0"]
    assert_valid(doc)


def test_the_subset_schema_rejects_what_the_official_one_rejects(doc):
    """The subset is a real check: exponents, wrong order and a missing child all fail."""
    text = doc.decode()
    value = re.search(r"<Value>([^<]+)</Value>", text).group(1)
    exponent = text.replace(f"<Value>{value}</Value>", f"<Value>{float(value):e}</Value>", 1)
    swapped = re.sub(r"(<FeatureNominalId>\d+</FeatureNominalId>)(\s*)"
                     r"(<FeatureName>[^<]+</FeatureName>)", r"\3\2\1", text, count=1)
    no_mode = re.sub(r"<DeterminationMode>.*?</DeterminationMode>", "", text, count=1,
                     flags=re.S)
    no_zone = re.sub(r"<ZoneShape>.*?</ZoneShape>", "", text, count=1, flags=re.S)
    for bad in (exponent, swapped, no_mode, no_zone):
        assert bad != text
        check = qif.validate_qif(bad.encode(), schema=OFFICIAL)
        assert not check.valid
        assert any("subset" in p for p in check.problems)
        if OFFICIAL is not None:
            assert any("official" in p for p in check.problems)


def test_values_and_statuses_round_trip():
    fit = gmpc.fit_circle(circle_points(0.01), method="minimum_zone")
    # the construction: 3 lobes of +-0.005 mm about r = 5 give an MZ roundness of 0.01
    assert fit.form_error == pytest.approx(0.01, rel=1e-9)
    cases = [(0.02, 0.0, "PASS"), (0.005, 0.0, "FAIL"), (0.0105, 0.001, "INDETERMINATE")]
    for tol, u, status in cases:
        feat = qif.qif_feature(fit, name="CIR1", tolerance=tol, uncertainty=u)
        doc = qif.qif_document(feat, qpid=QPID)
        root = etree.fromstring(doc)
        m = root.find(".//q:CircularityCharacteristicMeasurement", Q)
        assert m.findtext("q:Status/q:CharacteristicStatusEnum", namespaces=Q) == status
        assert float(m.findtext("q:Value", namespaces=Q)) == fit.form_error  # exact
        overall = root.findtext(".//q:InspectionStatusEnum", namespaces=Q)
        assert overall == {"PASS": "PASS", "FAIL": "FAIL"}.get(status, "UNKNOWN")
        d = root.find(".//q:CircularityCharacteristicDefinition/q:ToleranceValue", Q)
        assert float(d.text) == tol
        assert_valid(doc)


def test_diameter_tolerance_and_measured_diameter():
    pts = circle_points()
    fit = gmpc.fit_circle(pts)
    feat = qif.qif_feature(fit, name="HOLE", diameter=10.0, diameter_tolerance=0.05,
                           side="internal", points=pts)
    root = etree.fromstring(qif.qif_document(feat, qpid=QPID))
    assert root.findtext(".//q:DiameterCharacteristicNominal/q:TargetValue",
                         namespaces=Q) == "10.0"
    assert root.findtext(".//q:Tolerance/q:MaxValue", namespaces=Q) == "0.05"
    assert root.findtext(".//q:Tolerance/q:MinValue", namespaces=Q) == "-0.05"
    assert root.findtext(".//q:InternalExternal", namespaces=Q) == "INTERNAL"
    m = root.find(".//q:CircleFeatureMeasurement", Q)
    assert float(m.findtext("q:Diameter", namespaces=Q)) == fit.diameter
    assert float(m.findtext("q:Form", namespaces=Q)) == fit.form_error
    assert m.findtext(".//q:SubstituteFeatureAlgorithmEnum", namespaces=Q) == "LEASTSQUARES"
    assert root.findtext(".//q:DiameterCharacteristicMeasurement//q:CharacteristicStatusEnum",
                         namespaces=Q) == "PASS"
    # the points: one whole point set of 360 points, 3 coordinates each, read back exactly
    ps = root.find(".//q:MeasuredPointSet", Q)
    assert ps.get("count") == "360"
    assert m.findtext("q:PointList/q:WholePointSetId", namespaces=Q) == ps.get("id")
    back = np.array(ps.findtext("q:Points", namespaces=Q).split(), float).reshape(-1, 3)
    np.testing.assert_array_equal(back[:, :2], pts)
    np.testing.assert_array_equal(back[:, 2], 0.0)


def test_methods_as_substitute_feature_algorithms(cases):
    root = etree.fromstring(qif.qif_document(list(cases.values())))
    algo = {m.findtext("q:FeatureName", namespaces=Q):
            etree.QName(m.find("q:SubstituteFeatureAlgorithm", Q)[0]).localname + ":"
            + m.findtext("q:SubstituteFeatureAlgorithm/*", namespaces=Q)
            for m in root.findall(".//q:MeasuredFeatures/*", Q)}
    assert algo["CIR1"] == "SubstituteFeatureAlgorithmEnum:MINMAX"
    assert algo["SPH1"] == "SubstituteFeatureAlgorithmEnum:LEASTSQUARES"
    assert algo["CIR3"] == "SubstituteFeatureAlgorithmEnum:MINCIRCUMSCRIBED"
    assert algo["CIR2"] == "OtherSubstituteFeatureAlgorithm:gmpc limacon"


def tampered(doc: bytes, old: str, new: str) -> bytes:
    text = doc.decode()
    assert old in text
    return text.replace(old, new, 1).encode()


def test_python_rules_catch_what_the_schema_cannot(doc):
    bad_n = tampered(doc, '<FeatureItems n="8">', '<FeatureItems n="7">')
    assert any("n = 7 but it has 8" in p for p in qif.validate_qif(bad_n).problems)
    id_max = re.search(rb'idMax="(\d+)"', doc).group(1).decode()
    low = tampered(doc, f'idMax="{id_max}"', 'idMax="3"')
    assert any("exceeds idMax = 3" in p for p in qif.validate_qif(low).problems)
    bent = tampered(doc, "<Normal>0.0 0.0 1.0</Normal>", "<Normal>0.0 0.0 1.1</Normal>")
    assert any("length 1" in p for p in qif.validate_qif(bent).problems)


def test_schema_catches_broken_references(doc):
    root = etree.fromstring(doc)
    ref = root.find(".//q:CharacteristicMeasurements/*/q:CharacteristicItemId", Q)
    ref.text = "999999"
    root.set("idMax", "999999")
    check = qif.validate_qif(etree.tostring(root))
    assert not check.valid
    assert any("MeasuredCharacteristicRef" in p or "key" in p.lower()
               for p in check.problems)
    dup = etree.fromstring(doc)
    items = dup.findall(".//q:FeatureItems/*", Q)
    items[1].set("id", items[0].get("id"))
    assert not qif.validate_qif(etree.tostring(dup)).valid
    points = etree.fromstring(doc)
    points.find(".//q:WholePointSetId", Q).text = "999999"
    points.set("idMax", "999999")
    assert any("PointSetRef" in p for p in qif.validate_qif(etree.tostring(points)).problems)


def test_schema_rejects_a_missing_status(doc):
    root = etree.fromstring(doc)
    status = root.find(".//q:CharacteristicMeasurements/*/q:Status", Q)
    status.getparent().remove(status)
    assert not qif.validate_qif(etree.tostring(root)).valid


def test_not_xml():
    check = qif.validate_qif(b"<QIFDocument")
    assert not check.valid and "well-formed" in check.problems[0]


@pytest.mark.skipif(OFFICIAL is None, reason="set GMPC_QIF_SCHEMA to the official "
                                             "QIFDocument.xsd to validate against it")
def test_official_schema(doc):
    check = qif.validate_qif(doc, schema=OFFICIAL)
    assert any("official" in s for s in check.schemas)
    assert check.valid, check.problems


@pytest.mark.parametrize("name", ["my hole", "", "CIR\x01", "CIR\n1", "CIR\t1", "\x7f",
                                  "A\u2028B", 7])
def test_names_that_would_make_an_invalid_document(name):
    fit = gmpc.fit_circle(circle_points())
    with pytest.raises(InvalidInputError, match="must be a non-empty word of printable"):
        qif.qif_feature(fit, name=name, tolerance=0.1)
    # a QifFeature built by hand is checked again by the writer
    good = qif.qif_feature(fit, name="C", tolerance=0.1)
    fields = {k: getattr(good, k) for k in good.__dataclass_fields__}
    with pytest.raises(InvalidInputError, match="feature name must be a non-empty word"):
        qif.qif_document(qif.QifFeature(**{**fields, "name": name}))


def test_a_hand_built_feature_cannot_make_an_invalid_document():
    fit = gmpc.fit_circle(circle_points())
    good = qif.qif_feature(fit, name="C", tolerance=0.1)
    fields = {k: getattr(good, k) for k in good.__dataclass_fields__}

    def build(**change):
        return qif.qif_document(qif.QifFeature(**{**fields, **change}))

    with pytest.raises(InvalidInputError, match="knows the feature types line, plane"):
        build(feature="torus")
    with pytest.raises(InvalidInputError, match="direction must be a 3-D unit vector"):
        build(direction=np.array([0.0, 0.0, 2.0]))
    with pytest.raises(InvalidInputError, match="location must be a 3-D point"):
        build(location=np.array([0.0, 1.0]))
    with pytest.raises(InvalidInputError, match="points must have shape"):
        build(points=np.zeros((4, 2)))
    with pytest.raises(InvalidInputError, match="must be finite"):
        build(diameter=float("nan"))
    c = good.characteristics[0]
    cf = {k: getattr(c, k) for k in c.__dataclass_fields__}
    with pytest.raises(InvalidInputError, match="knows the characteristic types"):
        build(characteristics=(qif.QifCharacteristic(**{**cf, "kind": "waviness"}),))
    with pytest.raises(InvalidInputError, match="status must be one of PASS, FAIL"):
        build(characteristics=(qif.QifCharacteristic(**{**cf, "status": "OK"}),))
    with pytest.raises(InvalidInputError, match="qpid must be a UUID"):
        qif.qif_document(good, qpid="not-a-uuid")


def test_write_qif_is_atomic(tmp_path):
    fit = gmpc.fit_circle(circle_points())
    path = tmp_path / "c.qif"
    path.write_text("the previous report")
    with pytest.raises(InvalidInputError):
        qif.write_qif(path, qif.qif_feature(fit, name="C"))  # no characteristic
    assert path.read_text() == "the previous report"
    qif.write_qif(path, qif.qif_feature(fit, name="C", tolerance=0.1))
    assert_valid(path)
    assert [p.name for p in tmp_path.iterdir()] == ["c.qif"]  # no temporary left


def test_bad_arguments():
    fit = gmpc.fit_circle(circle_points())
    with pytest.raises(InvalidInputError, match="needs at least one characteristic"):
        qif.qif_document(qif.qif_feature(fit, name="C"))
    with pytest.raises(InvalidInputError, match="diameter and diameter_tolerance go "
                                                "together"):
        qif.qif_feature(fit, name="C", diameter=10.0)
    line = gmpc.fit_line([[0, 0], [1, 0.001], [2, 0]])
    with pytest.raises(InvalidInputError, match="not to a line"):
        qif.qif_feature(line, name="L", diameter=1.0, diameter_tolerance=0.1)
    with pytest.raises(InvalidInputError, match="tolerance"):
        qif.qif_feature(fit, name="C", tolerance=-1)
    with pytest.raises(InvalidInputError, match="unit"):
        qif.qif_document(qif.qif_feature(fit, name="C", tolerance=0.1), unit="ft")
    feat = qif.qif_feature(fit, name="C", tolerance=0.1)
    with pytest.raises(InvalidInputError, match="feature names must be unique"):
        qif.qif_document([feat, feat])
    with pytest.raises(InvalidInputError, match="fit must be a LineFit"):
        qif.qif_feature(object(), name="C", tolerance=0.1)
    with pytest.raises(InvalidInputError, match=re.escape("points must be the fit's 360 "
                                                          "points")):
        qif.qif_feature(fit, name="C", tolerance=0.1, points=np.zeros((3, 2)))


def test_old_import_path_still_works():
    from gmpc import reports

    assert reports.qif_feature is qif.qif_feature and reports.write_qif is qif.write_qif


def method_cases():
    """(feature, method, dims) for every fit gmpc registers."""
    from gmpc.geometry import methods
    from gmpc.geometry._registry import _REGISTRY

    return [(f, m, d) for f in ("line", "plane", "circle", "sphere", "cylinder")
            for m in methods(f) for d in _REGISTRY[f][m].dims]


def points_for(feature, dims, rng):
    if feature == "line":
        x = np.linspace(0, 100, 25)
        return np.column_stack([x] + [0.002 * rng.standard_normal(25) for _ in range(dims - 1)])
    if feature == "plane":
        gx, gy = np.meshgrid(np.linspace(0, 50, 6), np.linspace(0, 30, 5))
        return np.column_stack([gx.ravel(), gy.ravel(), 0.002 * rng.standard_normal(30)])
    if feature == "circle":
        t = np.linspace(0, 2 * np.pi, 48, endpoint=False)
        r = 12 + 0.003 * rng.standard_normal(48)
        xy = np.column_stack([r * np.cos(t), r * np.sin(t)])
        if dims == 2:
            return xy
        tilt = np.array([[1, 0, 0], [0, np.cos(0.3), -np.sin(0.3)], [0, np.sin(0.3),
                                                                      np.cos(0.3)]])
        return np.column_stack([xy, np.zeros(48)]) @ tilt.T + [1, 2, 3]
    if feature == "sphere":
        u = rng.standard_normal((80, 3))
        r = 10 + 0.003 * rng.standard_normal(80)
        return r[:, None] * u / np.linalg.norm(u, axis=1)[:, None]
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    return np.array([[(5 + 0.003 * rng.standard_normal()) * np.cos(a),
                      (5 + 0.003 * rng.standard_normal()) * np.sin(a), z]
                     for z in (0, 10, 20, 30) for a in t])


@pytest.mark.parametrize("feature,method,dims", method_cases(),
                         ids=lambda v: str(v))
def test_every_fit_method_writes_valid_qif(feature, method, dims):
    # every method of every feature gmpc fits, in every dimension it takes (the 3-D
    # minimum-zone, inscribed and circumscribed fits included)
    pts = points_for(feature, dims, np.random.default_rng(17))
    fit = getattr(gmpc, f"fit_{feature}")(pts, method=method)
    sized = feature in ("circle", "sphere", "cylinder")
    feat = qif.qif_feature(fit, name="F1", tolerance=0.05, points=pts,
                           **({"diameter": round(fit.diameter, 1),
                               "diameter_tolerance": 0.1} if sized else {}))
    doc = qif.qif_document(feat, qpid=QPID)
    assert_valid(doc)
    back = qif.read_qif(doc).feature("F1")
    assert back.method == method and back.form == fit.form_error
