"""The DMIS front end: statements, expressions and the lexical rules of docs/dmis.md."""

from __future__ import annotations

import pytest

from gmpc.interpreter._dmis import LABEL_MAJOR, parse_dmis
from gmpc.interpreter._source import SourceFile, Span
from gmpc.interpreter._syntax import Label, Num, Op, Ref, Text


def one(text: str):
    statements, diags = parse_dmis(SourceFile(text))
    assert diags == [] and len(statements) == 1, (statements, diags)
    return statements[0]


def test_a_feature_statement_splits_into_target_major_minor_and_arguments():
    st = one("f(cir1) = feat/circle,inner,cart,10,20,-5,0,0,1,+12.5")
    assert st.target == Label("F", "CIR1", Span(1, 1, 8))
    assert (st.major, st.minor) == ("FEAT", "CIRCLE")
    assert st.command_span == Span(1, 11, 22)
    assert [a.base for a in st.args[:2]] == ["INNER", "CART"]
    assert [a.value for a in st.args[2:]] == [10.0, 20.0, -5.0, 0.0, 0.0, 1.0, 12.5]


def test_words_that_start_with_digits_and_exponents():
    st = one("T(P)=TOL/POS,2D,1E-1,RFS")
    assert st.args[0] == Ref("2D", None, None, Span(1, 14, 16))
    assert st.args[1].value == 0.1


def test_comments_and_continuations():
    st = one("$$ a comment line\nGOTO/1,$  \n   2,$\n   3 $$ the end\n")
    assert [a.value for a in st.args] == [1.0, 2.0, 3.0]
    assert st.line == 2 and st.last_line == 4


def test_strings_keep_their_case_and_their_dollars():
    st = one("TEXT/OPER,'Take $$ 3 hits, $ please'")
    assert st.args == (Text("Take $$ 3 hits, $ please", Span(1, 11, 37)),)


def test_relations_and_logic_are_single_tokens():
    st = one("IF/(X.GT.3.AND..NOT.Y.LE.2)")
    (paren,) = st.args
    assert isinstance(paren, Op) and paren.op == "()"
    conj = paren.args[0]
    assert conj.op == "AND"
    assert conj.args[0].op == "GT" and conj.args[1].op == "NOT"


def test_precedence_and_powers():
    st = one("X=ASSIGN/-2**2+3*4/2")
    add = st.args[0]
    assert add.op == "+"
    assert add.args[0].op == "NEG" and add.args[0].args[0].op == "**"
    assert add.args[1].op == "/" and add.args[1].args[0].op == "*"


def test_a_minor_word_is_split_only_where_the_statement_has_one():
    assert one("GOTO/XP,YP,ZP").minor == ""
    assert one("GOTO/INCR,1,0,0,1").minor == "INCR"
    assert one("D(M)=DATSET/MCS").minor == "MCS"
    assert one("D(P)=DATSET/DAT(A),ZDIR").minor == ""
    assert one("ENDMES").major == "ENDMES"


def test_labels_may_be_numbers_and_jump_labels_stand_alone():
    st = one("SNSLCT/S(1)")
    assert st.args == (Label("S", "1", Span(1, 8, 12)),)
    st = one("(NEXT)")
    assert st.major == LABEL_MAJOR and st.target.base == "NEXT"


def test_functions_take_argument_lists():
    st = one("A=ASSIGN/ATAN2(SIN(B),COS(B))")
    call = st.args[0]
    assert call.op == "ATAN2" and [a.op for a in call.args] == ["SIN", "COS"]


@pytest.mark.parametrize("text", ["GOTO/1,2,3\r\nENDFIL\r\n", "GOTO/1,2,3\rENDFIL\r"])
def test_crlf_and_cr_line_endings(text):
    from gmpc.interpreter import check

    diags = check("DMISMN/'X',05.3\n" + text, dialect="dmis")
    assert diags == ()


def test_one_diagnostic_per_broken_statement_then_parsing_goes_on():
    statements, diags = parse_dmis(SourceFile("GOTO/1;\nGOTO/2,2,2\nGOTO/'open\n"))
    assert [d.code for d in diags] == ["E0001", "E0003"]
    assert [s.major for s in statements] == ["GOTO"]
    assert isinstance(statements[0].args[0], Num)
