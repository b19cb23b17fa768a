"""What statements do when they run. Expected values come from constructions with
known answers (points placed by MEASURE on the dry-run machine, which returns its
nominal points), from the thesis's programs, or from gmpc.geometry on the same points."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gmpc
from gmpc.errors import ProgramRuntimeError
from gmpc.interpreter import parse, run_program
from gmpc.machine import DryRunMachine

from ._machines import BlockMachine, BoreMachine


def run(text: str, machine=None, **kw):
    return run_program(parse(text), machine or DryRunMachine(units="inch"), **kw)


def runtime_error(text: str, machine=None, **kw) -> ProgramRuntimeError:
    with pytest.raises(ProgramRuntimeError) as info:
        run(text, machine, **kw)
    return info.value


# --- loops and jumps ---------------------------------------------------------------------

@pytest.mark.parametrize("args, expected", [
    ("20,2,1", list(range(2, 21))),          # Appendix A: 19 iterations, 2..20
    ("3,,", [1, 2, 3]),                      # empty start and step default to 1
    ("6,1,2", [1, 3, 5]),
    ("1,5,-2", [5, 3, 1]),
    ("1,2,1", []),                           # start past the last value: no iteration
    ("2.5,1,1", [1, 2]),
])
def test_loop_counts_from_start_to_last(args, expected):
    res = run(f"PRINT_OPTION/AXES; R\nLOOP/TIMES; {args}\nC.SC1 = CALCULATION/COPY; "
              "LOOP.SC1\nENDOF/LOOP;")
    assert res.values("C") == [float(v) for v in expected]


def test_loop_sc2_is_the_last_value_and_bounds_are_read_once():
    res = run("N.SC2 = CALCULATION/COPY; 3\nPRINT_OPTION/AXES; D\nLOOP/TIMES; N.SC2,1,1\n"
              "L.SC2 = CALCULATION/COPY; LOOP.SC2\nN.SC2 = CALCULATION/COPY; 10\n"
              "ENDOF/LOOP;")
    assert res.values("L") == [3.0, 3.0, 3.0]


def test_nested_loops_shadow_and_restore_the_counter():
    res = run("PRINT_OPTION/AXES; R\nLOOP/TIMES; 2,1,1\nO.SC1 = CALCULATION/COPY; LOOP.SC1\n"
              "LOOP/TIMES; 3,1,1\nI.SC1 = CALCULATION/COPY; LOOP.SC1\nENDOF/LOOP;\n"
              "B.SC1 = CALCULATION/COPY; LOOP.SC1\nENDOF/LOOP;")
    assert res.values("O") == [1.0, 2.0]
    assert res.values("I") == [1.0, 2.0, 3.0] * 2
    assert res.values("B") == [1.0, 2.0]


def test_zero_step_is_a_runtime_error():
    err = runtime_error("X.SC1 = CALCULATION/COPY; 1\nLOOP/TIMES; 3,1,0\nENDOF/LOOP;")
    assert (err.code, err.line) == ("E0410", 2)
    assert "step must not be zero" in err.message


@pytest.mark.parametrize("rel, a, b, jumps", [
    ("EQ", 2, 2, True), ("EQ", 2, 3, False), ("NE", 2, 3, True), ("NE", 3, 3, False),
    ("GT", 3, 2, True), ("GT", 2, 2, False), ("LT", 2, 3, True), ("LT", 3, 3, False),
    ("GE", 3, 3, True), ("GE", 2, 3, False), ("LE", 3, 3, True), ("LE", 4, 3, False),
])
def test_iftest_relations(rel, a, b, jumps):
    res = run(f"A.SC1 = CALCULATION/COPY; {a}\nB.SC1 = CALCULATION/COPY; {b}\n"
              f"PRINT_OPTION/AXES; R\nIFTEST/{rel}; A.SC1,B.SC1,SKIP\n"
              "HIT.SC1 = CALCULATION/COPY; 1\nSKIP = LABEL/;")
    assert res.values("HIT") == ([] if jumps else [1.0])


def test_backward_goto_makes_a_while_loop():
    res = run("I.SC1 = CALCULATION/COPY; 0\nAGAIN = LABEL/;\nPRINT_OPTION/AXES; R\n"
              "I.SC1 = CALCULATION/ADD; I.SC1,1\nPRINT_OPTION/AXES;\n"
              "IFTEST/LT; I.SC1,4,AGAIN")
    assert res.values("I") == [1.0, 2.0, 3.0, 4.0]


def test_a_jump_out_of_a_loop_leaves_it():
    res = run("PRINT_OPTION/AXES; R\nLOOP/TIMES; 10,1,1\nC.SC1 = CALCULATION/COPY; LOOP.SC1\n"
              "IFTEST/EQ; LOOP.SC1,3,OUT\nENDOF/LOOP;\nOUT = LABEL/;\n"
              "LOOP/TIMES; 2,1,1\nD.SC1 = CALCULATION/COPY; LOOP.SC1\nENDOF/LOOP;")
    assert res.values("C") == [1.0, 2.0, 3.0]
    assert res.values("D") == [1.0, 2.0]


def test_endof_program_stops():
    res = run("PRINT_OPTION/AXES; R\nA.SC1 = CALCULATION/COPY; 1\nENDOF/PROGRAM;\n"
              "B.SC1 = CALCULATION/COPY; 2")
    assert res.values("A") == [1.0] and res.values("B") == [] and res.complete


def test_step_limit_stops_a_runaway_program():
    err = runtime_error("AGAIN = LABEL/;\nX.SC1 = CALCULATION/COPY; 1\nGOTO/LABEL; AGAIN",
                        max_steps=1000)
    assert err.code == "E0405" and "1000 steps" in err.message
    assert err.partial.complete is False and err.partial.steps == 1001


def test_hits_count_against_the_step_limit():
    text = ("TOP = GEOMETRIC/PLANE;\n MEASURE/; 0,0,0,0,0,-1\n MEASURE/; 1,0,0,0,0,-1\n"
            " MEASURE/; 0,1,0,0,0,-1\n DONE/;\nC = AUTO/CIR; TOP,IC,100000,0,0,-1,2,0,360\n"
            "DONE/;")
    err = runtime_error(text, max_steps=5000)
    assert err.code == "E0405" and err.line == 6


# --- names, arrays, slots ----------------------------------------------------------------

def test_arrays_are_indexed_by_the_innermost_counter():
    res = run("LOOP/TIMES; 3,1,1\nEL[] = GEOMETRIC/POINT; YES\n"
              "MEASURE/; LOOP.SC1,0,0,0,0,-1\nDONE/;\nENDOF/LOOP;\n"
              "PRINT_OPTION/AXES; D\nX.SC2 = CALCULATION/COPY; EL[2].X")
    assert res.values("X") == [2.0]
    assert sorted(n for n in res.elements if n.startswith("EL")) == ["EL[1]", "EL[2]",
                                                                      "EL[3]"]


def test_fixed_slots_of_circles_distances_angles_and_probe():
    # A circle through four nominal points of radius 2 about (1, 1).
    text = ("TOP = GEOMETRIC/PLANE;\n MEASURE/; 0,0,0,0,0,-1\n MEASURE/; 4,0,0,0,0,-1\n"
            " MEASURE/; 0,4,0,0,0,-1\n DONE/;\n"
            "C = GEOMETRIC/CIRCLE; TOP\n MEASURE/; 3,1,0,1,0,0\n MEASURE/; 1,3,0,0,1,0\n"
            " MEASURE/; -1,1,0,-1,0,0\n MEASURE/; 1,-1,0,0,-1,0\n DONE/;\n"
            "PRINT_OPTION/AXES; D\nR.SC2 = CALCULATION/COPY; C.SC1\n"
            "DI.SC2 = CALCULATION/COPY; C.SC2\nPR.SC2 = CALCULATION/COPY; PROBE.SC1\n"
            "PD.SC2 = CALCULATION/COPY; PROBE.SC2\n"
            "D = DISTANCE/2D; ORIGIN,C,TOP\nDD.SC2 = CALCULATION/COPY; D.SC2\n"
            "C.SC2 = CALCULATION/COPY; 10\nR2.SC2 = CALCULATION/COPY; C.SC1\n"
            "T.SC2 = CALCULATION/COPY; C.TYP")
    res = run(text, DryRunMachine(units="inch", tip_radius=0.0625))
    assert res.values("R") == pytest.approx([2.0], abs=1e-12)
    assert res.values("DI") == pytest.approx([4.0], abs=1e-12)
    assert res.values("PR") == [0.0625] and res.values("PD") == [0.125]
    assert res.values("DD") == pytest.approx([math.sqrt(2)], abs=1e-12)
    assert res.values("R2") == [5.0]   # writing the diameter sets the radius
    assert res.values("T") == [4.0]


def test_an_angle_slot_can_be_rewritten_as_appendix_a_does():
    res = run("TOP = GEOMETRIC/PLANE;\n MEASURE/; 0,0,0,0,0,-1\n MEASURE/; 4,0,0,0,0,-1\n"
              " MEASURE/; 0,4,0,0,0,-1\n DONE/;\n"
              "L2 = GEOMETRIC/2D_LINE; TOP\n MEASURE/; 5,0,0,0,0,-1\n"
              " MEASURE/; 0,3.5,0,0,0,-1\n DONE/;\nSEA = ANGLE/BETWEEN; L2,XAXIS\n"
              "PRINT_OPTION/AXES; A\nSEA.SC3 = CALCULATION/SUB; 180,SEA.SC3")
    # L2 runs from (5, 0) to (0, 3.5): 180 - atan(3.5/5) from the x axis, so the
    # rewritten slot holds atan(3.5/5) = 34.9920202 deg.
    assert res.values("SEA") == pytest.approx([math.degrees(math.atan2(3.5, 5))], abs=1e-10)
    assert res.elements["SEA"]["values"]["SC3"] == pytest.approx(34.9920202, abs=1e-7)


def test_component_assignment_creates_a_point_in_the_current_alignment():
    res = run("PP.X = CALCULATION/COPY; 1.5\nPP.Y = CALCULATION/COPY; -2\n"
              "PP.TYP = CALCULATION/COPY; 1\nPRINT_OPTION/AXES; XYZ\n"
              "PP.Z = CALCULATION/COPY; 0.25")
    (p,) = res.printed
    assert (p.name, p.kind, p.values) == ("PP", "POINT", {"X": 1.5, "Y": -2.0, "Z": 0.25})


def test_a_name_read_before_any_statement_defines_it_is_a_runtime_error():
    # W is defined later in the loop, so the binder accepts the read; the first
    # iteration reads it too early.
    err = runtime_error("LOOP/TIMES; 2,1,1\nV.SC2 = CALCULATION/COPY; W.SC2\n"
                        "W.SC2 = CALCULATION/COPY; 1\nENDOF/LOOP;")
    assert (err.code, err.line, err.column) == ("E0406", 2, 27)
    assert "W has no value yet" in err.message


def test_a_free_slot_must_be_assigned_before_it_is_read():
    err = runtime_error("W.SC2 = CALCULATION/COPY; 1\nLOOP/TIMES; 2,1,1\n"
                        "V.SC2 = CALCULATION/COPY; W.SC1\nW.SC1 = CALCULATION/COPY; 1\n"
                        "ENDOF/LOOP;")
    assert (err.code, err.line) == ("E0407", 3)
    assert err.message == "CALCULATION/COPY: W.SC1 has never been assigned"


def test_typ_cannot_change_an_elements_kind():
    err = runtime_error("D = DISTANCE/2D; ORIGIN,ORIGIN\nD.TYP = CALCULATION/COPY; 1")
    assert err.code == "E0407" and "its own type code (5)" in err.message


# --- alignment -----------------------------------------------------------------------------

_FRAME = (  # TOP: z = 0; FX: the line y = 1 running toward -x; O: the point (2, 1, 0)
    "TOP = GEOMETRIC/PLANE;\n MEASURE/; 0,0,0,0,0,-1\n MEASURE/; 4,0,0,0,0,-1\n"
    " MEASURE/; 0,4,0,0,0,-1\n DONE/;\n"
    "FX = GEOMETRIC/2D_LINE; TOP\n MEASURE/; 5,1,0,0,-1,0\n MEASURE/; 3,1,0,0,-1,0\n DONE/;\n"
    "O = GEOMETRIC/POINT; YES\n MEASURE/; 2,1,0,0,-1,0\n DONE/;\n"
    "P = GEOMETRIC/POINT; YES\n MEASURE/; 1,3,0.5,0,0,-1\n DONE/;\n")


def test_elements_are_read_in_the_alignment_current_when_read():
    res = run(_FRAME + "PRINT_OPTION/AXES; XYZ\nA = PROJECTION/POINT; P,TOP\n"
              "ALIGNMENT/PART; TOP,FX,O,XYZ\nB = PROJECTION/POINT; P,TOP\n"
              "ALIGNMENT/SAVE; PARTA,FIRST\nQ.X = CALCULATION/COPY; 1\n"
              "PRINT_OPTION/AXES;\nALIGNMENT/PART; TOP,XAXIS,ORIGIN,Z\n"
              "PRINT_OPTION/AXES; XYZ\nC = PROJECTION/POINT; P,TOP\n"
              "ALIGNMENT/RECALL; PARTA\nD = PROJECTION/POINT; P,TOP")
    by = {p.name: p.values for p in res.printed}
    assert by["A"] == {"X": 1.0, "Y": 3.0, "Z": 0.0}
    # x runs toward machine -x from (2, 1): machine (1, 3) is part (1, -2).
    assert by["B"] == pytest.approx({"X": 1.0, "Y": -2.0, "Z": 0.0}, abs=1e-12)
    # A point written in the part frame is stored in machine coordinates.
    assert res.elements["Q"]["values"]["X"] == pytest.approx(1.0)
    assert by["C"] == pytest.approx({"X": 1.0, "Y": -2.0, "Z": 0.0}, abs=1e-12)
    assert by["D"] == pytest.approx({"X": 1.0, "Y": -2.0, "Z": 0.0}, abs=1e-12)


def test_builtin_axes_follow_the_alignment():
    m = DryRunMachine(units="inch")
    res = run(_FRAME + "ALIGNMENT/PART; TOP,FX,O,XYZ\nMOVE/TO; 1,0,0\n"
              "PRINT_OPTION/AXES; D\nI.SC1 = CALCULATION/COPY; XAXIS.I\n"
              "J.SC1 = CALCULATION/COPY; YAXIS.J\nK.SC1 = CALCULATION/COPY; ZAXIS.K\n"
              "OX.SC1 = CALCULATION/COPY; ORIGIN.X\nMOVE/BY; 0,2,0\n", m)
    assert [res.values(n)[0] for n in ("I", "J", "K", "OX")] == [1.0, 1.0, 1.0, 0.0]
    # MOVE/TO 1,0,0 in the part is machine (1, 1, 0); MOVE/BY 0,2,0 is machine -y 2.
    np.testing.assert_allclose(m.position(), [1.0, -1.0, 0.0], atol=1e-12)


def test_measure_takes_its_point_and_vector_in_the_current_alignment():
    m = BlockMachine(origin=(1.0, 2.0, 0.0), rotation=90.0)
    prog = ("TOP = GEOMETRIC/PLANE;\n MANUAL/; 3\n DONE/;\nFORX = GEOMETRIC/2D_LINE; TOP\n"
            " MANUAL/; 2\n DONE/;\nFORY = GEOMETRIC/2D_LINE; TOP\n MANUAL/; 2\n DONE/;\n"
            "FORO = INTERSECT/POINT; FORX,FORY\nALIGNMENT/PART; TOP,FORX,FORO,XYZ\n"
            "P = GEOMETRIC/POINT; YES\n MEASURE/; 2,3.5,-0.1,-YAXIS.I,-YAXIS.J,-YAXIS.K\n"
            " DONE/;\nPRINT_OPTION/AXES; XYZ\nQ = PROJECTION/POINT; P,FORX")
    res = run(prog, m)
    nominal, approach, search = m.probes[-1]
    # part (2, 3.5, -0.1) on a block at (1, 2) turned 90 deg is machine (-2.5, 4).
    np.testing.assert_allclose(nominal, [1 - 3.5, 2 + 2, -0.1], atol=1e-12)
    np.testing.assert_allclose(approach, [1.0, 0.0, 0.0], atol=1e-12)
    assert search == pytest.approx(0.5)   # the default search distance, 0.5 in
    # Projected onto FORX, which lies in TOP (z = 0).
    assert res.printed[0].values == pytest.approx({"X": 2.0, "Y": 0.0, "Z": 0.0},
                                                  abs=1e-12)


# --- AUTO/CIR ------------------------------------------------------------------------------

def _angles(machine: BoreMachine, n: int) -> list[float]:
    out = []
    for _, approach, _ in machine.probes[-n:]:
        a = math.degrees(math.atan2(approach[1], approach[0])) % 360.0
        out.append(0.0 if a > 360.0 - 1e-9 else a)
    return out


@pytest.mark.parametrize("n, start, end, expected", [
    (5, 0, 360, [0, 90, 180, 270, 0]),        # inclusive: a full sweep repeats its first hit
    (3, 0, 180, [0, 90, 180]),               # Appendix B's N = 3 case
    (4, 30, 90, [30, 50, 70, 90]),
])
def test_auto_cir_spreads_hits_from_start_to_end_inclusive(n, start, end, expected):
    m = BoreMachine(centre=(0.0, 0.0), radius=1.5)
    run("TOP = GEOMETRIC/PLANE;\n MANUAL/; 3\n DONE/;\n"
        f"C = AUTO/CIR; TOP,IC,{n},0,0,-0.2,3,{start},{end}\nDONE/;", m)
    assert _angles(m, n) == pytest.approx(expected, abs=1e-9)


def test_auto_cir_inside_probes_outward_and_outside_inward():
    m = DryRunMachine(units="inch")
    res = run("TOP = GEOMETRIC/PLANE;\n MEASURE/; 0,0,0,0,0,-1\n MEASURE/; 4,0,0,0,0,-1\n"
              " MEASURE/; 0,4,0,0,0,-1\n DONE/;\nA = AUTO/CIR; TOP,IC,4,1,1,-0.5,2,0,270\n"
              "MOVE/TO; 0,0,1\nDONE/;\nB = AUTO/CIR; TOP,OC,4,1,1,-0.5,2,0,270\nDONE/;\n"
              "RAW = BUFFER/DUMP;\nPRINT_OPTION/AXES; XYR\nP = GEOMETRIC/POINT; NO\n"
              "RECALL/; RAW,2,1\nDONE/;", m)
    # hit 2 of B is at 90 deg: (1, 2, -0.5); travelling inward (-y), the ball centre
    # is one tip radius before it, at y = 3.
    assert res.printed[0].values == pytest.approx({"X": 1.0, "Y": 3.0}, abs=1e-12)
    assert res.elements["A"]["values"]["SC2"] == pytest.approx(2.0, abs=1e-12)
    assert res.elements["A"]["values"]["Z"] == pytest.approx(0.0, abs=1e-12)


def test_appendix_b_formula_on_an_off_centre_sweep_matches_an_independent_computation():
    # Hits on rays from a point c off the bore's axis, N hits 0..360 inclusive; the
    # thesis's A = 2 sum(x)/N computed here from the exact ray-circle intersections.
    radius, c = 1.52, np.array([-0.19, -0.06])
    m = BoreMachine(centre=(0.0, 0.0), radius=radius)
    prog = ("TOP = GEOMETRIC/PLANE;\n MANUAL/; 3\n DONE/;\n"
            f"O.X = CALCULATION/COPY; {c[0]}\nO.Y = CALCULATION/COPY; {c[1]}\n"
            "NEWO = PROJECTION/POINT; O,TOP\nALIGNMENT/PART; TOP,XAXIS,NEWO,XYZ\n"
            "LOOP/TIMES; 20,4,1\nN.SC1 = CALCULATION/COPY; LOOP.SC1\n"
            "DP = AUTO/CIR; TOP,IC,LOOP.SC1,0,0,-0.3,2.64,0,360\nDONE/;\nPTS = BUFFER/DUMP;\n"
            "SX.SC2 = CALCULATION/COPY; 0\nLOOP/TIMES; N.SC1,,\nDP = GEOMETRIC/POINT; YES\n"
            "RECALL/; PTS,LOOP.SC1,1\nDONE/;\nSX.SC2 = CALCULATION/ADD; SX.SC2,DP.X\n"
            "ENDOF/LOOP;\nPRINT_OPTION/AXES; D\nA.SC2 = CALCULATION/DIVIDE; SX.SC2,N.SC1\n"
            "PRINT_OPTION/AXES;\nENDOF/LOOP;")
    res = run(prog, m)
    expected = []
    for n in range(4, 21):
        total = 0.0
        for k in range(n):
            t = math.radians(360.0 * k / (n - 1))
            u = np.array([math.cos(t), math.sin(t)])
            s = -c @ u + math.sqrt((c @ u) ** 2 - c @ c + radius ** 2)
            total += s * u[0]
        expected.append(total / n)
    assert res.values("A") == pytest.approx(expected, abs=1e-12)


# --- units ---------------------------------------------------------------------------------

def test_program_units_are_converted_at_the_machine():
    m = DryRunMachine(units="inch", tip_radius=0.0625)
    res = run("UNITS/METRIC;\nMOVE/TO; 25.4,50.8,0\nPRINT_OPTION/AXES; D\n"
              "R.SC2 = CALCULATION/COPY; PROBE.SC1\nP = GEOMETRIC/POINT; YES\n"
              " MEASURE/; 254,0,0,0,0,-1\n DONE/;\nX.SC2 = CALCULATION/COPY; P.X\n"
              "UNITS/ENGLISH;\nY.SC2 = CALCULATION/COPY; P.X", m)
    assert res.values("R") == pytest.approx([1.5875])
    assert res.values("X") == pytest.approx([254.0]) and res.values("Y") == pytest.approx(
        [10.0])
    assert res.units == "inch"


def test_setup_parameters_set_the_search_distance():
    m = BoreMachine(centre=(0.0, 0.0), radius=1.5)
    run("SETUP/PARAMETERS; 100.0,2,80,0.0917,0.25,100.0,100.0,25\n"
        "TOP = GEOMETRIC/PLANE;\n MANUAL/; 3\n DONE/;\nC = AUTO/CIR; TOP,IC,3,0,0,-0.2,3,0,"
        "180\nDONE/;", m)
    assert {p[2] for p in m.probes} == {0.25}


def test_qualify_old_tip_selects_the_tool():
    class Recorder(DryRunMachine):
        def select_tool(self, name):
            self.selected = name
            return super().select_tool(name)

    m = Recorder(units="inch")
    run("QUALIFY/RECALL; TIPS\nQUALIFY/OLD_TIP; 1", m)
    assert m.selected == "1"


# --- constructions and evaluations ---------------------------------------------------------

_PLANE = ("TOP = GEOMETRIC/PLANE;\n MEASURE/; 0,0,0,0,0,-1\n MEASURE/; 4,0,0,0,0,-1\n"
          " MEASURE/; 0,4,0,0,0,-1\n DONE/;\n")


def test_distance_2d_between_points_lines_and_both():
    res = run(_PLANE + "A = GEOMETRIC/2D_LINE; TOP\n MEASURE/; 0,1,0,0,-1,0\n"
              " MEASURE/; 5,1,0,0,-1,0\n DONE/;\nB = GEOMETRIC/2D_LINE; TOP\n"
              " MEASURE/; 0,4,0,0,1,0\n MEASURE/; 5,4,0,0,1,0\n DONE/;\n"
              "P = GEOMETRIC/POINT; YES\n MEASURE/; 3,5,2,0,0,-1\n DONE/;\n"
              "PRINT_OPTION/AXES; DXY\nW = DISTANCE/2D; A,B,TOP\nPL = DISTANCE/2D; P,A,TOP\n"
              "LP = DISTANCE/2D; A,P,TOP\nPP = DISTANCE/2D; ORIGIN,P")
    by = {p.name: p.values for p in res.printed}
    assert by["W"] == pytest.approx({"D": 3.0, "X": 0.0, "Y": 3.0}, abs=1e-12)
    assert by["PL"] == pytest.approx({"D": 4.0, "X": 0.0, "Y": -4.0}, abs=1e-12)
    assert by["LP"] == pytest.approx({"D": 4.0, "X": 0.0, "Y": 4.0}, abs=1e-12)
    assert by["PP"] == pytest.approx({"D": math.hypot(3, 5), "X": 3.0, "Y": 5.0}, abs=1e-12)


def test_angle_between_directed_lines_and_planes():
    res = run(_PLANE + "L = GEOMETRIC/2D_LINE; TOP\n MEASURE/; 5,0,0,0,0,-1\n"
              " MEASURE/; 0,3.5,0,0,0,-1\n DONE/;\n"
              "S = GEOMETRIC/PLANE;\n MEASURE/; 0,0,0,1,0,0\n MEASURE/; 0,1,0,1,0,0\n"
              " MEASURE/; 0,0,1,1,0,0\n DONE/;\nPRINT_OPTION/AXES; A\n"
              "A1 = ANGLE/BETWEEN; L,XAXIS\nA2 = ANGLE/BETWEEN; XAXIS,L\n"
              "A3 = ANGLE/BETWEEN; TOP,S\nA4 = ANGLE/BETWEEN; L,S")
    by = {p.name: p.values["A"] for p in res.printed}
    sea = 180.0 - math.degrees(math.atan2(3.5, 5.0))     # about 145 deg, Table 4.1's SEA
    assert by["A1"] == pytest.approx(sea, abs=1e-10) and by["A2"] == by["A1"]
    assert by["A3"] == pytest.approx(90.0, abs=1e-10)
    # L makes atan(3.5/5) with the plane S (x = 0)'s normal... so 90 - that with S.
    assert by["A4"] == pytest.approx(90.0 - math.degrees(math.atan2(3.5, 5.0)), abs=1e-10)


def test_intersections_and_projections():
    res = run(_PLANE + "L = GEOMETRIC/2D_LINE; TOP\n MEASURE/; 0,0,0,0,0,-1\n"
              " MEASURE/; 2,2,0,0,0,-1\n DONE/;\nM = GEOMETRIC/2D_LINE; TOP\n"
              " MEASURE/; 0,4,0,0,0,-1\n MEASURE/; 4,0,0,0,0,-1\n DONE/;\n"
              "Q = GEOMETRIC/POINT; YES\n MEASURE/; 3,0,5,0,0,-1\n DONE/;\n"
              "PRINT_OPTION/AXES; XYZ\nX1 = INTERSECT/POINT; L,M\nX2 = PROJECTION/POINT; Q,TOP\n"
              "X3 = PROJECTION/POINT; Q,L")
    by = {p.name: p.values for p in res.printed}
    assert by["X1"] == pytest.approx({"X": 2.0, "Y": 2.0, "Z": 0.0}, abs=1e-12)
    assert by["X2"] == pytest.approx({"X": 3.0, "Y": 0.0, "Z": 0.0}, abs=1e-12)
    assert by["X3"] == pytest.approx({"X": 1.5, "Y": 1.5, "Z": 0.0}, abs=1e-12)


def test_parallel_lines_do_not_intersect():
    err = runtime_error(_PLANE + "L = GEOMETRIC/2D_LINE; TOP\n MEASURE/; 0,0,0,0,0,-1\n"
                        " MEASURE/; 2,0,0,0,0,-1\n DONE/;\nM = GEOMETRIC/2D_LINE; TOP\n"
                        " MEASURE/; 0,1,0,0,0,-1\n MEASURE/; 2,1,0,0,0,-1\n DONE/;\n"
                        "X = INTERSECT/POINT; L,M")
    assert (err.code, err.line) == ("E0408", 14)
    assert err.message == "INTERSECT/POINT: lines a and b are parallel and do not intersect"


# --- form (gmpc extension) -----------------------------------------------------------------

def test_straightness_flatness_roundness_by_minimum_zone_and_least_squares():
    # Known answers: zig-zag heights 0, 0.1, 0, 0.1 have a minimum zone of 0.1; a
    # square's corners at z = 0 with its centre at 0.01 have a flatness of 0.01; radii
    # alternating 1 and 1.01 at 45-degree steps have a roundness of 0.01.
    line = "".join(f" MEASURE/; {x},{y},0,0,-1,0\n" for x, y in
                   [(0, 0), (1, 0.1), (2, 0), (3, 0.1)])
    flat = "".join(f" MEASURE/; {x},{y},{z},0,0,-1\n" for x, y, z in
                   [(0, 0, 0), (2, 0, 0), (2, 2, 0), (0, 2, 0), (1, 1, 0.01)])
    circ = "".join(
        f" MEASURE/; {r * math.cos(math.radians(a))!r},{r * math.sin(math.radians(a))!r},0,"
        f"{math.cos(math.radians(a))!r},{math.sin(math.radians(a))!r},0\n"
        for a, r in zip(range(0, 360, 45), [1.0, 1.01] * 4, strict=True))
    res = run(_PLANE + f"E = GEOMETRIC/2D_LINE; TOP\n{line} DONE/;\n"
              f"F = GEOMETRIC/PLANE;\n{flat} DONE/;\nC = GEOMETRIC/CIRCLE; TOP\n{circ} DONE/;\n"
              "PRINT_OPTION/AXES; D\nS1 = FORM/STRAIGHTNESS; E\nS2 = FORM/STRAIGHTNESS; E,LSQ\n"
              "F1 = FORM/FLATNESS; F\nF2 = FORM/FLATNESS; F,LSQ\nR1 = FORM/ROUNDNESS; C\n"
              "R2 = FORM/ROUNDNESS; C,LSQ")
    v = {p.name: p.values["D"] for p in res.printed}
    assert v["S1"] == pytest.approx(0.1, abs=1e-12)
    assert v["F1"] == pytest.approx(0.01, abs=1e-12)
    assert v["R1"] == pytest.approx(0.01, abs=1e-12)
    pts = np.array([(0, 0), (1, 0.1), (2, 0), (3, 0.1)])
    assert v["S2"] == pytest.approx(gmpc.fit_line(pts).form_error, abs=1e-12)
    # Minimum zone never exceeds least squares (equal here for the symmetric sets).
    for mz, ls in (("S1", "S2"), ("F1", "F2"), ("R1", "R2")):
        assert v[mz] <= v[ls] + 1e-15
    assert res.elements["S1"]["criterion"] == "minimum_zone"


# --- printing and the table ----------------------------------------------------------------

def test_a_slot_assignment_prints_its_value_under_the_selected_value_axis():
    res = run("PRINT_OPTION/AXES; R\nCOUNT.SC1 = CALCULATION/COPY; 4\n"
              "PRINT_OPTION/AXES; D\nTOTAL.X = CALCULATION/COPY; 1\nTOTAL.SC1 = "
              "CALCULATION/COPY; 7\nPRINT_OPTION/AXES; XYR\nP.X = CALCULATION/COPY; 2\n"
              "P.SC1 = CALCULATION/COPY; 3\nPRINT_OPTION/AXES; RD\nQ.SC2 = CALCULATION/COPY; 5")
    got = [(p.name, p.values) for p in res.printed]
    assert got == [("COUNT", {"R": 4.0}), ("TOTAL", {"D": 7.0}),
                   ("P", {"X": 2.0, "Y": 0.0}), ("P", {"X": 2.0, "Y": 0.0, "R": 3.0}),
                   ("Q", {"D": 5.0})]


def test_report_layouts():
    res = run("PRINT_OPTION/AXES; XY\nP.X = CALCULATION/COPY; 1.25\nPRINT_OPTION/FORMAT; USER\n"
              "P.Y = CALCULATION/COPY; -0.0000001\nTEXT/PRINTER; {\nDONE\n}")
    assert res.report == (
        "P           POINT       X      1.250000  Y      0.000000",
        "P                 1.250000      0.000000",
        "DONE",
    )


def test_nothing_prints_while_axes_are_empty():
    res = run("A.SC1 = CALCULATION/COPY; 1\nPRINT_OPTION/AXES; A\nP.X = CALCULATION/COPY; 1")
    assert res.printed == () and res.report == ()


def test_table_rows_are_main_loop_iterations():
    res = run("PRINT_OPTION/AXES; D\nLOOP/TIMES; 2,1,1\nJUNK.SC2 = CALCULATION/COPY; 1\n"
              "ENDOF/LOOP;\nV.SC2 = CALCULATION/COPY; 0\nP.X = CALCULATION/COPY; 9\n"
              "PRINT_OPTION/AXES; XD\nP.SC2 = CALCULATION/COPY; 8\nPRINT_OPTION/AXES; D\n"
              "LOOP/TIMES; 3,1,1\nV.SC2 = CALCULATION/COPY; LOOP.SC1\n"
              "LOOP/TIMES; 2,1,1\nW.SC2 = CALCULATION/COPY; LOOP.SC1\nENDOF/LOOP;\n"
              "ENDOF/LOOP;\nZ.SC2 = CALCULATION/COPY; 5")
    t = res.table()
    assert t.columns == ("V", "P.X", "P.D", "W", "W(2)", "Z")
    assert t.rows == ({"V": 0.0, "P.X": 9.0, "P.D": 8.0}, {"V": 1.0, "W": 1.0, "W(2)": 2.0},
                      {"V": 2.0, "W": 1.0, "W(2)": 2.0}, {"V": 3.0, "W": 1.0, "W(2)": 2.0},
                      {"Z": 5.0})
    assert t.excluded == 2 and "2 values printed inside loops" in t.note
    assert t.to_csv().splitlines()[:2] == ["V,P.X,P.D,W,W(2),Z", "0.0,9.0,8.0,,,"]
    assert res.main_loop_line == 10


# --- prompts, messages, trace ------------------------------------------------------------

def test_prompts_use_scripted_answers_then_ask_then_fail():
    text = "WID.SC2 = TEXT/PROMPT; { WIDTH? }\nPRINT_OPTION/AXES; D\nW.SC2 = " \
           "CALCULATION/COPY; WID.SC2"
    assert run(text, answers={"wid.sc2": 3.5}).values("W") == [3.5]
    asked = []
    res = run(text, ask=lambda name, q: asked.append((name, q)) or 2.0)
    assert asked == [("WID.SC2", "WIDTH?")] and res.values("W") == [2.0]
    err = runtime_error(text)
    assert (err.code, err.line) == ("E0404", 1)
    assert err.message == ("TEXT/PROMPT: the prompt for WID.SC2 has no answer; give one "
                           "(gmpc run --answer WID.SC2=VALUE, or [answers] in the part file)")
    assert err.partial.complete is False and err.partial.error["line"] == 1


def test_unused_answers_are_noted():
    res = run("X.SC1 = CALCULATION/COPY; 1", answers={"WID.SC3": 1.0})
    assert res.notes == ("answers never asked for: WID.SC3.",)


def test_operator_messages_and_report_are_separate_streams():
    printed, told = [], []
    res = run("TEXT/DISPLAY; { MOVE THE PROBE }\nTEXT/PRINTER; { RESULT }\n"
              "V.SC2 = CALCULATION/COPY; 1.5\nTEXT/REPORT; V.SC2,,{ IS THE VALUE }\nPAUSE/;",
              on_print=printed.append, on_message=told.append)
    assert printed == ["RESULT"] and list(res.report) == printed
    assert told == ["MOVE THE PROBE", "1.500000\nIS THE VALUE",
                    "PAUSE (the program continues)"]


def test_trace_records_statements_moves_hits_prompts_and_assignments():
    events = []
    run("W.SC2 = TEXT/PROMPT; { W? }\nMOVE/TO; 1,2,3\nP = GEOMETRIC/POINT; YES\n"
        " MEASURE/; 1,2,0,0,0,-1\n DONE/;", answers={"W.SC2": 2}, trace=events.append)
    kinds = [e["event"] for e in events]
    assert kinds == ["stmt", "prompt", "assign", "stmt", "move", "stmt", "stmt", "hit",
                     "stmt", "define"]
    assert events[1] == {"event": "prompt", "name": "W.SC2", "answer": 2.0,
                         "source": "scripted", "text": "W?", "line": 1}
    assert events[4]["to"] == [1.0, 2.0, 3.0] and events[7]["point"] == [1.0, 2.0, 0.0]


# --- run-time errors -----------------------------------------------------------------------

@pytest.mark.parametrize("stmt, code, message", [
    ("X.SC1 = CALCULATION/DIVIDE; 1,0", "E0401", "division by zero (1 / 0)"),
    ("X.SC1 = CALCULATION/POWEROF; 0,-1", "E0401", "division by zero (0 to the power -1)"),
    ("X.SC1 = CALCULATION/POWEROF; -8,0.5", "E0402", "-8 to the power 0.5 is not a real "
                                                     "number"),
    ("X.SC1 = CALCULATION/POWEROF; 10,400", "E0402", "10 to the power 400 is too large"),
    ("X.SC1 = CALCULATION/MULTIPLY; 1E200,1E200", "E0402", "the result is not a finite "
                                                           "number (inf)"),
    ("X.SC1 = FUNCTION/SQRT; -1", "E0402", "the square root of -1 is not a real number"),
])
def test_arithmetic_errors_name_the_line(stmt, code, message):
    err = runtime_error("A.SC1 = CALCULATION/COPY; 1\n" + stmt)
    assert (err.code, err.line, err.column) == (code, 2, 1)
    assert err.message == f"{stmt.split(';')[0].split('= ')[1]}: {message}"
    assert err.source_line == stmt


def test_surface_not_found_names_the_line():
    m = BoreMachine(centre=(0.0, 0.0), radius=1.5)
    err = runtime_error("TOP = GEOMETRIC/PLANE;\n MANUAL/; 3\n DONE/;\n"
                        "C = AUTO/CIR; TOP,IC,4,0,0,-0.2,1,0,360\nDONE/;", m)
    assert (err.code, err.line) == ("E0403", 4)
    assert err.message.startswith("AUTO/CIR: no surface within 0.5")


def test_parse_leaves_the_garbage_collector_as_it_found_it():
    import gc

    assert gc.isenabled()
    parse("X.SC1 = CALCULATION/COPY; 1")
    assert gc.isenabled()
    gc.disable()
    try:
        with pytest.raises(Exception):  # noqa: B017 - any error; the state is the point
            parse("X.SC1 = CALCULATION/COPY;")
        assert not gc.isenabled()
    finally:
        gc.enable()
