# SPDX-License-Identifier: MIT
"""import pelletdem (python/): a scenario run from a dict and from a file gives the summary and
the tables as NumPy arrays that agree with each other and with the files `pelletdem run`
writes; bad input raises ValueError naming the JSON pointer; a sweep runs from Python."""
import json
import os
import pathlib

import numpy as np
import pytest

import pelletdem

SOURCE = pathlib.Path(os.environ["PELLETDEM_SOURCE_DIR"])
WORK = pathlib.Path(os.environ.get("PELLETDEM_TEST_WORK", "/tmp/pelletdem_python"))
FIXTURE = SOURCE / "tests" / "fixtures" / "sweep" / "small_pellet_uniaxial.json"


@pytest.fixture(scope="module")
def compression():
    return pelletdem.run(FIXTURE, out=WORK / "from_file", overwrite=True, progress=False)


def test_run_from_a_file_gives_the_summary_and_the_tables(compression):
    s = compression.summary
    assert s["status"] == "failure" and s["stop_reason"] == "force drop"
    curve = compression.curve
    assert {"strain", "stress_Pa", "force_N", "time_s"} <= set(curve.dtype.names)
    # The summary's peak is the largest stress of the curve (its own KPI analysis).
    assert curve["stress_Pa"].max() == pytest.approx(s["peak_stress_Pa"], rel=1e-9)
    # One breaks row per broken bond, one fragments row per fragment.
    assert len(compression.breaks) == s["bonds"]["bonds_broken"]
    assert len(compression.fragments) == s["fragments"]["count"]
    assert compression.impact is None  # not an impact run


def test_a_dict_scenario_runs_like_its_file(compression):
    doc = json.loads(FIXTURE.read_text())
    again = pelletdem.run(doc, out=WORK / "from_dict", overwrite=True, progress=False,
                          base_dir=FIXTURE.parent)
    # The same scenario: the same state, bit for bit.
    assert again.summary["state_hash"] == compression.summary["state_hash"]
    assert np.array_equal(again.curve["stress_Pa"], compression.curve["stress_Pa"])


def test_read_run_reads_a_finished_directory(compression):
    back = pelletdem.read_run(compression.directory)
    assert back.summary == compression.summary
    with pytest.raises(FileNotFoundError):
        pelletdem.read_run(WORK / "no_such_run")


def test_bad_input_names_its_pointer():
    doc = json.loads(FIXTURE.read_text())
    doc["materials"][next(iter(doc["materials"]))]["youngs_modulus"] = "hard"
    with pytest.raises(ValueError, match=r"^/materials/.+/youngs_modulus: must be of type"):
        pelletdem.validate(doc, base_dir=FIXTURE.parent)
    with pytest.raises(ValueError, match=r"^/: the scenario is not valid JSON|is required"):
        pelletdem.validate({"name": "x"})


def test_a_sweep_runs_from_python():
    table = pelletdem.sweep(SOURCE / "tests" / "fixtures" / "sweep" / "small_pellet_sweep.json",
                            WORK / "sweep", jobs=2)
    assert len(table) >= 2
    assert set(table["status"]) <= {"failure", "no_failure"}
    assert table["run"].dtype.kind == "U"  # a hash stays text
    run0 = pelletdem.read_run(WORK / "sweep" / "runs" / table["run"][0])
    assert run0.summary["peak_stress_Pa"] == pytest.approx(table["peak_stress_Pa"][0], rel=1e-8)


def test_progress_reaches_python_and_a_callback_can_stop_the_run():
    seen = []
    pelletdem.run(FIXTURE, out=WORK / "progress", overwrite=True, progress=False,
                  on_progress=seen.append, progress_interval=0.0)
    assert len(seen) >= 2
    assert all(0.0 <= p["fraction"] <= 1.0 for p in seen)
    assert [p["step"] for p in seen] == sorted(p["step"] for p in seen)
    assert seen[-1]["protocol"]["peak_stress_so_far_Pa"] > 0

    class Enough(Exception):
        pass

    def stop_early(p):
        if p["fraction"] > 0.05:
            raise Enough()

    with pytest.raises(Enough):
        pelletdem.run(FIXTURE, out=WORK / "stopped", overwrite=True, progress=False,
                      on_progress=stop_early, progress_interval=0.0)
    stopped = json.loads((WORK / "stopped" / "summary.json").read_text())
    assert stopped["status"] == "interrupted"
    assert (WORK / "stopped" / "checkpoint.bin").is_file()
    # The next run is not stopped by the last one's request.
    again = pelletdem.run(FIXTURE, out=WORK / "after", overwrite=True, progress=False)
    assert again.summary["status"] == "failure"


def test_ctrl_c_stops_a_run_as_it_stops_the_command_line():
    import signal
    import subprocess
    import sys
    import time

    import shutil

    out = WORK / "ctrl_c"
    shutil.rmtree(out, ignore_errors=True)  # no progress.json of an earlier run
    script = (
        "import json, signal, pelletdem\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "try:\n"
        f"    pelletdem.run({str(SOURCE / 'scenarios/paper/tmw_961_uniaxial_crm1.2.json')!r}, "
        f"out={str(out)!r}, overwrite=True, progress=False, progress_interval=0.1)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        f"    print('KeyboardInterrupt', json.load(open({str(out / 'summary.json')!r}))['status'])\n")
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    deadline = time.time() + 120
    while not (out / "progress.json").is_file() and time.time() < deadline:
        time.sleep(0.1)
    child.send_signal(signal.SIGINT)
    stdout, _ = child.communicate(timeout=120)
    assert stdout.strip() == "KeyboardInterrupt interrupted"
    assert (out / "checkpoint.bin").is_file()
