"""The AVAIL front end: the lexical traps the thesis's programs contain, one test each."""

from __future__ import annotations

from gmpc.interpreter._avail import parse_avail
from gmpc.interpreter._source import SourceFile
from gmpc.interpreter._syntax import LOOP_INDEX, Neg, Num, Ref, Text


def statements(text: str):
    stmts, diags = parse_avail(SourceFile(text, "t.avail"))
    assert diags == [], [d.render() for d in diags]
    return stmts


def one(text: str):
    (st,) = statements(text)
    return st


def test_minor_words_may_start_with_a_digit():
    st = one("FORX = GEOMETRIC/2D_LINE; TOP")
    assert (st.major, st.minor) == ("GEOMETRIC", "2D_LINE")
    st = one("D = DISTANCE/2D; A,B,TOP")
    assert (st.major, st.minor) == ("DISTANCE", "2D")


def test_an_exponent_is_a_number_not_a_digit_word():
    st = one("X.SC1 = CALCULATION/COPY; 1E5")
    assert st.args == (Num(1e5, st.args[0].span),)
    st = one("X.SC1 = CALCULATION/COPY; 2.5e-3")
    assert st.args[0].value == 0.0025


def test_signed_numbers_are_unary_minus():
    st = one("MEASURE/; LINT1.SC2,WID.SC2,-PROBE.SC1,-YAXIS.I,-YAXIS.J,-YAXIS.K")
    z = st.args[2]
    assert isinstance(z, Neg) and z.operand.base == "PROBE" and z.operand.field == "SC1"
    assert [a.operand.field for a in st.args[3:]] == ["I", "J", "K"]
    st = one("ZZ.SC2 = CALCULATION/MULTIPLY; PROBE.SC2,-2")
    assert isinstance(st.args[1], Neg) and st.args[1].operand.value == 2.0
    # "A-1" is the name A, then a minus: a missing comma, not A and the number -1.
    _, diags = parse_avail(SourceFile("X.SC1 = CALCULATION/ADD; A.SC1-1"))
    assert [d.message for d in diags] == ["expected ',' between arguments, found '-'"]


def test_major_words_and_names_share_one_token():
    # A variable may be called like a major word; a minor word like NUMBER is not a
    # number token.
    st = one("TEXT.SC2 = CALCULATION/COPY; 1")
    assert st.target.base == "TEXT" and st.major == "CALCULATION"
    st = one("VERSION/NUMBER; 2.900000")
    assert (st.major, st.minor, st.args[0].value) == ("VERSION", "NUMBER", 2.9)
    st = one("LOOP/TIMES; LOOP.SC2,1,1")
    assert st.major == "LOOP" and st.args[0] == Ref("LOOP", None, "SC2", st.args[0].span)


def test_dots_separate_names_from_slots():
    st = one("WINT1.SC2 = CALCULATION/DIVIDE; WID.SC2,3")
    assert st.target.base == "WINT1" and st.target.field == "SC2"
    assert st.args[0].base == "WID" and st.args[0].field == "SC2"
    st = one("P[].X = CALCULATION/COPY; DP.X")
    assert st.target.index == LOOP_INDEX and st.target.field == "X"
    st = one("X.SC1 = CALCULATION/COPY; .5")
    assert st.args[0].value == 0.5


def test_case_is_not_significant_outside_braces():
    st = one("top = geometric/plane;")
    assert (st.target.base, st.major, st.minor) == ("TOP", "GEOMETRIC", "PLANE")
    st = one("REMARK/; {angle Calculations}")
    assert st.args[0].value == "angle Calculations"


def test_empty_argument_positions():
    assert one("LOOP/TIMES; 60,,").args[1:] == (None, None)
    assert one("PRINT_OPTION/AXES;").args == ()
    st = one("TEXT/REPORT; RLIM.SC2,,,,,,{ HI }")
    assert len(st.args) == 7 and st.args[1:6] == (None,) * 5
    assert isinstance(st.args[6], Text) and st.args[6].value == "HI"


def test_text_spans_lines_and_positions_continue_after_it():
    text = "TEXT/DISPLAY; {\nLINE ONE\n\nLINE THREE\n}\nX.SC1 = CALCULATION/COPY; 1"
    a, b = statements(text)
    assert a.args[0].value == "LINE ONE\n\nLINE THREE"
    assert a.last_line == 5
    assert b.line == 6 and b.args[0].span.column == 27


def test_comments_are_whole_lines_starting_with_bang():
    text = "! a comment\n   ! an indented comment\nX.SC1 = CALCULATION/COPY; 1\n"
    (st,) = statements(text)
    assert st.line == 3
    _, diags = parse_avail(SourceFile("X.SC1 = CALCULATION/COPY; 1 ! trailing"))
    assert diags[0].message == "unexpected character '!'; a comment must start its own line"
    assert (diags[0].line, diags[0].column) == (1, 29)


def test_a_bang_inside_braces_is_text():
    st = one("TEXT/DISPLAY; {\n! NOT A COMMENT\n}")
    assert st.args[0].value == "! NOT A COMMENT"


def test_every_bad_statement_is_reported_and_the_rest_still_parse():
    text = "A.SC1 = CALCULATION/COPY; 1\nB.SC1 = ;\nC.SC1 = CALCULATION/COPY; 3\nD/\n"
    stmts, diags = parse_avail(SourceFile(text))
    assert [s.target.base for s in stmts] == ["A", "C"]
    assert [(d.line, d.column) for d in diags] == [(2, 9), (4, 3)]


def test_command_span_covers_major_and_minor():
    st = one("  FORX = GEOMETRIC/2D_LINE; TOP")
    assert (st.command_span.column, st.command_span.end_column) == (10, 27)
