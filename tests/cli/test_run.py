"""``gmpc run`` and ``gmpc check`` through click's CliRunner."""

from __future__ import annotations

import csv
import json

import pytest
from click.testing import CliRunner

from gmpc.cli import cli

PROGRAM = """\
TEXT/DISPLAY; { PLEASE WAIT }
N.SC2 = TEXT/PROMPT; { HOW MANY? }
TOP = GEOMETRIC/PLANE;
 MEASURE/; 0,0,0,0,0,-1
 MEASURE/; 4,0,0,0,0,-1
 MEASURE/; 0,4,0,0,0,-1
 DONE/;
TEXT/PRINTER; { RESULTS }
PRINT_OPTION/AXES; D
LOOP/TIMES; N.SC2,1,1
P = GEOMETRIC/POINT; YES
 MEASURE/; LOOP.SC1,0,0,0,0,-1
 DONE/;
D = DISTANCE/2D; ORIGIN,P,TOP
ENDOF/LOOP;
"""


@pytest.fixture
def prog(tmp_path):
    path = tmp_path / "p.avail"
    path.write_text(PROGRAM)
    return path


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def test_run_prints_the_report_and_tells_the_operator(prog):
    res = invoke("run", prog, "--dry-run", "--answer", "n.sc2=3")
    assert res.exit_code == 0, res.output
    lines = res.stdout.splitlines()
    assert lines[0] == f"=== gmpc run {prog} on the dry-run machine (nominal hits) ==="
    assert lines[1] == "RESULTS"
    assert [ln.split()[-1] for ln in lines[2:5]] == ["1.000000", "2.000000", "3.000000"]
    # 13 steps up to the loop (10 statements, 3 hits), then 6 per iteration (5 + 1 hit)
    assert lines[-1] == "=== END OF PROGRAM: complete, 31 steps ==="
    assert "PLEASE WAIT" in res.stderr and "> N.SC2 = 3" in res.stderr


def test_run_writes_json_table_trace_and_report(prog, tmp_path):
    j, t, tr, rp = (tmp_path / n for n in ("r.json", "t.csv", "t.jsonl", "r.txt"))
    res = invoke("run", prog, "--dry-run", "--answer", "N.SC2=2", "--json", j, "--table", t,
                 "--trace", tr, "--report", rp)
    assert res.exit_code == 0, res.output
    assert res.stdout == ""
    data = json.loads(j.read_text())
    assert data["complete"] is True
    assert [p["values"] for p in data["printed"]] == [{"D": 1.0}, {"D": 2.0}]
    assert data["printed"][0] == {"line": 14, "name": "D", "kind": "DISTANCE",
                                  "values": {"D": 1.0}, "row": 1}
    assert data["elements"]["P"]["type"] == "POINT"
    rows = list(csv.reader(t.read_text().splitlines()))
    assert rows == [["D"], ["1.0"], ["2.0"]]
    events = [json.loads(ln) for ln in tr.read_text().splitlines()]
    assert {e["event"] for e in events} >= {"stmt", "prompt", "hit", "assign", "define"}
    assert rp.read_text().splitlines()[-1].startswith("=== END OF PROGRAM: complete")


def test_a_prompt_without_an_answer_fails_naming_it(prog, tmp_path):
    j = tmp_path / "r.json"
    t = tmp_path / "t.csv"
    res = invoke("run", prog, "--dry-run", "--json", j, "--table", t)
    assert res.exit_code == 1
    assert "=== RUN ABORTED at line 2: TEXT/PROMPT: the prompt for N.SC2 has no answer" in \
        res.stdout
    assert res.stdout.splitlines()[-1] == "=== THIS REPORT IS INCOMPLETE ==="
    assert f"{prog}:2:1: error[E0404]: TEXT/PROMPT: the prompt for N.SC2" in res.stderr
    assert "2 | N.SC2 = TEXT/PROMPT; { HOW MANY? }" in res.stderr
    assert "Traceback" not in res.output
    data = json.loads(j.read_text())
    assert data["complete"] is False and data["error"]["code"] == "E0404"
    assert not t.exists() and "was not written because the run did not complete" in res.stderr


def test_syntax_errors_stop_the_run_with_carets(tmp_path):
    bad = tmp_path / "bad.avail"
    bad.write_text("TOP = GEOMETRIK/PLANE;\n MANUAL/; 3\n DONE/;\n"
                   "X.SC1 = CALCULATION/COPY; Q.SC1\n")
    res = invoke("run", bad, "--dry-run")
    assert res.exit_code == 1
    assert res.stderr.count("error[") == 2
    assert "did you mean GEOMETRIC/PLANE?" in res.stderr and "^^^" in res.stderr


def test_check_reports_every_error_and_exits_nonzero(tmp_path, prog):
    bad = tmp_path / "bad.avail"
    bad.write_text("A.SC1 = CALCULATION/COPY; TOPP.SC1\nB.SC1 = CALCULATION/COPY;\n"
                   "GOTO/LABEL; NOWHERE\n")
    res = invoke("check", prog, bad)
    assert res.exit_code == 1
    assert f"{prog}: ok" in res.output
    assert f"{bad}: 3 errors, 0 warnings" in res.output
    res = invoke("check", bad, "--json")
    data = json.loads(res.stdout)
    assert [d["code"] for d in data[str(bad)]] == ["E0201", "E0102", "E0202"]


def test_bad_answers_and_missing_files_are_one_line_errors(prog, tmp_path):
    res = invoke("run", prog, "--dry-run", "--answer", "N.SC2")
    assert res.exit_code == 1 and "expected NAME=VALUE" in res.output
    res = invoke("run", prog, "--dry-run", "--answer", "N.SC2=many")
    assert res.exit_code == 1 and "must be a number, got 'many'" in res.output
    res = invoke("run", tmp_path / "none.avail", "--dry-run")
    assert res.exit_code == 1 and "none.avail: no such program file." in res.output
    res = invoke("run", prog)
    assert res.exit_code == 1
    assert "p.toml: no such part file; the program has no sidecar p.toml beside it" in \
        res.output


def test_a_bad_output_folder_is_reported_before_running(prog, tmp_path):
    res = invoke("run", prog, "--dry-run", "--answer", "N.SC2=1", "--report",
                 tmp_path / "nowhere" / "r.txt")
    assert res.exit_code == 1 and "--report" in res.output
    assert "does not exist" in res.output and "RESULTS" not in res.output


def test_max_steps(prog):
    res = invoke("run", prog, "--dry-run", "--answer", "N.SC2=1000", "--max-steps", "50")
    assert res.exit_code == 1 and "error[E0405]" in res.stderr


def test_a_missing_program_is_named_before_its_sidecar(tmp_path, monkeypatch):
    # not "nosuch.toml: no such part file": the file the user typed is the one missing
    monkeypatch.chdir(tmp_path)
    for extra in ((), ("--dry-run",)):
        r = CliRunner().invoke(cli, ["run", "nosuch.avail", *extra])
        assert r.exit_code == 1
        assert r.output == "Error: nosuch.avail: no such program file.\n"
