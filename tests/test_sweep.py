"""The table-driven sweep on dask.distributed: tables, resume, failures, a scheduler started by hand, no ports.

Tables become the scenarios' command lines (CSV and YADE's batch format); every row of the
paper's tables passes its scenario's parser; a complete file with the same arguments is
skipped, one with other arguments refused; a failed run is reported with its log and the
others finish; the scenario processes of a sweep listen on no port; the same table runs on
a ``dask scheduler`` with two ``dask worker`` processes started by hand.
"""
import contextlib
import glob
import json
import os
import re
import statistics
import subprocess
import sys
import time

import pytest
from surfindent.errors import UserError

from conftest import PREFIX, ROOT
from processes import started
from sockets import descendants, listening_sockets
from surfindent.cli.sweep import SCENARIOS, check_run
from surfindent.io.hdf5 import is_complete, write_results
from surfindent.scenarios.impact import ImpactInputs
from surfindent.sweeps import dask_runner, estimates, run_tables

SWEEP = os.path.join(ROOT, "scripts", "sweep.py")
TINY = "name,rs,velocity,elastic\nslow,0.25,5,no\nfast,0.25,10,yes\n"     # two impacts, seconds each


def _table(tmp_path, text, name="table.csv"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_a_csv_table_gives_the_scenarios_command_lines(tmp_path):
    """Empty cells keep the default, switches are yes/no, a cell may hold several values, names
    come from the 'name' column or from the values."""
    runs = run_tables.read_table(_table(tmp_path, "# a comment\nrs,velocity,elastic,hardness\n"
                                                  "0.25,20,no,1.5 2\n0.15,,yes,\n"))
    assert [r.args for r in runs] == [["--rs", "0.25", "--velocity", "20", "--hardness", "1.5", "2"],
                                      ["--rs", "0.15", "--elastic"]]
    assert [r.name for r in runs] == ["rs0.25_velocity20_hardness1.5-2", "rs0.15_elastic"]
    assert [r.line for r in runs] == [3, 4]
    named = run_tables.read_table(_table(tmp_path, "name,rs\nfirst,0.25\n", "named.csv"))
    assert (named[0].name, named[0].args) == ("first", ["--rs", "0.25"])


@pytest.mark.parametrize("text, message", [
    ("name,rs\na,0.25\na,0.15\n", "already used on line 2"),
    ("rs,out\n0.25,x.h5\n", "set by the sweep"),
    ("rs,velocity\n0.25\n", "1 cells, the header has 2"),
    ("name,rs\na/b,0.25\n", "not usable as a file name"),
    ("rs,rs\n0.25,0.15\n", "repeated"),
    ("rs\n", "has no runs"),
])
def test_a_bad_table_is_refused_with_its_line(tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        run_tables.read_table(_table(tmp_path, text))


def test_a_spreadsheets_csv_is_read_byte_order_mark_and_semicolons_included(tmp_path):
    """A UTF-8 byte-order mark made the first column '\\ufeffname'; ';'-separated tables were one column."""
    for text in ("\ufeffname,rs,velocity\na,0.25,20\n", "name;rs;velocity\na;0.25;20\n"):
        path = tmp_path / "t.csv"
        path.write_text(text, encoding="utf-8")
        runs = run_tables.read_table(str(path))
        assert [(r.name, r.args) for r in runs] == [("a", ["--rs", "0.25", "--velocity", "20"])], text
    (tmp_path / "comma.csv").write_text("name;rs\na;0,25\n")
    with pytest.raises(ValueError, match="line 2: 0,25 has a decimal comma: write it with a point"):
        run_tables.read_table(str(tmp_path / "comma.csv"))


def test_a_cell_cannot_add_options(tmp_path):
    """'10 --elastic --vtk DIR' in the velocity column was accepted: the run got two more options."""
    path = _table(tmp_path, "name,velocity\na,10 --elastic --vtk /tmp/x\n")
    with pytest.raises(ValueError, match=r"line 2, column velocity: the cell .* holds an option \(--elastic\)"):
        run_tables.read_table(path)


def test_an_unknown_column_is_refused_even_when_its_cells_are_empty_and_leaves_no_folder(tmp_path):
    """A misspelt column with empty cells (velocty) passed: its cells add nothing. A refused table
    and a dry run left an empty --out folder behind."""
    out = tmp_path / "new" / "runs"
    p = subprocess.run([sys.executable, SWEEP, _table(tmp_path, "name,rs,velocty\na,0.25,\n"), "--scenario", "impact",
                        "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert "column velocty: not an option of scripts/impact.py" in p.stderr and "velocity" in p.stderr
    assert not (tmp_path / "new").exists()
    bad = _table(tmp_path, "name,velocity\na,2000\n", "bad.csv")
    p = subprocess.run([sys.executable, SWEEP, bad, "--scenario", "impact", "--out", str(out)], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2 and "line 2 (a)" in p.stderr and not (tmp_path / "new").exists(), p.stderr
    p = subprocess.run([sys.executable, SWEEP, _table(tmp_path, TINY), "--scenario", "impact", "--out", str(out),
                        "--dry-run"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "2 to do" in p.stdout and not (tmp_path / "new").exists(), p.stdout + p.stderr


def test_a_dry_run_gives_the_expected_time_from_the_scenarios_committed_runs(tmp_path):
    """--dry-run listed the commands only; now each with the time of the committed runs like it, and the sum."""
    p = subprocess.run([sys.executable, SWEEP, os.path.join(ROOT, "data", "sweeps", "compression_GB_small.csv"),
                        "--scenario", "compression", "--out", str(tmp_path / "runs"), "--dry-run", "--jobs", "2"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    plane = next(line for line in lines if "GB_small_plane_plane.h5" in line)
    assert plane.endswith("# about 106 s"), plane             # 104 s committed, 1.5 s to start and end
    assert re.search(r"expected: about \d+ min of runs for the 25 of 25 runs like a committed one "
                     r"\(data/results/compression, one thread each\): about \d+ min on 2 workers", lines[-1]), lines[-1]
    runs = estimates.committed_runs("compression")
    assert estimates.expected_seconds({"preset": "nope"}, runs) is None


def test_a_crushing_row_of_todays_model_is_not_estimated_from_the_earlier_models_runs(tmp_path):
    """The committed crushings were of the earlier model (one sphere that splits, about an hour each) under the names
    of today's defaults (an agglomerate grain: 7-10 h), and a row of today's defaults was estimated from them at 66
    min. The runs table names the grain, and a row is estimated from the runs of its own grain only: unknown while
    none is committed."""
    runs = estimates.committed_runs("crushing")
    assert runs and all(r["grain"] in ("sphere", "agglomerate") for r in runs)
    earlier = [dict(grain="sphere", sand="GB", seconds=3600.0)]
    assert estimates.expected_seconds({"grain": "agglomerate", "sand": "GB"}, earlier) is None
    assert estimates.expected_seconds({"grain": "sphere", "sand": "GB"}, earlier) == estimates.START_S + 3600.0
    p = subprocess.run([sys.executable, SWEEP, os.path.join(ROOT, "data", "sweeps", "crushing.csv"), "--scenario",
                        "crushing", "--out", str(tmp_path / "runs"), "--dry-run", "--only", "GB_full_H2.5_wet"],
                       capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    line = next(line for line in p.stdout.splitlines() if "GB_full_H2.5_wet.h5" in line)
    own = [r["seconds"] for r in runs if r["grain"] == "agglomerate" and r["run"] == "GB_full_H2.5_wet"]
    if own:     # today's run committed: estimated (from it and the agglomerate runs like it)
        assert "# about" in line, line
    else:
        assert "# about" not in line, line
        assert p.stdout.splitlines()[-1] == \
            "expected: unknown (no committed run of data/results/crushing is like these)", p.stdout


def test_every_crushing_row_is_estimated_from_its_own_kind_of_run_only(tmp_path):
    """The crushing runs table had no column for the dry switch (it has ``wet``), the load factor, the plate size, the
    sand law or the split, so a dry row was estimated from the wet runs too, and a row of defaults from the +-20 %
    loads, the 15 mm plates, the linear law and the uneven split. Each row of data/sweeps/crushing.csv, made into the
    table's row of a run (the summary's own :func:`table_row`) with a time of its own, is now estimated from that run
    alone."""
    from surfindent.cli import crushing as crushing_cli
    from surfindent.io.tables import read_csv, write_csv
    from surfindent.reports.crushing_summary import COLUMNS, table_row
    from surfindent.scenarios.crushing_scene import inputs_dict
    rows = run_tables.read_table(os.path.join(ROOT, "data", "sweeps", "crushing.csv"))
    scalars = dict(max_depth_bottom=1e-4, max_depth_top=1e-4, iv_bottom=1e-10, cluster_length=5e-3, plates_touch=True,
                   overlap_ratio_p80=0.3, fragments=100, wall_time_s=0.0)
    parsed, table = {}, []
    for i, row in enumerate(rows):
        args, inputs = crushing_cli.parse(row.args + ["--out", str(tmp_path / f"{row.name}.h5")])
        parsed[row.name] = args
        table.append(dict(table_row(row.name, {"inputs": inputs_dict(inputs), "scalars": scalars,
                                               "load_top": [inputs.target_force]}), wall_time_s=str(1000 + i)))
    path = tmp_path / "crushing_runs.csv"
    write_csv(str(path), COLUMNS, table)
    runs = [dict(r, seconds=float(r["wall_time_s"])) for r in read_csv(str(path))]
    for i, row in enumerate(rows):
        seconds = estimates.expected_seconds(estimates.option_values(parsed[row.name]), runs)
        assert seconds == estimates.START_S + 1000 + i, row.name


def test_a_shear_rows_estimate_is_from_the_runs_like_it_unsanded_and_slip_speed_included():
    """The unsanded reference was estimated from every run at its hardness (84 min against its 7), and a row at
    4 m/s from the runs at every speed: both columns are now matched."""
    runs = estimates.committed_runs("shear")
    unsanded = [r["seconds"] for r in runs if r["sand"] == ""]
    at_4 = sorted(r["seconds"] for r in runs if r["sand"] and float(r["slip_speed_m_s"]) == 4)
    assert unsanded and len(at_4) >= 2 and len(runs) > len(unsanded) + len(at_4)
    assert estimates.expected_seconds({"unsanded": "yes", "hardness": "2.5"}, runs) == \
        estimates.START_S + statistics.median(unsanded)
    assert estimates.expected_seconds({"unsanded": "", "slip-speed": "4"}, runs) == \
        estimates.START_S + statistics.median(at_4)


def test_a_parsed_command_line_is_typed_as_a_table_types_it():
    """SI values back in the typed unit (7.85 mm, not 7.849999999999999), several values
    separated by spaces, switches yes/no; None (a default worked out later) and other kinds left
    out; and the 7.849999999999999 of a unit's round trip matches the 7.85 a runs table holds."""
    import argparse
    assert 7.85e-3 / 1e-3 != 7.85
    args = argparse.Namespace(plate_size=7.85e-3, hardness=[1.5e9, 2e9], elastic=False, rule="original", rs=None,
                              inputs=[object()], slip_speed=4.0)
    assert estimates.option_values(args) == {"plate-size": "7.85", "hardness": "1.5 2", "elastic": "no",
                                             "rule": "original", "slip-speed": "4"}
    runs = [dict(plate_size_mm="7.85", seconds=10.0), dict(plate_size_mm="10", seconds=99.0)]
    assert estimates.expected_seconds({"plate-size": repr(7.85e-3 / 1e-3)}, runs) == estimates.START_S + 10.0


def test_a_row_of_defaults_is_estimated_from_the_runs_made_with_the_defaults(tmp_path):
    """The shear table's GB_H2.5_wet row leaves every option at its default (1 m/s): it was
    estimated from every run (25 min, mostly 4 m/s ones), and is now from the sanded runs at the
    defaults, the 1 m/s one measured at 1.8 h."""
    runs = estimates.committed_runs("shear")
    alike = [r["seconds"] for r in runs if r["sand"] and float(r["slip_speed_m_s"]) == 1 and r["rule"] == "original"
             and float(r["mu_sand_steel"]) == 0.4 and float(r["rolling_resistance"]) == 0]
    assert alike and len(runs) > len(alike)
    p = subprocess.run([sys.executable, SWEEP, os.path.join(ROOT, "data", "sweeps", "shear.csv"), "--scenario", "shear",
                        "--out", str(tmp_path / "runs"), "--dry-run", "--only", "GB_H2.5_wet"],
                       capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    line = next(line for line in p.stdout.splitlines() if "GB_H2.5_wet.h5" in line)
    minutes = (estimates.START_S + statistics.median(alike)) / 60
    assert line.endswith(f"# about {minutes:.0f} min"), line


@pytest.mark.yade
def test_a_yade_batch_table_is_read_by_yades_own_reader(tmp_path):
    """YADE's format: blanks, '=' repeats the value above, the columns ending in '!' name the run,
    !OMP_NUM_THREADS becomes --threads."""
    path = _table(tmp_path, "rs velocity! !OMP_NUM_THREADS\n0.25 20 2   # first\n\n= 30 =\n", "runs.table")
    runs = run_tables.read_table(path)
    assert [r.args for r in runs] == [["--rs", "0.25", "--velocity", "20", "--threads", "2"],
                                      ["--rs", "0.25", "--velocity", "30", "--threads", "2"]]
    assert [r.name for r in runs] == ["velocity=20", "velocity=30"]
    bad = _table(tmp_path, "rs !EXEC\n0.25 x\n", "bad.table")
    with pytest.raises(ValueError, match="!EXEC"):
        run_tables.read_table(bad)


def test_every_row_of_the_papers_tables_passes_its_scenarios_parser(tmp_path):
    """The tables in data/sweeps are valid input of their scenario, and span what the paper's figures need; a
    shearing row whose crushing is not there is refused for that alone, and names a row of the crushing table."""
    tables = sorted(glob.glob(os.path.join(ROOT, "data", "sweeps", "*.csv")))
    assert len(tables) >= 7
    crushing_rows = {r.name for r in run_tables.read_table(os.path.join(ROOT, "data", "sweeps", "crushing.csv"))}
    for table in tables:
        scenario = os.path.basename(table).split("_")[0].split(".")[0]
        assert scenario in SCENARIOS, table
        for run in run_tables.read_table(table):
            verdict = check_run(scenario, run, str(tmp_path / f"{run.name}.h5"))
            source = run.values.get("from", "")
            if scenario == "shear" and source and not os.path.exists(source):
                # the crushing it starts from is made by data/sweeps/crushing.csv, not in a fresh clone
                assert verdict.startswith(f"{source} does not exist: expected a run file"), (table, run.line)
                assert os.path.basename(source)[:-3] in crushing_rows, (table, run.line)
                continue
            assert verdict is None, (table, run.line)
    bad = run_tables.TableRun("x", 2, ["--velocity", "2000"])
    assert "outside the plausible range" in check_run("impact", bad, str(tmp_path / "x.h5"))
    fig5 = run_tables.read_table(os.path.join(ROOT, "data", "sweeps", "impact_fig5.csv"))
    assert len({(r.values["rs"], r.values["ov"]) for r in fig5 if r.values["plane"] == "no"}) == 12
    for sweep in ("fig6a", "fig6b"):        # eq. 10 from a few mm³ to well above 20 mm³
        rows = run_tables.read_table(os.path.join(ROOT, "data", "sweeps", f"impact_{sweep}.csv"))
        volumes = [ImpactInputs(rs=float(r.values["rs"]) * 1e-3, ov=float(r.values["ov"]),
                                velocity=float(r.values["velocity"]),
                                hardness=float(r.values["hardness"]) * 1e9).theory_volume() * 1e9 for r in rows]
        assert len(rows) == 84 and min(volumes) < 5 and max(volumes) > 40


def test_a_complete_file_with_the_same_arguments_is_done_with_others_a_conflict(tmp_path, monkeypatch):
    run = dask_runner.SweepRun("a", "impact.py", ["--rs", "0.25", "--velocity", "20"], str(tmp_path / "a.h5"))
    assert dask_runner.resume_state(run) == "todo"
    (tmp_path / "a.h5").write_bytes(b"truncated")
    assert dask_runner.resume_state(run) == "todo"
    monkeypatch.setattr(sys, "argv", ["impact.py", "--rs", "0.25", "--velocity", "2e+01", "--quiet",
                                      "--threads", "2", "--checkpoint-dir", "c", "--keep-checkpoint",
                                      "--out", run.path, "--force"])
    write_results(run.path, {"x": [1.0]}, inputs={})
    assert dask_runner.resume_state(run) == "done"     # same values; --quiet, --threads, --out ignored
    other = dask_runner.SweepRun("a", "impact.py", ["--rs", "0.15", "--velocity", "20"], run.path)
    state = dask_runner.resume_state(other)
    assert state.startswith("conflict") and "--rs 0.25 in the file, 0.15 in the table" in state


def test_a_file_made_with_another_checkpoint_interval_is_another_run(tmp_path, monkeypatch):
    """The steps a run is read back at change a granular run's numbers far beyond round-off
    (small crushing: I_V 3.01 / 3.05 / 3.55 mm³ at 3000 / 2000 / no checkpoints): a row with
    another --checkpoint-every is not skipped as done (it was)."""
    path = str(tmp_path / "a.h5")
    monkeypatch.setattr(sys, "argv", ["crushing.py", "--preset", "small", "--checkpoint-every", "2000", "--out", path])
    write_results(path, {"x": [1.0]}, inputs={})
    same = dask_runner.SweepRun("a", "crushing.py", ["--preset", "small", "--checkpoint-every", "2000"], path)
    assert dask_runner.resume_state(same) == "done"
    for args in (["--preset", "small", "--checkpoint-every", "3000"], ["--preset", "small"]):
        state = dask_runner.resume_state(dask_runner.SweepRun("a", "crushing.py", args, path))
        assert state.startswith("conflict") and "--checkpoint-every 2000.0 in the file" in state, state


def test_a_tls_scheduler_without_dasks_tls_settings_is_refused_in_one_line(tmp_path):
    """dask itself fails with a TypeError traceback when it connects; the sweep says what to set."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("DASK_")}
    p = subprocess.run([sys.executable, SWEEP, _table(tmp_path, TINY), "--scenario", "impact", "--out",
                        str(tmp_path / "runs"), "--scheduler", "tls://127.0.0.1:1"], env=env, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert "DASK_DISTRIBUTED__COMM__TLS__CA_FILE" in p.stderr and "CLIENT__KEY" in p.stderr
    ok = dict(env, DASK_DISTRIBUTED__COMM__TLS__CA_FILE="ca.pem", DASK_DISTRIBUTED__COMM__TLS__CLIENT__CERT="c.pem",
              DASK_DISTRIBUTED__COMM__TLS__CLIENT__KEY="c.key")
    p = subprocess.run([sys.executable, SWEEP, _table(tmp_path, TINY), "--scenario", "impact", "--out",
                        str(tmp_path / "runs"), "--scheduler", "tls://127.0.0.1:1", "--dry-run"], env=ok,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "2 to do on scheduler tls://127.0.0.1:1" in p.stdout, p.stderr


def _fake_scenario(tmp_path):
    """A stand-in for a scenario script: writes a complete run file, or fails with a message."""
    path = tmp_path / "fake.py"
    path.write_text(f"import sys\nsys.path.insert(0, {os.path.join(ROOT, 'src')!r})\n"
                    "from surfindent.io.hdf5 import write_results\n"
                    "if '--fail' in sys.argv:\n    print('the scenario broke down'); sys.exit(3)\n"
                    "write_results(sys.argv[sys.argv.index('--out') + 1], {'x': [1.0]}, inputs={})\n")
    return str(path)


def test_the_local_cluster_listens_on_loopback_only_and_keeps_its_bookkeeping_slow():
    import dask
    import psutil
    with dask_runner.local_client(2) as client:
        me = psutil.Process()
        connections = getattr(me, "net_connections", me.connections)       # psutil 6 renamed it (Debian 13)
        listening = {c.laddr for c in connections(kind="inet") if c.status == psutil.CONN_LISTEN}
        assert listening and all(a.ip == "127.0.0.1" for a in listening), f"the local cluster listens on {listening}"
        assert client.submit(dask.config.get, "distributed.worker.profile.interval").result() == "1s"
        assert client.submit(dask.config.get, "distributed.scheduler.work-stealing").result() is False
    assert dask.config.get("distributed.worker.profile.interval") != "1s"       # dask's own setting again after


def test_a_failed_run_is_reported_with_its_log_and_the_others_finish(tmp_path):
    script = _fake_scenario(tmp_path)
    runs = [dask_runner.SweepRun(n, script, args, str(tmp_path / "new folder" / f"{n}.h5"))
            for n, args in (("a", []), ("b", ["--fail"]), ("c", []))]
    lines = []
    with dask_runner.local_client(2) as client:
        results = {r["name"]: r for r in dask_runner.run_all(runs, client, out=lines.append)}
    assert results["a"]["status"] == results["c"]["status"] == "ok"
    assert is_complete(runs[0].path) and is_complete(runs[2].path) and not os.path.exists(runs[1].path)
    error = results["b"]["error"]
    assert "exit status 3" in error and "the scenario broke down" in error and runs[1].log in error
    assert lines[-1].startswith("finished") and "2 ran, 0 skipped, 1 failed (b)" in lines[-1]
    assert any("[3/3]" in line and "2 done, 1 failed, 0 left" in line for line in lines)
    assert not glob.glob(str(tmp_path / "new folder" / "*.lock"))


def _sweep(*args, env=None):
    return subprocess.Popen([sys.executable, SWEEP, *args], env=env or dict(os.environ, YADE_PREFIX=PREFIX),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


@pytest.mark.yade
@pytest.mark.slow
def test_a_local_sweep_opens_no_port_in_its_runs_gives_a_direct_runs_result_and_resumes(tmp_path):
    """Watched in the socket table while it runs: the scenario processes listen on no port, the
    sweep itself (dask's status pages) only on 127.0.0.1; a run of the sweep equals the same
    command run by hand; the sweep run again has nothing to do; a changed row is refused."""
    table, out = _table(tmp_path, TINY), tmp_path / "runs"
    proc = _sweep(table, "--scenario", "impact", "--out", str(out), "--jobs", "2")
    own, runs_seen, children = [], [], set()
    while proc.poll() is None:
        own += listening_sockets(proc.pid)
        for pid in descendants(proc.pid):
            children.add(pid)
            runs_seen += listening_sockets(pid)
        time.sleep(0.05)
    log = proc.stdout.read()
    assert proc.returncode == 0, log
    assert len(children) >= 2, "the scenario processes were watched while they ran"
    assert not runs_seen
    assert own and all(a.startswith("127.0.0.1:") for a in own), own
    assert "2 ran, 0 skipped, 0 failed" in log
    direct = tmp_path / "direct.h5"
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "impact.py"), "--rs", "0.25", "--velocity", "5",
                    "--out", str(direct)], env=dict(os.environ, YADE_PREFIX=PREFIX), check=True, capture_output=True)
    same = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "same_results.py"), str(out / "slow.h5"),
                           str(direct)], capture_output=True, text=True)
    assert same.returncode == 0, same.stdout
    again = _sweep(table, "--scenario", "impact", "--out", str(out), "--jobs", "2")
    assert again.wait() == 0 and "2 already complete, 0 to do" in again.stdout.read()
    changed = _table(tmp_path, TINY.replace("slow,0.25,5", "slow,0.25,6"), "changed.csv")
    refused = _sweep(changed, "--scenario", "impact", "--out", str(out))
    text = refused.stdout.read()
    assert refused.wait() == 2 and "--velocity 5.0 in the file, 6.0 in the table" in text and "--force" in text


@contextlib.contextmanager
def _cluster_by_hand(tmp_path, env, workers, options=()):
    """``dask scheduler`` and ``workers`` one-thread ``dask worker`` processes on 127.0.0.1, as the
    README's cluster section starts them; yields the scheduler's address."""
    info = tmp_path / "scheduler.json"
    started = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                 "--port", "0", "--no-dashboard", "--scheduler-file", str(info), *options], env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.time() + 60
        while not info.exists() and time.time() < deadline:
            time.sleep(0.2)
        for _ in range(workers):
            started.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", "--nthreads", "1",
                                             "--host", "127.0.0.1", "--no-dashboard", "--scheduler-file", str(info),
                                             *options], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        yield json.loads(info.read_text())["address"]
    finally:
        for p in started[::-1]:
            p.terminate()
            p.wait(timeout=30)


@pytest.mark.yade
@pytest.mark.slow
def test_a_sweep_runs_on_a_scheduler_and_two_workers_started_by_hand(tmp_path):
    """The sweep given the address of a scheduler with two workers: the runs go to the workers."""
    env = dict(os.environ, YADE_PREFIX=PREFIX, PYTHONPATH=os.path.join(ROOT, "src"))
    with _cluster_by_hand(tmp_path, env, 2) as address:
        out = tmp_path / "runs"
        proc = _sweep(_table(tmp_path, TINY), "--scenario", "impact", "--out", str(out), "--scheduler", address)
        log = proc.communicate(timeout=600)[0]
    assert proc.returncode == 0, log
    assert f"on {address.rsplit(':', 1)[0]}" in log, "the runs ran on the workers"
    assert is_complete(str(out / "slow.h5")) and is_complete(str(out / "fast.h5"))


def readme_cluster_recipe():
    """The README's cluster recipe: its commands, continuation lines joined, comments left out."""
    text = open(os.path.join(ROOT, "README.md")).read()
    block = text.split("<!-- the cluster recipe", 1)[1].split("```sh\n", 1)[1].split("```", 1)[0]
    commands, current = [], ""
    for line in block.splitlines():
        if line.lstrip().startswith("#"):
            continue
        current += line.rstrip("\\").strip() + " "
        if not line.endswith("\\"):
            commands.append(current.strip())
            current = ""
    return commands


def _listening(proc):
    """The listening sockets of a process and its descendants."""
    return sorted(a for pid in [proc.pid, *descendants(proc.pid)] for a in listening_sockets(pid))


@pytest.mark.yade
@pytest.mark.slow
def test_the_readme_cluster_recipe_listens_only_where_it_says_and_runs_a_sweep(tmp_path):
    """The README's commands, run as written with the head node 127.0.0.2 and the compute node
    127.0.0.3 (its 10.0.0.1 and 10.0.0.2) and free ports: the scheduler listens on its address
    and its status page on 127.0.0.1, the nannies and workers on the node's address and their
    status pages on 127.0.0.1, nothing on 0.0.0.0 or [::] (the old recipe's status pages and
    workers listened on every interface); a sweep runs through it over TLS, and no worker is lost
    or restarted meanwhile (on Debian 13 one was, until surfindent.sweeps.tls)."""
    port, page = (_free_port() for _ in range(2))
    swap = {"10.0.0.1": "127.0.0.2", "10.0.0.2": "127.0.0.3", "8786": str(port),
            "127.0.0.1:8787": f"127.0.0.1:{page}",
            "/shared/surfindent/src": os.path.join(ROOT, "src"), "/shared/results/compression": str(tmp_path / "runs"),
            "data/sweeps/compression_GB_full.csv": _table(tmp_path, TINY),
            "--scenario compression": "--scenario impact",
            "scripts/sweep.py": SWEEP}
    commands = []
    for command in readme_cluster_recipe():
        for old, new in swap.items():
            command = command.replace(old, new)
        commands.append(command)
    kinds = [c.split()[0] if not c.startswith("PYTHONPATH=") else c.split()[1] for c in commands]
    assert kinds == ["openssl", "openssl", "openssl", "dask", "dask", "export", SWEEP], commands
    env = dict(os.environ, YADE_PREFIX=PREFIX)
    for command in commands[:3]:
        subprocess.run(["bash", "-c", command], cwd=tmp_path, check=True, capture_output=True, timeout=120)
    for assignment in commands[5].split()[1:]:
        key, value = assignment.split("=", 1)
        env[key] = value
    logs = {name: tmp_path / f"{name}.log" for name in ("scheduler", "workers")}
    with open(logs["scheduler"], "w") as scheduler_log, open(logs["workers"], "w") as workers_log, \
            started(["bash", "-c", commands[3]], cwd=tmp_path, env=env, stdout=scheduler_log,
                    stderr=subprocess.STDOUT) as scheduler:
        deadline = time.time() + 60
        while len(_listening(scheduler)) < 2 and time.time() < deadline:
            time.sleep(0.2)
        with started(["bash", "-c", commands[4]], cwd=tmp_path, env=env, stdout=workers_log,
                     stderr=subprocess.STDOUT) as workers:
            deadline = time.time() + 120
            while len(_listening(workers)) < 6 and time.time() < deadline and "Closing Nanny" not in _text(logs):
                time.sleep(0.2)
            before = _listening(workers)
            assert len(before) == 6, _lost(f"{before} before the sweep", logs)
            sweep = subprocess.run(["bash", "-c", commands[6]], cwd=tmp_path, env=env, capture_output=True, text=True,
                                   timeout=600)
            assert sweep.returncode == 0, f"{sweep.stdout}{sweep.stderr}\n{_lost(f'{_listening(workers)} now', logs)}"
            assert "on tls://127.0.0.3:" in sweep.stdout and is_complete(str(tmp_path / "runs" / "fast.h5"))
            seen_scheduler, seen_workers = _listening(scheduler), _listening(workers)
    assert seen_scheduler == sorted([f"127.0.0.2:{port}", f"127.0.0.1:{page}"]), seen_scheduler
    on_node = [a for a in seen_workers if a.startswith("127.0.0.3:")]
    pages = [a for a in seen_workers if a.startswith("127.0.0.1:")]
    # 2 nannies and 2 workers, the same sockets as before the sweep: no worker lost or restarted by its nanny
    # (on Debian 13 without surfindent.sweeps.tls one was: a connection dropped)
    assert len(on_node) == 4 and len(pages) == 2 and seen_workers == before, \
        _lost(f"{before} before the sweep, {seen_workers} after", logs)


def _text(logs):
    """The scheduler's and workers' logs so far."""
    return "".join(open(path, errors="replace").read() for path in logs.values())


def _lost(sockets, logs):
    """A lost worker in words (``sockets``: the workers' listening sockets, when), with what the scheduler's and
    workers' logs say of it."""
    said = [f"{name}.log: {line.strip()}" for name, path in logs.items() for line in open(path, errors="replace")
            if re.search(r"Stopping worker|Closing Nanny|Remove worker|Restarting worker|Worker process", line)]
    return "\n".join([f"a worker was lost or restarted (the workers' sockets {sockets}; 2 nannies and 2 workers "
                      "expected): if its log says 'worker-handle-scheduler-connection-broken', the recipe's dask "
                      "lines must load surfindent.sweeps.tls (--preload, --preload-nanny)", *said])


def _free_port():
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# two TLS connections over socket pairs in one thread (nothing listens): the peer of the first goes away and the
# server's writes to it fail; then a read of the second, healthy one, with nothing to read yet, must say so
TWO_CONNECTIONS = """
import socket, ssl, sys
if sys.argv[3] == "with":
    import surfindent.sweeps.tls
server = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
server.load_cert_chain(sys.argv[1], sys.argv[2])
client = ssl.SSLContext(ssl.PROTOCOL_TLS_CLIENT)
client.check_hostname, client.verify_mode = False, ssl.CERT_NONE
def connected():
    a, b = socket.socketpair()
    ends = [server.wrap_socket(a, server_side=True, do_handshake_on_connect=False),
            client.wrap_socket(b, do_handshake_on_connect=False)]
    for end in ends:
        end.setblocking(False)
    waiting = list(ends)
    while waiting:
        for end in list(waiting):
            try:
                end.do_handshake()
                waiting.remove(end)
            except (ssl.SSLWantReadError, ssl.SSLWantWriteError):
                pass
    return ends
broken, gone = connected()
healthy, peer = connected()
gone.close()
try:
    for _ in range(10):
        broken.send(b"x" * 100)
except OSError as e:
    print("broken:", type(e).__name__)
try:
    healthy.recv(10)
    print("healthy: data")
except ssl.SSLWantReadError:
    print("healthy: nothing to read yet")
except OSError as e:
    print("healthy: failed with", type(e).__name__)
"""


def test_one_failed_tls_connection_does_not_fail_the_next_with_surfindent_sweeps_tls(tmp_path):
    """The cause of the workers lost on Debian 13 (surfindent.sweeps.tls): without the module the healthy
    connection's read fails with the broken one's error there (Python 3.13, OpenSSL 3.5: 'healthy: failed with
    BrokenPipeError'; Debian 12's Python 3.11 with OpenSSL 3.0 is not affected); with it, it has nothing to read."""
    subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "key.pem", "-out",
                    "cert.pem", "-days", "1", "-subj", "/CN=test"], cwd=tmp_path, check=True, capture_output=True)
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src"))
    said = {}
    for case in ("without", "with"):
        done = subprocess.run([sys.executable, "-c", TWO_CONNECTIONS, "cert.pem", "key.pem", case], cwd=tmp_path,
                              env=env, capture_output=True, text=True, timeout=60)
        assert done.returncode == 0, done.stderr
        said[case] = [line for line in done.stdout.splitlines() if line.startswith("healthy:")]
    assert said["with"] == ["healthy: nothing to read yet"], said
    assert said["without"] in (["healthy: nothing to read yet"], ["healthy: failed with BrokenPipeError"]), said


class _Processes:
    """A dask client's run_on_scheduler and run, each process a fresh python3 (``preloaded``: that imported
    surfindent.sweeps.tls first), for tls.missing."""

    def __init__(self, preloaded):
        self.preloaded = preloaded

    class scheduler:
        address = "tls://10.0.0.1:8786"

    def _there(self, function):
        import cloudpickle
        code = ("import pickle, sys\n" + ("import surfindent.sweeps.tls\n" if self.preloaded else "")
                + "print(pickle.loads(sys.stdin.buffer.read())())")
        done = subprocess.run([sys.executable, "-c", code], input=cloudpickle.dumps(function), capture_output=True,
                              env=dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src")), check=True, timeout=60)
        return done.stdout.decode().strip() == "True"

    def run_on_scheduler(self, function):
        return self._there(function)

    def run(self, function, nanny=False):
        return {"tls://10.0.0.2:40001": self._there(function)}

    def scheduler_info(self):
        return {"workers": {"tls://10.0.0.2:40001": {"nanny": "tls://10.0.0.2:40000"}}}


def test_a_tls_cluster_without_surfindent_sweeps_tls_is_refused_in_one_line_saying_what_to_do():
    """The sweep asks the scheduler, the workers and their nannies whether they load the module (the question sent
    by value: it imports nothing of surfindent there, which would load it); those that do not are named, with the
    cure."""
    from surfindent.sweeps import tls
    assert tls.installed()
    assert tls.missing(_Processes(preloaded=True)) == []
    missing = tls.missing(_Processes(preloaded=False))
    assert missing == ["the scheduler", "the worker tls://10.0.0.2:40001",
                       "the nanny of the worker tls://10.0.0.2:40001"]
    with pytest.raises(UserError) as refused:
        dask_runner._check_tls(_Processes(False), missing)
    assert "\n" not in str(refused.value)
    assert re.search(r"the scheduler, .* of tls://10.0.0.1:8786 run without surfindent.sweeps.tls, .*restart as in the "
                     r"README \(On a cluster\), with --preload surfindent.sweeps.tls \(the workers also "
                     r"--preload-nanny surfindent.sweeps.tls\), then run the same command", str(refused.value))


def test_a_scheduler_that_cannot_read_the_tasks_is_one_line_saying_what_to_do():
    """dask 2024 (Debian 13) unpickles the task graph in the scheduler: one started without the package on its path
    failed every run with a RuntimeError naming neither the path nor the cure."""
    class Future:
        def result(self):
            raise RuntimeError("Error during deserialization of the task graph. This frequently occurs if the "
                               "Scheduler and Client have different environments.")

    class Client:
        status = "running"

        class scheduler:
            address = "tls://10.0.0.1:8786"
    with pytest.raises(UserError, match=r"cannot read the sweep's tasks: start it with .*PYTHONPATH=.*src"):
        dask_runner._result(Future(), Client(), "a")
