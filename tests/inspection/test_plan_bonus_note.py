"""A position at MMC or LMC says, in the plan, that its limit applies to the value net
of the bonus (the printed limit is the drawing's tolerance, not the zone allowed)."""

from __future__ import annotations

from pathlib import Path

import pytest

from gmpc.inspection import plan_inspection, read_design

DESIGNS = Path(__file__).resolve().parents[2] / "datasets" / "designs"


@pytest.mark.parametrize("file, modifier", [("cast_bore_callouts.toml", "MMC"),
                                            ("cast_bore_position.toml", None)])
def test_bonus_note_only_with_a_material_modifier(file, modifier):
    plan = plan_inspection(read_design(DESIGNS / file), runs=4)
    bore = next(f for f in plan.features
                if any(c.name.endswith(".position") for c in f.characteristics))
    notes = [n for n in bore.notes if n.startswith("position at")]
    if modifier is None:
        assert notes == []
    else:
        assert notes == [f"position at {modifier}: the value judged is the position zone "
                         "less the bonus the feature's size earns, so its limit is the "
                         "drawing's tolerance."]
