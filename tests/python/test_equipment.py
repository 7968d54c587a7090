"""The equipment register from Python (dtgcal.add_gyro, add_stand, add_instrument, equipment and
Archive.equipment), through the library calls `dtgcal equipment` makes: what Python stores the CLI
lists and the other way round, versions counted here, due dates worked out by hand, the values
typed (datetime.date, int, bool, None), errors naming the keyword, and certify's warning for an
instrument past due."""
import datetime
import json
import warnings

import pytest

from conftest import dtgcal, run_cli


def cli_register(db, today):
    return json.loads(run_cli("equipment", "list", db, "--json", "--today", today).stdout)


def test_what_python_stores_the_cli_lists_and_back(tmp_path):
    db = tmp_path / "a.db"
    assert dtgcal.add_gyro(db, serial="G-1", model="GVK-6", owner="Example Navigation",
                           interval_months=12) == 1
    assert dtgcal.add_stand(db, serial="ST-1", description="two-axis stand, room 2") == 1
    # The instrument twice (recalibrated): its second version; a due date as datetime.date.
    assert dtgcal.add_instrument(db, serial="SH-9", description="shunt 10 ohm",
                                 certificate="CAL-2025-117", issuer="Example Metrology",
                                 due="2026-03-31") == 1
    assert dtgcal.add_instrument(db, serial="SH-9", description="shunt 10 ohm",
                                 certificate="CAL-2026-031", issuer="Example Metrology",
                                 due=datetime.date(2027, 3, 31)) == 2
    run_cli("equipment", "add-instrument", db, "--id", "DVM-7", "--description", "voltmeter",
            "--certificate", "C-7", "--issuer", "I", "--due", "2026-01-15")

    reg = dtgcal.equipment(db, today=datetime.date(2026, 4, 1))
    assert reg["today"] == datetime.date(2026, 4, 1)
    assert reg == dtgcal.Archive(db).equipment(today="2026-04-01")
    (gyro,) = reg["gyros"]
    assert gyro["serial"] == "G-1" and gyro["model"] == "GVK-6"
    assert gyro["owner"] == "Example Navigation" and gyro["interval_months"] == 12
    assert type(gyro["version"]) is int and gyro["version"] == 1
    # No certificate yet: no due date, not past due.
    assert gyro["last_certificate"] is None and gyro["due"] is None and gyro["past_due"] is False
    (stand,) = reg["stands"]
    assert (stand["serial"], stand["registered"], stand["version"]) == ("ST-1", True, 1)
    assert stand["description"] == "two-axis stand, room 2" and stand["passports"] == []
    by_id = {i["serial"]: i for i in reg["instruments"]}
    assert sorted(by_id) == ["DVM-7", "SH-9"]
    assert by_id["SH-9"]["version"] == 2 and by_id["SH-9"]["certificate"] == "CAL-2026-031"
    assert by_id["SH-9"]["due"] == datetime.date(2027, 3, 31)
    assert by_id["SH-9"]["past_due"] is False
    assert by_id["DVM-7"]["due"] == datetime.date(2026, 1, 15)  # before 2026-04-01
    assert by_id["DVM-7"]["past_due"] is True
    assert isinstance(by_id["DVM-7"]["changed_utc"], str) and by_id["DVM-7"]["changed_by"]

    # The CLI's JSON of the same register: the same items, field for field (its `id` is the
    # request's serial; its dates are text).
    cli = cli_register(db, "2026-04-01")
    assert [g["serial"] for g in cli["gyros"]] == ["G-1"]
    assert cli["gyros"][0]["interval_months"] == gyro["interval_months"]
    assert [s["serial"] for s in cli["stands"]] == ["ST-1"]
    for i in cli["instruments"]:
        mine = by_id[i["id"]]
        assert (i["version"], i["certificate"], i["issuer"], i["past_due"]) == (
            mine["version"], mine["certificate"], mine["issuer"], mine["past_due"])
        assert i["due"] == mine["due"].isoformat()
        assert i["changed_utc"] == mine["changed_utc"]
    # The day after the due date is past due; the due date itself is not.
    assert dtgcal.equipment(db, today="2026-01-15")["instruments"][0]["past_due"] is False
    assert dtgcal.equipment(db, today="2026-01-16")["instruments"][0]["past_due"] is True


def test_errors_name_the_keyword(tmp_path):
    db = tmp_path / "a.db"
    cases = [
        (dtgcal.add_gyro, dict(serial="G", model="M", owner="O", interval_months=0),
         "interval_months"),
        (dtgcal.add_stand, dict(serial="S"), "description"),
        (dtgcal.add_stand, dict(serial="S", description="d", model="M"), "model"),
        (dtgcal.add_instrument, dict(serial="X", description="d", certificate="C", issuer="I",
                                     due="2026-02-30"), "due"),
    ]
    for add, kwargs, field in cases:
        with pytest.raises(dtgcal.Error) as e:
            add(db, **kwargs)
        assert (e.value.kind, e.value.id, e.value.field) == (2, "request." + field, field), kwargs
        assert "--" not in str(e.value)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.add_instrument(db, serial="X", description="d", certificate="C", issuer="I",
                              due=20260331)
    assert (e.value.id, e.value.field) == ("request.type", "due")
    with pytest.raises(dtgcal.Error) as e:  # a time of day is not a date
        dtgcal.add_instrument(db, serial="X", description="d", certificate="C", issuer="I",
                              due=datetime.datetime(2026, 3, 31, 12, 0))
    assert e.value.id == "request.type"
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.equipment(db, today="tomorrow")
    assert (e.value.id, e.value.field) == ("request.today", "today")
    with pytest.raises(TypeError):
        dtgcal.add_gyro(db, serial="G", modell="M")
    # Refused before the archive was touched: not even created.
    assert not db.exists()


def test_certify_warns_of_an_instrument_past_due(tmp_path, monkeypatch):
    db = tmp_path / "a.db"
    dtgcal.add_instrument(db, serial="SH-9", description="shunt 10 ohm", certificate="CAL-1",
                          issuer="Example Metrology", due="2026-03-31")
    monkeypatch.setenv("DTGCAL_TODAY", "2026-04-01")
    with pytest.warns(UserWarning, match="instrument SH-9 .* was due for calibration on 2026-03-31"):
        out = dtgcal.certify(backend="sim", sim_model="first-order", archive=db, session="w",
                             seed=5)
    assert out["outcome"] == "complete"
    monkeypatch.setenv("DTGCAL_TODAY", "2026-03-31")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # in date: no warning
        dtgcal.certify(backend="sim", sim_model="first-order", archive=db, session="ok", seed=5)
