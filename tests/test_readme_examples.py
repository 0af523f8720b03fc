"""The README's examples as a user meets them (issue 44 item 16): every command of its code blocks and of its
inline examples, in the README's order, run as printed from a fresh copy of the checkout, each exits 0, prints no
nan or inf and prints the paths it wrote absolute; a command takes at most 5 minutes. The README's paths are relative
to the checkout's root (``out/...``, the default output folder too), so the copy holds everything a command writes.
The table of commands in docs/usage.md shows the same examples (so its crushing writes what its shearing reads).

The commands not run as printed are in :data:`SKIPPED` with the reason (long runs, the build, placeholders, other
machines), and ``./run.sh demo`` runs its run without its build (:data:`INSTEAD`). Any other command the README gains
is run: a new example is run here or said why not. The plugin is the checkout's build (``YADE_PREFIX``). On the
2-core machine: 5 min (each command's time is printed; ``-s`` shows them), 6 min with the other core busy."""
import os
import re
import shutil
import subprocess
import sys
import time

import pytest

from conftest import PREFIX, ROOT

README = os.path.join(ROOT, "README.md")
USAGE = os.path.join(ROOT, "docs", "usage.md")
COPIED = ("README.md", "run.sh", "scripts", "src", "tools", "data")     # what the examples use of the checkout
CLUSTER = "<!-- the cluster recipe"        # the comment before the README's cluster recipe
LIMIT_S = 300.0                            # an example runs in under 5 minutes, or is skipped as a long run

SKIPPED = {
    "./run.sh test": "the whole test suite (this test among them; about 15 minutes on 2 cores)",
    './run.sh test -m "not slow" -n 2 --dist loadfile': "the fast tier, run on its own",
    "./run.sh build": "builds the plugin (about 4 min on 2 cores) and, as root, installs it into YADE's system "
                      "folder, which every run on the machine loads; the tests use the checkout's build",
    "scripts/rule_study.py run": "a long run: both rules' 60 runs, about an hour",
    "scripts/impact_figures.py": "named in a list of the summary commands, no command line (it needs summarize or "
                                 "figures: --help)",
    "/usr/bin/python3 tools/same_results.py A.h5 B.h5": "A.h5 and B.h5 are placeholders for two run files",
    "paraview out/vtk/impact_rs0.15_ov2_V30_H1.7-depth.pvd out/vtk/impact_rs0.15_ov2_V30_H1.7-spheres.vtk.series":
        "ParaView is no dependency (not installed): the two files it opens are checked to exist instead",
    CLUSTER: "the cluster recipe needs the machines 10.0.0.1 and 10.0.0.2 and /shared, and its sweep is "
             "compression_GB_full.csv (hours per run); tests/test_sweep.py runs its lines on this machine "
             "(test_the_readme_cluster_recipe_listens_only_where_it_says_and_runs_a_sweep)",
}
INSTEAD = {"./run.sh demo": f"source run.sh && PREFIX={PREFIX} && run_demo"}   # its run without ./run.sh build
COMMAND = re.compile(r"`((?:scripts/|\./run\.sh |/usr/bin/python3 )[^`]+)`")      # an inline example
NOT_FINITE = re.compile(r"\b(nan|inf)\b", re.IGNORECASE)
WRITTEN = re.compile(r"^(?:figure|results|final state|wrote|fig\w*|psd): (\S+)|^vtk: .* in (\S+) ", re.MULTILINE)


def readme_commands(text: str) -> list:
    """The README's commands in its order, as ``(language, command)``: each command of its ``sh`` code blocks
    (continued lines joined, comments dropped; the cluster recipe's block as the one command :data:`CLUSTER`), its
    ``python`` code blocks whole, and the inline code spans of its prose that start a command (``scripts/...``,
    ``./run.sh ...``, ``/usr/bin/python3 ...``); the output shown in ``text`` blocks is no command."""
    out, prose, block, language, cluster = [], [], None, None, False
    for line in text.splitlines():
        if line.startswith("```") and block is None:
            out += [("sh", c) for c in COMMAND.findall(" ".join(prose))]
            prose, block, language = [], [], line[3:].strip()
        elif line.startswith("```"):
            if cluster:
                out.append(("sh", CLUSTER))
            elif language == "python":
                out.append(("python", "\n".join(block)))
            elif language == "sh":
                joined = "\n".join(block).replace("\\\n", " ")
                out += [("sh", re.sub(r"\s+#.*$|^#.*$", "", c).strip()) for c in joined.splitlines()
                        if c.strip() and not c.lstrip().startswith("#")]
            block, cluster = None, False
        elif block is not None:
            block.append(line)
        else:
            prose.append(line)
            cluster = cluster or line.startswith(CLUSTER)
    return out + [("sh", c) for c in COMMAND.findall(" ".join(prose))]


def _copy_of_the_checkout(dest):
    """What a user's checkout holds for the examples, copied to ``dest`` (no ``out/``, no build: the plugin is this
    checkout's, through ``YADE_PREFIX``)."""
    for name in COPIED:
        source = os.path.join(ROOT, name)
        if os.path.isdir(source):
            shutil.copytree(source, os.path.join(dest, name), symlinks=True,
                            ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(source, dest)


def test_the_usage_tables_commands_are_the_readmes_examples():
    """docs/usage.md's table of commands once had its own crushing (``--plot out/crush.png``, the file named by its
    inputs), and its shearing read ``out/crushing/GB_small.h5``, which no example of the table wrote; its commands
    are now the README's, which run in order here."""
    text = open(USAGE, encoding="utf-8").read()
    table = text[text.index("| command | what it does |"):].split("\n\n")[0].splitlines()[2:]
    found = [COMMAND.findall(row.split("|")[1])[0] for row in table]
    commands = {c for _, c in readme_commands(open(README, encoding="utf-8").read())}
    assert len(found) == 9 and [c for c in found if c not in commands] == []


def test_the_readme_commands_are_found_and_every_skipped_one_is_in_the_readme():
    """The reader of the README finds its examples; the skipped ones are still the README's (no stale reason)."""
    commands = [c for _, c in readme_commands(open(README, encoding="utf-8").read())]
    assert set(SKIPPED) | set(INSTEAD) <= set(commands), set(SKIPPED) | set(INSTEAD) - set(commands)
    assert "scripts/impact.py --rs 0.15 --velocity 45 --plot out/impact45.png" in commands
    assert "scripts/shear.py --from out/crushing/GB_small.h5 --plot out/shear/GB_small.png" in commands
    assert sum(language == "python" for language, _ in readme_commands(open(README).read())) == 1


@pytest.mark.yade
@pytest.mark.slow
def test_every_readme_example_runs_as_printed_in_order_from_a_fresh_checkout(tmp_path):
    """The examples once broke one another: the crushing example wrote a file the shear example did not read (it
    ran a second crushing, refused when the first had written its file), and the README's times said a minute for a
    two-minute run. Each command here runs as printed, after the ones before it, in a copy of the checkout."""
    _copy_of_the_checkout(tmp_path)
    env = {k: v for k, v in os.environ.items() if k != "SURFINDENT_OUT"}
    env.update(YADE_PREFIX=PREFIX)
    times = []
    for language, command in readme_commands(open(README, encoding="utf-8").read()):
        if command in SKIPPED:
            print(f"skipped: {command[:70]} ({SKIPPED[command]})")
            continue
        argv = [sys.executable, "-c", command] if language == "python" else \
            ["bash", "-c", INSTEAD.get(command, command)]
        start = time.time()
        try:
            p = subprocess.run(argv, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=LIMIT_S)
        except subprocess.TimeoutExpired:
            pytest.fail(f"{command} took more than {LIMIT_S:.0f} s: a long run, for SKIPPED with its reason")
        times.append((time.time() - start, command))
        print(f"{times[-1][0]:6.1f} s  {command[:100]}")
        text = p.stdout + p.stderr
        assert p.returncode == 0, f"{command}: exit status {p.returncode}\n{text[-3000:]}"
        assert not NOT_FINITE.search(p.stdout), f"{command} printed a number that is not finite:\n{p.stdout[-3000:]}"
        relative = [a or b for a, b in WRITTEN.findall(p.stdout) if not (a or b).startswith("/")]
        assert not relative, f"{command} printed relative paths among absolute ones: {relative}\n{p.stdout[-3000:]}"
    paraview = next(c for c in SKIPPED if c.startswith("paraview "))
    assert all(os.path.isfile(tmp_path / f) for f in paraview.split()[1:]), os.listdir(tmp_path / "out" / "vtk")
    print(f"{sum(t for t, _ in times):6.1f} s  in all, {len(times)} commands")
