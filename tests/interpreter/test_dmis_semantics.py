"""What DMIS statements do when they run. Expected values come from constructions with
known answers (points placed by PTMEAS on the dry-run machine, which returns its
nominal points), or from gmpc.geometry on the same points."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gmpc
from gmpc.errors import ProgramRuntimeError
from gmpc.geometry import methods
from gmpc.interpreter import parse, run_program
from gmpc.machine import DryRunMachine

HEAD = "DMISMN/'T',05.3\nUNITS/MM,ANGDEC\n"


def program(body: str, head: str = HEAD):
    return parse(head + body + "ENDFIL\n", dialect="dmis")


def run(body: str, machine=None, head: str = HEAD, **kw):
    return run_program(program(body, head), machine or DryRunMachine(), **kw)


def runtime_error(body: str, machine=None, **kw) -> ProgramRuntimeError:
    with pytest.raises(ProgramRuntimeError) as info:
        run(body, machine, **kw)
    return info.value


def outputs(res, label: str) -> list[dict]:
    return [o["values"] for o in res.outputs if o["label"] == label]


def circle_block(name: str, cx: float, cy: float, pts: list[tuple[float, float]],
                 z: float = 0.0) -> str:
    """A MEAS/CIRCLE block whose PTMEAS sit at the given (x, y) points."""
    lines = [f"MEAS/CIRCLE,F({name}),{len(pts)}"]
    for x, y in ((float(a), float(b)) for a, b in pts):
        d = math.hypot(x - cx, y - cy)
        lines.append(f"  PTMEAS/CART,{x!r},{y!r},{z},{(cx - x) / d!r},{(cy - y) / d!r},0")
    lines.append("ENDMES")
    return "\n".join(lines) + "\n"


PLANE = """F(TOP)=FEAT/PLANE,CART,0,0,0,0,0,1
MEAS/PLANE,F(TOP),3
  PTMEAS/CART,0,0,0,0,0,1
  PTMEAS/CART,10,0,0,0,0,1
  PTMEAS/CART,0,10,0,0,0,1
ENDMES
"""

# --- units, coordinates and motion ------------------------------------------------------


def test_inch_programs_move_a_millimetre_machine_in_millimetres():
    m = DryRunMachine(units="mm")
    res = run("GOTO/1,2,3\n", m, head="DMISMN/'T',05.3\nUNITS/INCH,ANGDEC\n")
    np.testing.assert_allclose(m.position(), [25.4, 50.8, 76.2], rtol=0, atol=1e-12)
    assert res.units == "inch" and res.report[1] == "UNITS/INCH,ANGDEC"


def test_a_point_measured_in_inches_is_output_in_inches():
    res = run("F(P)=FEAT/POINT,CART,1,2,3,0,0,1\nMEAS/POINT,F(P),1\n"
              "  PTMEAS/CART,1,2,3,0,0,1\nENDMES\nOUTPUT/FA(P)\n", DryRunMachine(units="mm"),
              head="DMISMN/'T',05.3\nUNITS/INCH,ANGDEC\n")
    assert res.report[2] == "FA(P) = FEAT/POINT,CART,1.000000,2.000000,3.000000,0.000000," \
                            "0.000000,1.000000"


def test_goto_incr_moves_along_its_vector():
    m = DryRunMachine()
    run("GOTO/1,1,1\nGOTO/INCR,5,0,3,4\n", m)
    np.testing.assert_allclose(m.position(), [1.0, 4.0, 5.0], atol=1e-12)


def test_polar_coordinates_are_in_the_current_xy_plane_and_angle_unit():
    pts = "".join(f"  PTMEAS/POL,5,{a},0,{-math.cos(math.radians(a))!r},"
                  f"{-math.sin(math.radians(a))!r},0\n" for a in (0, 90, 180, 270))
    res = run("F(C)=FEAT/CIRCLE,INNER,CART,0,0,0,0,0,1,10\nMEAS/CIRCLE,F(C),4\n" + pts +
              "ENDMES\nOUTPUT/FA(C)\n")
    (c,) = outputs(res, "FA(C)")
    assert abs(c["diam"] - 10.0) < 1e-12 and abs(c["x"]) < 1e-12 and abs(c["y"]) < 1e-12
    rad = "".join(f"  PTMEAS/POL,5,{math.radians(a)!r},0,{-math.cos(math.radians(a))!r},"
                  f"{-math.sin(math.radians(a))!r},0\n" for a in (0, 90, 180, 270))
    res = run("F(C)=FEAT/CIRCLE,INNER,CART,0,0,0,0,0,1,10\nMEAS/CIRCLE,F(C),4\n" + rad +
              "ENDMES\nOUTPUT/FA(C)\n", head="DMISMN/'T',05.3\nUNITS/MM,ANGRAD\n")
    assert abs(outputs(res, "FA(C)")[0]["diam"] - 10.0) < 1e-12


# --- fits and GEOALG ---------------------------------------------------------------------

_LOBED = [(10 + 0.01 * math.cos(3 * t) + (0.02 if k == 2 else 0.0), t) for k, t in
          enumerate(np.linspace(0, 2 * math.pi, 16, endpoint=False))]
LOBED_PTS = [(1.0 + r * math.cos(t), 2.0 + r * math.sin(t)) for r, t in _LOBED]


@pytest.mark.parametrize("alg, method", [("LSTSQR", "least_squares"),
                                         ("MINMAX", "minimum_zone"),
                                         ("MAXINS", "maximum_inscribed"),
                                         ("MINCIR", "minimum_circumscribed"),
                                         ("DEFALT", "least_squares")])
def test_geoalg_fits_circles_by_gmpc_s_methods(alg, method):
    res = run("F(C)=FEAT/CIRCLE,INNER,CART,1,2,0,0,0,1,20\n"
              f"GEOALG/CIRCLE,{alg}\n" + circle_block("C", 1.0, 2.0, LOBED_PTS) +
              "T(R)=TOL/CIRLTY,0.1\nOUTPUT/FA(C),TA(R)\n")
    ref = gmpc.fit_circle(np.array(LOBED_PTS), method=method)
    (c,) = outputs(res, "FA(C)")
    assert abs(c["diam"] - 2 * ref.radius) < 1e-9
    assert abs(c["x"] - ref.center[0]) < 1e-9 and abs(c["y"] - ref.center[1]) < 1e-9
    (t,) = outputs(res, "TA(R)")
    assert abs(t["actual"] - ref.form_error) < 1e-9
    assert c["algorithm"] == ("LSTSQR" if alg == "DEFALT" else alg)


def test_minimum_zone_roundness_is_never_above_least_squares():
    body = ("F(C)=FEAT/CIRCLE,INNER,CART,1,2,0,0,0,1,20\nT(R)=TOL/CIRLTY,0.1\n"
            + circle_block("C", 1.0, 2.0, LOBED_PTS) + "OUTPUT/FA(C),TA(R)\n")
    ls = outputs(run(body), "TA(R)")[0]["actual"]
    mz = outputs(run("GEOALG/CIRCLE,MINMAX\n" + body), "TA(R)")[0]["actual"]
    assert mz < ls


def test_a_geoalg_gmpc_does_not_compute_is_diagnosed_before_the_run():
    from gmpc.interpreter import check

    diags = check(HEAD + "GEOALG/CONE,MINMAX\nENDFIL\n", dialect="dmis")
    assert [d.code for d in diags] == ["E0103"]
    assert diags[0].message.startswith("GEOALG/CONE,MINMAX asks for the minimum zone cone")
    if "minimum_zone" not in methods("cylinder"):
        (d,) = check(HEAD + "GEOALG/CYLNDR,MINMAX\nENDFIL\n", dialect="dmis")
        assert "which gmpc does not compute; a CYLNDR takes LSTSQR" in d.message


def test_cylinder_sphere_and_cone_fits_on_exact_points():
    res = run("""F(CY)=FEAT/CYLNDR,INNER,CART,0,0,-5,0,0,1,8
F(S)=FEAT/SPHERE,OUTER,CART,1,1,1,10
F(K)=FEAT/CONE,INNER,CART,0,0,0,0,0,1,60
DECL/LOCAL,INTGR,I
DECL/LOCAL,DOUBLE,A,Z
MEAS/CYLNDR,F(CY),12
  DO/I,0,11
    A=ASSIGN/I*60
    Z=ASSIGN/-2-MOD(I,2)*6
    PTMEAS/POL,4,A,Z,-COS(A),-SIN(A),0
  ENDDO
ENDMES
MEAS/SPHERE,F(S),6
  PTMEAS/CART,6,1,1,1,0,0
  PTMEAS/CART,-4,1,1,-1,0,0
  PTMEAS/CART,1,6,1,0,1,0
  PTMEAS/CART,1,-4,1,0,-1,0
  PTMEAS/CART,1,1,6,0,0,1
  PTMEAS/CART,1,1,-4,0,0,-1
ENDMES
MEAS/CONE,F(K),12
  DO/I,0,11
    A=ASSIGN/I*60
    Z=ASSIGN/2+MOD(I,2)*3
    PTMEAS/POL,Z*TAN(30),A,Z,-COS(A)*COS(30),-SIN(A)*COS(30),SIN(30)
  ENDDO
ENDMES
OUTPUT/FA(CY),FA(S),FA(K)
""")
    (cy,) = outputs(res, "FA(CY)")
    assert abs(cy["diam"] - 8) < 1e-9 and abs(cy["length"] - 6) < 1e-9
    assert abs(cy["z"] + 5) < 1e-9 and abs(cy["k"] - 1) < 1e-12
    (s,) = outputs(res, "FA(S)")
    assert abs(s["diam"] - 10) < 1e-9 and max(abs(s[c] - 1) for c in "xyz") < 1e-9
    (k,) = outputs(res, "FA(K)")
    assert abs(k["angle"] - 60) < 1e-9 and max(abs(k[c]) for c in "xyz") < 1e-9
    assert res.report[-2].startswith("FA(K) = FEAT/CONE,INNER,CART,")


def test_actual_vectors_point_like_their_nominals():
    # The nominal plane faces -z, so the actual's normal does too, whatever the fit says.
    res = run("F(B)=FEAT/PLANE,CART,0,0,0,0,0,-1\nMEAS/PLANE,F(B),3\n"
              "  PTMEAS/CART,0,0,0,0,0,-1\n  PTMEAS/CART,1,0,0,0,0,-1\n"
              "  PTMEAS/CART,0,1,0,0,0,-1\nENDMES\nOUTPUT/FA(B)\n")
    assert outputs(res, "FA(B)")[0]["k"] == pytest.approx(-1.0, abs=1e-15)


def test_prcomp_off_reports_ball_centres():
    # The dry-run ball centre is the point less the tip radius along the approach: a hole
    # measured by centres is one tip diameter smaller.
    pts = [(5 * math.cos(t), 5 * math.sin(t)) for t in np.linspace(0, 6, 6)]
    body = "F(C)=FEAT/CIRCLE,INNER,CART,0,0,0,0,0,1,10\n" + circle_block("C", 0, 0, pts) + \
        "OUTPUT/FA(C)\n"
    m = DryRunMachine(tip_radius=0.5)
    assert abs(outputs(run(body, m), "FA(C)")[0]["diam"] - 10) < 1e-9
    assert abs(outputs(run("PRCOMP/OFF\n" + body, m), "FA(C)")[0]["diam"] - 9) < 1e-9


# --- constructions ---------------------------------------------------------------------

LINES = """F(LX)=FEAT/LINE,UNBND,CART,0,0,0,1,0,0,0,0,1
F(LY)=FEAT/LINE,UNBND,CART,0,0,0,0,1,0,0,0,1
MEAS/LINE,F(LX),2
  PTMEAS/CART,1,2,0,0,-1,0
  PTMEAS/CART,6,2,0,0,-1,0
ENDMES
MEAS/LINE,F(LY),2
  PTMEAS/CART,3,-4,0,-1,0,0
  PTMEAS/CART,3,5,0,-1,0,0
ENDMES
"""


def test_intersection_projection_and_mid_constructions():
    res = run(LINES + PLANE + """F(Q)=FEAT/POINT,CART,0,0,0,0,0,1
MEAS/POINT,F(Q),1
  PTMEAS/CART,7,8,9,0,0,1
ENDMES
CONST/POINT,F(X),INTOF,FA(LX),FA(LY)
CONST/POINT,F(PQ),PROJCT,FA(Q),FA(TOP)
CONST/POINT,F(PL),PROJCT,FA(Q),FA(LX)
CONST/POINT,F(M),MIDPT,FA(X),FA(Q)
CONST/LINE,F(ML),MIDLI,FA(LX),FA(LY)
OUTPUT/FA(X),FA(PQ),FA(PL),FA(M),FA(ML)
""")
    get = {o["label"]: o["values"] for o in res.outputs}
    for label, want in (("FA(X)", (3, 2, 0)), ("FA(PQ)", (7, 8, 0)), ("FA(PL)", (7, 2, 0)),
                        ("FA(M)", (5, 5, 4.5))):
        np.testing.assert_allclose([get[label][c] for c in "xyz"], want, atol=1e-12)
    # The mid-line of +x and +y runs along their bisector.
    np.testing.assert_allclose([get["FA(ML)"][c] for c in "ijk"],
                               [math.sqrt(0.5), math.sqrt(0.5), 0], atol=1e-12)


def test_best_fit_circle_of_hole_centres_and_a_plane_plane_intersection():
    holes = ""
    for k, a in enumerate((0, 90, 180)):
        cx, cy = 20 * math.cos(math.radians(a)), 20 * math.sin(math.radians(a))
        pts = [(cx + 2 * math.cos(t), cy + 2 * math.sin(t)) for t in (0, 2, 4)]
        holes += f"F(H{k})=FEAT/CIRCLE,INNER,CART,{cx!r},{cy!r},0,0,0,1,4\n"
        holes += circle_block(f"H{k}", cx, cy, pts)
    res = run(holes + PLANE + """F(SIDE)=FEAT/PLANE,CART,5,0,0,1,0,0
MEAS/PLANE,F(SIDE),3
  PTMEAS/CART,5,0,0,1,0,0
  PTMEAS/CART,5,1,0,1,0,0
  PTMEAS/CART,5,0,-1,1,0,0
ENDMES
CONST/CIRCLE,F(BC),BF,FA(H0),FA(H1),FA(H2)
CONST/LINE,F(EDGE),INTOF,FA(TOP),FA(SIDE)
OUTPUT/FA(BC),FA(EDGE)
""")
    (bc,) = outputs(res, "FA(BC)")
    assert abs(bc["diam"] - 40) < 1e-9 and abs(bc["x"]) < 1e-9 and abs(bc["y"]) < 1e-9
    (edge,) = outputs(res, "FA(EDGE)")
    assert abs(edge["x"] - 5) < 1e-12 and abs(edge["z"]) < 1e-12
    assert abs(abs(edge["j"]) - 1) < 1e-12


def test_constructions_from_nominals_make_nominals():
    res = run("F(A)=FEAT/POINT,CART,0,0,0,0,0,1\nF(B)=FEAT/POINT,CART,4,6,8,0,0,1\n"
              "CONST/POINT,F(M),MIDPT,F(A),F(B)\nOUTPUT/F(M)\n")
    assert res.report[2] == "F(M) = FEAT/POINT,CART,2.000000,3.000000,4.000000"
    assert res.outputs[0]["kind"] == "FEAT/POINT"


# --- coordinate systems --------------------------------------------------------------------

DATUMS = """F(DA)=FEAT/PLANE,CART,0,0,0,0,0,1
F(DB)=FEAT/PLANE,CART,0,0,0,0,-1,0
F(DC)=FEAT/PLANE,CART,0,0,0,-1,0,0
MEAS/PLANE,F(DA),3
  PTMEAS/CART,110,210,5,0,0,1
  PTMEAS/CART,150,210,5,0,0,1
  PTMEAS/CART,110,240,5,0,0,1
ENDMES
MEAS/PLANE,F(DB),3
  PTMEAS/CART,110,200,0,0,-1,0
  PTMEAS/CART,150,200,0,0,-1,0
  PTMEAS/CART,110,200,-5,0,-1,0
ENDMES
MEAS/PLANE,F(DC),3
  PTMEAS/CART,100,210,0,-1,0,0
  PTMEAS/CART,100,240,0,-1,0,0
  PTMEAS/CART,100,210,-5,-1,0,0
ENDMES
DATDEF/FA(DA),DAT(A)
DATDEF/FA(DB),DAT(B)
DATDEF/FA(DC),DAT(C)
D(PART)=DATSET/DAT(A),ZDIR,ZORIG,DAT(B),-YDIR,YORIG,DAT(C),XORIG
F(P)=FEAT/POINT,CART,0,0,0,0,0,1
MEAS/POINT,F(P),1
  PTMEAS/CART,1,2,3,0,0,1
ENDMES
"""


def test_datset_puts_the_origin_at_the_datums_corner():
    res = run(DATUMS + "OUTPUT/FA(P)\n")
    # Machine (100, 200, 5) is the corner; the point was probed at part (1, 2, 3).
    np.testing.assert_allclose([outputs(res, "FA(P)")[0][c] for c in "xyz"], [1, 2, 3],
                               atol=1e-12)


def test_trans_rotate_save_and_recall():
    res = run(DATUMS + """SAVE/DA(PART)
D(T1)=TRANS/XORIG,1,YORIG,FA(P)
OUTPUT/FA(P)
D(R1)=ROTATE/ZAXIS,90
OUTPUT/FA(P)
RECALL/DA(PART)
OUTPUT/FA(P)
RECALL/DA(T1)
OUTPUT/FA(P)
""")
    got = [[o[c] for c in "xyz"] for o in outputs(res, "FA(P)")]
    np.testing.assert_allclose(got, [[0, 0, 3], [0, 0, 3], [1, 2, 3], [0, 0, 3]], atol=1e-12)


def test_rotate_onto_a_feature():
    res = run(LINES + "D(R)=ROTATE/ZAXIS,FA(LY),XDIR\nOUTPUT/FA(LX)\n"
              "D(S)=ROTATE/ZAXIS,FA(LX),-YDIR\nOUTPUT/FA(LX)\n")
    a, b = outputs(res, "FA(LX)")
    # x turned onto LY (machine +y), so y is machine -x: LX (machine +x) runs along -y.
    np.testing.assert_allclose([a[c] for c in "ij"], [0, -1], atol=1e-12)
    # -y turned onto LX is where -y already is: nothing turns.
    np.testing.assert_allclose([b[c] for c in "ij"], [0, -1], atol=1e-12)


def test_a_rotation_by_angle_is_right_handed():
    res = run("F(P)=FEAT/POINT,CART,1,0,0,0,0,1\nMEAS/POINT,F(P),1\n"
              "  PTMEAS/CART,1,0,0,0,0,1\nENDMES\nD(R)=ROTATE/ZAXIS,30\nOUTPUT/FA(P)\n")
    (p,) = outputs(res, "FA(P)")
    np.testing.assert_allclose([p["x"], p["y"]], [math.cos(math.radians(30)),
                                                  -math.sin(math.radians(30))], atol=1e-12)


# --- tolerances ------------------------------------------------------------------------------

def two_holes(d1: float, d2: float, x2: float) -> str:
    out = ""
    for name, cx, d in (("H1", 0.0, d1), ("H2", x2, d2)):
        pts = [(cx + d / 2 * math.cos(t), d / 2 * math.sin(t)) for t in (0.1, 2.2, 4.3)]
        out += f"F({name})=FEAT/CIRCLE,INNER,CART,{cx},0,0,0,0,1,10\n"
        out += circle_block(name, cx, 0.0, pts)
    return out


def test_diameter_and_distance_tolerances():
    res = run(two_holes(10.004, 9.990, 30.0) + """T(D1)=TOL/DIAM,-0.005,0.005
T(D2)=TOL/DIAM,-0.005,0.005
T(AVG)=TOL/DISTB,NOMINL,30,-0.01,0.01
T(MIN)=TOL/DISTB,NOMINL,20,-0.01,0.01,MIN
T(MAX)=TOL/DISTB,NOMINL,40,-0.01,0.01,MAX
OUTPUT/FA(H1),TA(D1),FA(H2),TA(D2),TA(AVG),TA(MIN),TA(MAX)
""")
    get = {o["label"]: o["values"] for o in res.outputs}
    assert get["TA(D1)"]["deviation"] == pytest.approx(0.004, abs=1e-9)
    assert get["TA(D1)"]["status"] == "INTOL"
    assert get["TA(D2)"]["deviation"] == pytest.approx(-0.010, abs=1e-9)
    assert get["TA(D2)"]["status"] == "OUTOL"
    assert get["TA(AVG)"]["actual"] == pytest.approx(30.0, abs=1e-9)
    assert get["TA(MIN)"]["actual"] == pytest.approx(30 - 5.002 - 4.995, abs=1e-9)
    assert get["TA(MAX)"]["actual"] == pytest.approx(30 + 5.002 + 4.995, abs=1e-9)
    assert "TA(D2) = TOL/DIAM,-0.010000,OUTOL" in res.report


def test_angle_between_two_planes():
    t = math.radians(30)
    res = run(PLANE + f"""F(SL)=FEAT/PLANE,CART,0,0,0,{-math.sin(t)!r},0,{math.cos(t)!r}
MEAS/PLANE,F(SL),3
  PTMEAS/CART,0,0,0,{-math.sin(t)!r},0,{math.cos(t)!r}
  PTMEAS/CART,{math.cos(t)!r},0,{math.sin(t)!r},{-math.sin(t)!r},0,{math.cos(t)!r}
  PTMEAS/CART,0,1,0,{-math.sin(t)!r},0,{math.cos(t)!r}
ENDMES
T(A)=TOL/ANGLB,30,-0.1,0.1
OUTPUT/FA(TOP),FA(SL),TA(A)
""")
    assert outputs(res, "TA(A)")[0]["actual"] == pytest.approx(30.0, abs=1e-9)


def test_position_2d_and_3d_in_the_datum_system():
    body = DATUMS + """F(C)=FEAT/CIRCLE,INNER,CART,10,10,-2,0,0,1,6
""" + circle_block("C", 10.003, 9.996, [(10.003 + 3 * math.cos(t), 9.996 + 3 * math.sin(t))
                                        for t in (0.3, 2.4, 4.5)], z=-2.0) + """
T(P2)=TOL/POS,2D,0.02,RFS,DAT(A),DAT(B),DAT(C)
T(P3)=TOL/POS,3D,0.02,RFS
OUTPUT/FA(C),TA(P2),TA(P3)
"""
    res = run(body)
    assert outputs(res, "TA(P2)")[0]["actual"] == pytest.approx(0.01, abs=1e-9)
    assert outputs(res, "TA(P3)")[0]["actual"] == pytest.approx(0.01, abs=1e-9)
    assert "TA(P2) = TOL/POS,2D,0.010000,INTOL" in res.report


def test_position_refuses_a_coordinate_system_not_made_from_its_datums():
    err = runtime_error(DATUMS + "D(M)=DATSET/MCS\n"
                        "T(P2)=TOL/POS,2D,0.02,RFS,DAT(A),DAT(B)\nOUTPUT/FA(P),TA(P2)\n")
    assert err.code == "E0415"
    assert "but the current coordinate system was made from no datums (DATSET/MCS)" in \
        err.message


def test_form_tolerances_apply_to_their_feature_type():
    err = runtime_error(PLANE + "T(R)=TOL/CIRLTY,0.1\nOUTPUT/FA(TOP),TA(R)\n")
    assert err.code == "E0409"
    assert err.message == "OUTPUT: TOL/CIRLTY applies to a CIRCLE or ARC, but FA(TOP) is a " \
                          "PLANE"


def test_a_tolerance_needs_its_features_before_it():
    err = runtime_error(PLANE + "T(D)=TOL/DISTB,NOMINL,1,-1,1\nOUTPUT/FA(TOP),TA(D)\n")
    assert err.message.endswith("evaluates TOL/DISTB on 2 features listed before it in the "
                                "OUTPUT, but it has FA(TOP)")


def test_nominals_and_actuals_are_separate_records():
    res = run("F(C)=FEAT/CIRCLE,INNER,CART,0,0,0,0,0,1,10\n" +
              circle_block("C", 0.5, 0, [(0.5 + 5.1 * math.cos(t), 5.1 * math.sin(t))
                                         for t in (0, 2, 4)]) +
              "OUTPUT/F(C),FA(C)\n")
    f, fa = res.outputs
    assert (f["label"], fa["label"]) == ("F(C)", "FA(C)")
    assert f["values"]["diam"] == 10 and fa["values"]["diam"] == pytest.approx(10.2)
    assert f["values"]["x"] == 0 and fa["values"]["x"] == pytest.approx(0.5)
    assert "points" not in f["values"] and fa["values"]["points"] == 3


def test_output_text_of_every_feature_type():
    res = run("""F(L)=FEAT/LINE,BND,CART,0,0,0,10,0,0,0,0,1
F(A)=FEAT/ARC,INNER,CART,0,0,0,0,0,1,5,0,90
F(S)=FEAT/SPHERE,OUTER,CART,0,0,0,10
F(K)=FEAT/CONE,OUTER,CART,0,0,0,0,0,1,60
F(Y)=FEAT/CYLNDR,OUTER,POL,10,90,0,0,0,1,4,20
F(U)=FEAT/LINE,UNBND,CART,0,0,0,0,1,0,0,0,1
OUTPUT/F(L),F(A),F(S),F(K),F(Y),F(U)
""")
    assert list(res.report[2:8]) == [
        "F(L) = FEAT/LINE,BND,CART,0.000000,0.000000,0.000000,10.000000,0.000000,0.000000,"
        "0.000000,0.000000,1.000000",
        "F(A) = FEAT/ARC,INNER,CART,0.000000,0.000000,0.000000,0.000000,0.000000,1.000000,"
        "5.000000,0.000000,90.000000",
        "F(S) = FEAT/SPHERE,OUTER,CART,0.000000,0.000000,0.000000,10.000000",
        "F(K) = FEAT/CONE,OUTER,CART,0.000000,0.000000,0.000000,0.000000,0.000000,1.000000,"
        "60.000000",
        "F(Y) = FEAT/CYLNDR,OUTER,CART,0.000000,10.000000,0.000000,0.000000,0.000000,"
        "1.000000,4.000000,20.000000",
        "F(U) = FEAT/LINE,UNBND,CART,0.000000,0.000000,0.000000,0.000000,1.000000,0.000000,"
        "0.000000,0.000000,1.000000"]


def test_tolerance_definitions_can_be_output():
    res = run("T(P)=TOL/POS,2D,0.1,RFS\nT(D)=TOL/DISTB,NOMINL,5,-0.1,0.2,MIN\n"
              "OUTPUT/T(P),T(D)\n")
    assert list(res.report[2:4]) == ["T(P) = TOL/POS,2D,0.1,RFS",
                                     "T(D) = TOL/DISTB,NOMINL,5,-0.1,0.2,MIN"]


# --- variables and control -------------------------------------------------------------------

def test_loops_conditions_and_expressions():
    res = run("""DECL/LOCAL,INTGR,I,J
DECL/LOCAL,DOUBLE,S,X
DECL/LOCAL,CHAR,20,T
DECL/LOCAL,BOOL,B
DO/I,10,1,-3
  S=ASSIGN/S+I
ENDDO
DO/J,1,0
  S=ASSIGN/-1000
ENDDO
X=ASSIGN/SQRT(16)+ATAN2(1,1)+MOD(7,3)+ABS(-2)**2
J=ASSIGN/7.9
T=ASSIGN/CONCAT('S=',STR(S),' J=',STR(J))
B=ASSIGN/(X.GE.49.AND..NOT.(S.EQ.0))
IF/(B)
  TEXT/OUTFIL,T
ELSE
  TEXT/OUTFIL,'NO'
ENDIF
IF/(I.EQ.-2)
  TEXT/OUTFIL,CONCAT('I=',STR(I),' X=',STR(X))
ENDIF
""")
    # 10 + 7 + 4 + 1; the loop ends with I one step past its last value.
    assert list(res.report[2:4]) == ["TEXT/OUTFIL,'S=22 J=7'", "TEXT/OUTFIL,'I=-2 X=54'"]


def test_jumpto_leaves_loops_and_labels_stand_alone():
    res = run("""DECL/LOCAL,INTGR,I
DO/I,1,100
  IF/(I.EQ.3)
    JUMPTO/(OUT)
  ENDIF
ENDDO
(OUT)
TEXT/OUTFIL,STR(I)
""")
    assert res.report[2] == "TEXT/OUTFIL,'3'"


def test_a_do_loop_drives_the_table_rows():
    res = run("""DECL/LOCAL,INTGR,I
F(P)=FEAT/POINT,CART,0,0,0,0,0,1
DO/I,1,3
  MEAS/POINT,F(P),1
    PTMEAS/CART,I,0,0,0,0,1
  ENDMES
  OUTPUT/FA(P)
ENDDO
""")
    table = res.table()
    assert [row["FA(P).X"] for row in table.rows] == [1.0, 2.0, 3.0]


@pytest.mark.parametrize("body, code, message", [
    ("DECL/LOCAL,DOUBLE,X\nX=ASSIGN/1/0\n", "E0401", "ASSIGN: division by zero (1 / 0)"),
    ("DECL/LOCAL,DOUBLE,X\nX=ASSIGN/SQRT(-1)\n", "E0402",
     "ASSIGN: SQRT(-1) is not a real number"),
    ("DECL/LOCAL,DOUBLE,X\nX=ASSIGN/'A'+1\n", "E0413",
     "ASSIGN: the left side of + must be a number, but it is text ('A')"),
    ("DECL/LOCAL,CHAR,5,T\nT=ASSIGN/3\n", "E0413",
     "ASSIGN: the value of T must be text, but it is a number (3.0)"),
    ("DECL/LOCAL,INTGR,I\nDO/I,1,5,0\nENDDO\n", "E0410",
     "DO: the DO loop's step must not be zero"),
    ("DECL/LOCAL,INTGR,I\nDO/I,1,5.5\nENDDO\n", "E0410",
     "DO: the DO loop's end must be a whole number, got 5.5"),
])
def test_run_time_errors_of_expressions_and_loops(body, code, message):
    err = runtime_error(body)
    assert (err.code, err.message) == (code, message)
    assert err.line == 4


def test_the_point_count_of_a_measurement_is_checked():
    err = runtime_error("F(TOP)=FEAT/PLANE,CART,0,0,0,0,0,1\nMEAS/PLANE,F(TOP),4\n"
                        "  PTMEAS/CART,0,0,0,0,0,1\n  PTMEAS/CART,1,0,0,0,0,1\n"
                        "  PTMEAS/CART,0,1,0,0,0,1\nENDMES\n")
    assert (err.code, err.line) == ("E0411", 8)
    assert err.message == ("ENDMES: MEAS of F(TOP) declares 4 points, but 3 were measured "
                           "(in MODE/AUTO every point needs a PTMEAS)")


def test_manual_mode_takes_operator_points_by_label():
    m = DryRunMachine(manual={"TOP": [[0, 0, 1], [5, 0, 1], [0, 5, 1]]})
    res = run("MODE/MAN\n" + "F(TOP)=FEAT/PLANE,CART,0,0,0,0,0,1\nMEAS/PLANE,F(TOP),3\n"
              "ENDMES\nOUTPUT/FA(TOP)\n", m)
    assert outputs(res, "FA(TOP)")[0]["z"] == pytest.approx(1.0)


def test_rmeas_moves_its_points_by_the_reference_s_deviation():
    m = DryRunMachine()
    res = run("""F(R)=FEAT/POINT,CART,0,0,0,0,0,1
F(P)=FEAT/POINT,CART,10,0,0,0,0,1
MEAS/POINT,F(R),1
  PTMEAS/CART,0.5,0.25,0,0,0,1
ENDMES
RMEAS/POINT,F(P),1,FA(R)
  PTMEAS/CART,10,0,0,0,0,1
ENDMES
OUTPUT/FA(P)
""", m)
    np.testing.assert_allclose([outputs(res, "FA(P)")[0][c] for c in "xy"], [10.5, 0.25])


def test_a_sensor_whose_diameter_differs_from_the_machine_s_is_noted():
    m = DryRunMachine(tip_radius=1.0)
    res = run("S(P)=SNSDEF/PROBE,FIXED,CART,0,0,1,50,4\nSNSLCT/S(P)\n", m)
    assert res.notes == ("S(P) is declared with a tip of diameter 4, but the machine's tip "
                         "measures 2 (program units); the machine's is used.",)


# --- devices -------------------------------------------------------------------------------

DEVICE = "DID(D)=DEVICE/STOR,'{}'\nOPEN/DID(D),FDATA,DMIS,OUTPUT\n" \
         "TEXT/OUTFIL,'HELLO'\nWRITE/DID(D),'X=',3\nCLOSE/DID(D)\n"


def test_device_output_is_kept_for_the_caller(tmp_path):
    res = run(DEVICE.format("out.dmo"), output_dir=tmp_path)
    assert res.devices == {str(tmp_path / "out.dmo"): "DMISMN/'T',05.3\nUNITS/MM,ANGDEC\n"
                           "TEXT/OUTFIL,'HELLO'\nX=3\nENDFIL\n"}
    assert not (tmp_path / "out.dmo").exists()


@pytest.mark.parametrize("name, fragment", [
    ("../out.dmo", "is outside the run's folder"),
    ("/etc/out.dmo", "is outside the run's folder"),
    ("C:\\\\imts.dmo", "is a Windows path, outside the run's folder"),
    ("nowhere/out.dmo", "the folder"),
])
def test_device_files_are_confined_to_the_run_s_folder(tmp_path, name, fragment):
    err = runtime_error(DEVICE.format(name), output_dir=tmp_path)
    assert err.code == "E0414" and fragment in err.message
    assert err.line == 3


def test_allowed_folders_and_protected_inputs(tmp_path):
    other = tmp_path / "other"
    other.mkdir()
    inside = tmp_path / "run"
    inside.mkdir()
    res = run(DEVICE.format(str(other / "x.dmo")), output_dir=inside, allow_paths=(other,))
    assert list(res.devices) == [str(other / "x.dmo")]
    part = inside / "part.toml"
    part.write_text("")
    err = runtime_error(DEVICE.format("part.toml"), output_dir=inside, protected=(part,))
    assert err.code == "E0414" and "is one of the run's inputs" in err.message


def test_without_device_files_nothing_is_resolved(tmp_path):
    res = run(DEVICE.format("C:\\\\imts.dmo"), output_dir=tmp_path, device_files=False)
    assert res.complete and res.devices == {}


# --- tolerances to datums (gmpc.gdt) ----------------------------------------------------

def plane_block(name: str, pts, normal) -> str:
    out = [f"MEAS/PLANE,F({name}),{len(pts)}"]
    out += [f"  PTMEAS/CART,{float(x)!r},{float(y)!r},{float(z)!r},{normal[0]},{normal[1]},"
            f"{normal[2]}" for x, y, z in pts]
    return "\n".join(out + ["ENDMES"]) + "\n"


GRID = [(u, v) for u in np.linspace(0, 1, 5) for v in np.linspace(0, 1, 5)]
DATUM_A = ("F(A)=FEAT/PLANE,CART,40,25,0,0,0,-1\n"
           + plane_block("A", [(80 * u, 50 * v, 0.0) for u, v in GRID], (0, 0, -1))
           + "DATDEF/FA(A),DAT(A)\n")


def test_perpendicularity_and_parallelism_go_to_gmpc_gdt():
    # gmpc.gdt's own example: a face 40 mm tall leaning 0.02 mm out of square with A.
    face = [(0.02 * v, 50 * u, 40 * v) for u, v in GRID]
    top = [(80 * u, 50 * v, 30 + 0.01 * u) for u, v in GRID]
    res = run(DATUM_A + "F(S)=FEAT/PLANE,CART,0,25,20,-1,0,0\n"
              + plane_block("S", face, (-1, 0, 0))
              + "F(T)=FEAT/PLANE,CART,40,25,30,0,0,1\n" + plane_block("T", top, (0, 0, 1))
              + "T(PE)=TOL/PERPEND,0.05,DAT(A)\nT(PA)=TOL/PARLEL,0.005,DAT(A)\n"
              "OUTPUT/FA(S),TA(PE),FA(T),TA(PA)\n")
    (pe,) = outputs(res, "TA(PE)")
    assert pe["actual"] == pytest.approx(0.02, abs=1e-12) and pe["status"] == "INTOL"
    assert pe["characteristic"] == "perpendicularity"
    (pa,) = outputs(res, "TA(PA)")
    assert pa["actual"] == pytest.approx(0.01, abs=1e-12) and pa["status"] == "OUTOL"
    assert "TA(PA) = TOL/PARLEL,0.010000,OUTOL" in res.report


def _cylinder_block(name: str, cx: float, cy: float, r: float, zs, side="INNER") -> str:
    s = 1 if side == "INNER" else -1
    out = [f"F({name})=FEAT/CYLNDR,{side},CART,{cx},{cy},{zs[0]},0,0,1,{2 * r}",
           f"MEAS/CYLNDR,F({name}),{12 * len(zs)}"]
    for z in zs:
        for t in np.linspace(0, 2 * math.pi, 12, endpoint=False):
            t = float(t)
            x, y = cx + r * math.cos(t), cy + r * math.sin(t)
            out.append(f"  PTMEAS/CART,{x!r},{y!r},{z},{-s * math.cos(t)!r},"
                       f"{-s * math.sin(t)!r},0")
    return "\n".join(out + ["ENDMES"]) + "\n"


def test_coaxiality_and_concentricity_to_a_datum_axis():
    body = (_cylinder_block("D", 0, 0, 10, (-5, -15)) + "DATDEF/FA(D),DAT(D)\n"
            + _cylinder_block("H", 0.03, 0.04, 5, (-20, -30))
            + "T(CO)=TOL/COAXIAL,0.2,DAT(D)\nT(CC)=TOL/CONCEN,0.05,DAT(D)\n"
            "OUTPUT/FA(H),TA(CO),TA(CC)\n")
    res = run(body)
    # The hole's axis is 0.05 from the datum's all along: a zone of diameter 0.1.
    assert outputs(res, "TA(CO)")[0]["actual"] == pytest.approx(0.1, abs=1e-9)
    (cc,) = outputs(res, "TA(CC)")
    assert cc["actual"] == pytest.approx(0.1, abs=1e-9) and cc["status"] == "OUTOL"


def test_profile_of_a_surface_and_of_a_line():
    wavy = [(80 * u, 50 * v, 0.003 * math.cos(2 * math.pi * u)) for u, v in GRID]
    circle = [(5 * math.cos(t) + 0.002 * math.cos(3 * t) * math.cos(t),
               5 * math.sin(t) + 0.002 * math.cos(3 * t) * math.sin(t))
              for t in np.linspace(0, 2 * math.pi, 24, endpoint=False)]
    res = run("F(W)=FEAT/PLANE,CART,40,25,0,0,0,1\n" + plane_block("W", wavy, (0, 0, 1))
              + "F(C)=FEAT/CIRCLE,INNER,CART,0,0,0,0,0,1,10\n" + circle_block("C", 0, 0, circle)
              + "T(PS)=TOL/PROFS,-0.005,0.005\nT(PL)=TOL/PROFL,-0.001,0.001\n"
              "OUTPUT/FA(W),TA(PS),FA(C),TA(PL)\n")
    # Free zones: twice the largest deviation from the best-placed nominal.
    assert outputs(res, "TA(PS)")[0]["actual"] == pytest.approx(0.006, abs=1e-9)
    (pl,) = outputs(res, "TA(PL)")
    assert pl["actual"] == pytest.approx(0.004, abs=1e-9) and pl["status"] == "OUTOL"


def test_position_at_mmc_takes_its_bonus_from_the_diameter_tolerance():
    # gmpc.gdt's example: a hole 0.03 right of and 0.04 above (40, 25), diameter 10, limits
    # 9.98 to 10.1: position 0.1 against 0.09 + a bonus of 0.02.
    a = [(100 * u, 60 * v, 0.0) for u, v in GRID]
    b = [(0.0, 60 * u, -20 * v) for u, v in GRID]
    c = [(100 * u, 0.0, -20 * v) for u, v in GRID]
    body = ("F(A)=FEAT/PLANE,CART,50,30,0,0,0,1\nF(B)=FEAT/PLANE,CART,0,30,-10,-1,0,0\n"
            "F(C)=FEAT/PLANE,CART,50,0,-10,0,-1,0\n"
            + plane_block("A", a, (0, 0, 1)) + plane_block("B", b, (-1, 0, 0))
            + plane_block("C", c, (0, -1, 0))
            + "DATDEF/FA(A),DAT(A)\nDATDEF/FA(B),DAT(B)\nDATDEF/FA(C),DAT(C)\n"
            "D(P)=DATSET/DAT(A),ZDIR,ZORIG,DAT(B),-XDIR,XORIG,DAT(C),YORIG\n"
            "F(H)=FEAT/CIRCLE,INNER,CART,40,25,-10,0,0,1,10\n"
            + circle_block("H", 40.03, 25.04, [(40.03 + 5 * math.cos(t), 25.04 + 5 * math.sin(t))
                                               for t in np.linspace(0, 6, 12)], z=-10)
            + "T(D)=TOL/DIAM,-0.02,0.1\nT(P)=TOL/POS,2D,0.09,MMC,DAT(A),DAT(B),DAT(C)\n"
            "OUTPUT/FA(H),TA(D),TA(P)\n")
    (p,) = outputs(run(body), "TA(P)")
    assert p["actual"] == pytest.approx(0.1, abs=1e-9)
    assert p["bonus"] == pytest.approx(0.02, abs=1e-9) and p["status"] == "INTOL"
    err = runtime_error(body.replace("OUTPUT/FA(H),TA(D),TA(P)", "OUTPUT/FA(H),TA(P)"))
    assert err.code == "E0411" and "output its TOL/DIAM first in the same OUTPUT" in \
        err.message


def test_a_best_fit_of_one_feature_refits_its_points_by_the_geoalg_in_force():
    if "minimum_zone" not in methods("cylinder"):
        pytest.skip("gmpc.geometry has no minimum-zone cylinder")
    body = ("DECL/LOCAL,INTGR,I\nDECL/LOCAL,DOUBLE,A,Z,R\n"
            "F(CY)=FEAT/CYLNDR,INNER,CART,0,0,-5,0,0,1,8\nMEAS/CYLNDR,F(CY),18\n"
            "  DO/I,0,17\n    A=ASSIGN/I*40\n    Z=ASSIGN/-2-MOD(I,3)*3\n"
            "    R=ASSIGN/4+0.01*COS(2*A)+0.004*MOD(I,2)+0.003*SIN(5*A)\n"
            "    PTMEAS/POL,R,A,Z,-COS(A),-SIN(A),0\n  ENDDO\nENDMES\n"
            "GEOALG/CYLNDR,MINMAX\nCONST/CYLNDR,F(CZ),BF,FA(CY)\n"
            "T(C)=TOL/CYLCTY,1\nOUTPUT/FA(CY),TA(C),FA(CZ),TA(C)\n")
    res = run(body)
    ls, mz = outputs(res, "TA(C)")
    pts = np.array(run_program(program(body), DryRunMachine()).elements["FA(CY)"]["points"])
    assert ls["actual"] == pytest.approx(gmpc.fit_cylinder(pts).form_error, abs=1e-12)
    assert mz["actual"] == pytest.approx(
        gmpc.fit_cylinder(pts, method="minimum_zone").form_error, abs=1e-12)
    assert mz["actual"] <= ls["actual"] + 1e-12
    assert (ls["algorithm"], mz["algorithm"]) == ("LSTSQR", "MINMAX")


def test_a_refit_needs_one_measured_feature_of_its_type():
    from gmpc.interpreter import check

    (d,) = check(HEAD + PLANE + "CONST/CYLNDR,F(C),BF,FA(TOP),FA(TOP)\nENDFIL\n",
                 dialect="dmis")
    assert d.message == ("CONST/CYLNDR,...,BF fits anew the points of one measured CYLNDR, "
                         "as in CONST/CYLNDR,F(n),BF,FA(m)")
