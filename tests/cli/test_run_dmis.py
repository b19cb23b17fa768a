"""``gmpc run`` on DMIS programs: the output file, the devices, the JSON and the verdict."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from gmpc.cli import cli

ROOT = Path(__file__).resolve().parents[2]
BLOCK = ROOT / "programs" / "prismatic_block.dmi"
SMALL = """DMISMN/'SMALL',05.3
UNITS/MM,ANGDEC
F(P)=FEAT/POINT,CART,1,2,3,0,0,1
T(D)=TOL/DISTB,NOMINL,0,-1,1
MEAS/POINT,F(P),1
  PTMEAS/CART,1,2,3,0,0,1
ENDMES
{device}
TEXT/OUTFIL,'DONE'
OUTPUT/FA(P)
ENDFIL
"""


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


@pytest.fixture
def small(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)

    def write(device: str = "") -> Path:
        path = tmp_path / "small.dmi"
        path.write_text(SMALL.format(device=device))
        return path
    return write


def test_block_run_writes_its_device_file_and_exits_nonconforming(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = invoke("run", BLOCK, "--json", "r.json")
    assert res.exit_code == 4, res.output
    assert "note: out of tolerance (OUTOL): TA(POS2)." in res.stderr
    lines = (tmp_path / "prismatic_block.dmo").read_text().splitlines()
    assert lines[0] == "DMISMN/'PRISMATIC BLOCK',05.3" and lines[-1] == "ENDFIL"
    assert "TA(DIA2) = TOL/DIAM,-0.006000,INTOL" in lines
    data = json.loads((tmp_path / "r.json").read_text())
    pos2 = [o for o in data["outputs"] if o["label"] == "TA(POS2)"]
    assert pos2 == [{"label": "TA(POS2)", "kind": "TOL/POS",
                     "values": {"actual": pytest.approx(0.0447213595499958, abs=1e-9),
                                "tolerance": 0.04, "allowed": 0.04, "bonus": 0.0,
                                "status": "OUTOL", "datums": "A,B,C",
                                "characteristic": "position", "dim": "2D",
                                "material": "RFS"}, "line": pos2[0]["line"]}]
    bore = next(o for o in data["outputs"] if o["label"] == "FA(BORE2)")
    assert bore["kind"] == "FEAT/CYLNDR"
    assert bore["values"]["diam"] == pytest.approx(19.994, abs=1e-9)
    nominal = data["elements"]["F(BORE2)"]["values"]
    assert nominal["diam"] == 20 and nominal["x"] == 90


def test_dmis_output_replaces_the_devices(small, tmp_path):
    prog = small("DID(D)=DEVICE/STOR,'C:\\\\OUT\\\\small.dmo'\nOPEN/DID(D),FDATA,DMIS,OUTPUT")
    res = invoke("run", prog, "--dry-run", "--dmis-output", "out.dmo")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "out.dmo").read_text() == (
        "DMISMN/'SMALL',05.3\nUNITS/MM,ANGDEC\nTEXT/OUTFIL,'DONE'\n"
        "FA(P) = FEAT/POINT,CART,1.000000,2.000000,3.000000,0.000000,0.000000,1.000000\n"
        "ENDFIL\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.dmo", "small.dmi"]


def test_a_device_outside_the_run_s_folder_stops_the_run(small, tmp_path):
    prog = small("DID(D)=DEVICE/STOR,'../escape.dmo'")
    res = invoke("run", prog, "--dry-run")
    assert res.exit_code == 1
    assert "error[E0414]: DEVICE/STOR: DEVICE/STOR '../escape.dmo' is outside the run's " \
           "folder" in res.stderr
    assert "8 | DID(D)=DEVICE/STOR,'../escape.dmo'" in res.stderr
    assert not (tmp_path.parent / "escape.dmo").exists()


def test_allow_path_lets_a_device_write_elsewhere(small, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    prog = small(f"DID(D)=DEVICE/STOR,'{out}/small.dmo'\nOPEN/DID(D),FDATA,DMIS,OUTPUT")
    sub = tmp_path / "run"
    sub.mkdir()
    import os

    os.chdir(sub)
    res = invoke("run", prog, "--dry-run")
    assert res.exit_code == 1 and "E0414" in res.stderr
    res = invoke("run", prog, "--dry-run", "--allow-path", out)
    assert res.exit_code == 0, res.output
    assert (out / "small.dmo").read_text().splitlines()[2:4] == [
        "TEXT/OUTFIL,'DONE'", "FA(P) = FEAT/POINT,CART,1.000000,2.000000,3.000000,0.000000,"
                              "0.000000,1.000000"]


def test_a_device_may_not_name_an_input(small, tmp_path):
    prog = small("DID(D)=DEVICE/STOR,'small.dmi'\nOPEN/DID(D),FDATA,DMIS,OUTPUT")
    before = prog.read_text()
    res = invoke("run", prog, "--dry-run")
    assert res.exit_code == 1 and "is one of the run's inputs" in res.stderr
    assert prog.read_text() == before


def test_an_aborted_run_marks_its_dmis_output(small, tmp_path):
    prog = small("T(X)=TOL/FLAT,0.1\nOUTPUT/FA(P),TA(X)")
    res = invoke("run", prog, "--dry-run", "--dmis-output", "out.dmo")
    assert res.exit_code == 1 and "error[E0409]" in res.stderr
    text = (tmp_path / "out.dmo").read_text().splitlines()
    assert text[-1] == "$$ RUN ABORTED at line 9: THIS OUTPUT IS INCOMPLETE"


def test_dmis_options_are_for_dmis_programs(tmp_path):
    avail = tmp_path / "p.avail"
    avail.write_text("A.SC1 = CALCULATION/COPY; 1\n")
    res = invoke("run", avail, "--dry-run", "--dmis-output", tmp_path / "o.dmo")
    assert res.exit_code == 1
    assert "--dmis-output applies to DMIS programs (.dmi, .dms, .dmis)" in res.output
    res = invoke("run", avail, "--dry-run", "--allow-path", tmp_path)
    assert res.exit_code == 1 and "--allow-path applies to DMIS programs" in res.output


def test_dmis_output_never_replaces_an_input(small, tmp_path):
    prog = small()
    res = invoke("run", prog, "--dry-run", "--dmis-output", prog)
    assert res.exit_code == 1 and "--dmis-output" in res.output
    assert prog.read_text() == SMALL.format(device="")


@pytest.mark.parametrize("suffix", [".dmi", ".dms", ".dmis", ".DMI"])
def test_the_dialect_follows_the_extension(small, tmp_path, suffix):
    path = tmp_path / f"x{suffix}"
    path.write_text(SMALL.format(device=""))
    res = invoke("run", path, "--dry-run")
    assert res.exit_code == 0, res.output
    assert "FA(P) = FEAT/POINT,CART,1.000000" in res.stdout


def test_part_takes_a_shipped_part_s_name(tmp_path, monkeypatch):
    # thesis-cast's plate top is at machine z = -11 in, its corner at (9, 12), turned -8 deg.
    monkeypatch.chdir(tmp_path)
    prog = tmp_path / "top.dmi"
    prog.write_text("DMISMN/'TOP',05.3\nUNITS/INCH,ANGDEC\nF(T)=FEAT/PLANE,CART,11,14,-11,0,0,1\n"
                    "MEAS/PLANE,F(T),3\n  PTMEAS/CART,9.57,12.43,-11,0,0,1\n"
                    "  PTMEAS/CART,14.52,11.73,-11,0,0,1\n  PTMEAS/CART,10.26,17.38,-11,0,0,1\n"
                    "ENDMES\nOUTPUT/FA(T)\nENDFIL\n")
    res = invoke("run", prog, "--part", "thesis-cast", "--json", "r.json")
    assert res.exit_code == 0, res.output
    assert "on " in res.stdout.splitlines()[0] and "thesis-cast" in res.stdout.splitlines()[0]
    top = json.loads((tmp_path / "r.json").read_text())["outputs"][0]["values"]
    assert abs(top["z"] + 11) < 1e-3  # probe noise 0.0001 in
    res = invoke("run", prog, "--part", "thesis-cst")
    assert res.exit_code == 1
    assert "--part ('thesis-cst') is neither a part file nor a shipped part" in res.output
