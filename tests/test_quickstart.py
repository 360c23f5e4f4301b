"""A newcomer's quick start on a fresh clone: no ``models/experts/`` (DVC outputs), only the
released models in ``models/release/`` (in git).

The tree is copied as a clone would have it (``git ls-files --cached --others --exclude-standard``)
and every ``jump ...`` line of the README's "Quick start" bash block runs there, in README order,
with smaller budgets (``--episodes 4``, harvest ``--windows 2 --envs 20``); ``jump bench`` and a
``train-expert --profile full`` are left out (minutes). Run with ``-s`` for the time of each command.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.conftest import ROOT, copy_as_clone

pytestmark = pytest.mark.e2e


ENV = {"HF_HUB_OFFLINE": "1", "HF_DATASETS_OFFLINE": "1", "MUJOCO_GL": "egl"}
JUMP = [sys.executable, "-c", "from pipeline.cli import app; app()"]
VIZ = str(Path(sys.executable).with_name("lerobot-dataset-viz"))
EPISODES = "4"
HARVEST = {"--windows": "2", "--envs": "20"}


def quickstart_section(readme: str) -> list[tuple[str, list[str]]]:
    """The fenced blocks (lang, lines) under the first heading that contains "Quick start",
    up to the next heading (``#`` lines inside fences are not headings)."""
    blocks: list[tuple[str, list[str]]] = []
    fence, found, seen = None, False, False
    for line in readme.splitlines():
        if fence is None and re.match(r"#{1,6} ", line):
            if found:
                break
            found = "quick start" in line.lower()
            seen = seen or found
            continue
        if not found:
            continue
        if line.startswith("```"):
            if fence is None:
                fence = line[3:].strip()
                blocks.append((fence, []))
            else:
                fence = None
        elif fence is not None:
            blocks[-1][1].append(line)
    assert seen, "README has no 'Quick start' heading"
    return blocks


def shell_commands(line: str) -> list[list[str]]:
    """One README line -> its commands: ``;`` splits them, ``# ...`` comments are dropped."""
    lex = shlex.shlex(line, posix=True, punctuation_chars=";")
    lex.whitespace_split = True
    cmds: list[list[str]] = [[]]
    for tok in lex:
        if tok == ";":
            cmds.append([])
        else:
            cmds[-1].append(tok)
    return [c for c in cmds if c]


def set_option(args: list[str], opt: str, value: str) -> list[str]:
    """``args`` with ``opt``'s value set to ``value`` (replaced where given, appended where not)."""
    args = list(args)
    if opt in args:
        args[args.index(opt) + 1] = value
    else:
        args += [opt, value]
    return args


def readme_commands() -> list[tuple[str, list[str]]]:
    """(id, argv after the program) for each quick-start command to run, in README order."""
    blocks = quickstart_section((ROOT / "README.md").read_text())
    bash = [lines for lang, lines in blocks if lang in ("bash", "sh", "shell")]
    assert bash, "the Quick start section has no ```bash block"
    out: list[tuple[str, list[str]]] = []
    for line in bash[0]:
        if not line.startswith("jump "):
            continue
        for cmd in shell_commands(line):
            if cmd[0] != "jump":
                continue
            args = cmd[1:]
            if args[:1] == ["bench"]:
                continue  # throughput benchmarks: minutes
            if args[:1] == ["report"]:
                continue  # minutes at full size; tests/test_report.py runs it on tiny budgets
            if args[:1] == ["train-expert"] and args[args.index("--profile") + 1 :][:1] == ["full"]:
                continue
            if "--episodes" in args:
                args = set_option(args, "--episodes", EPISODES)
            out.append((" ".join(cmd), args))
    # LeRobot's own viewer, where the quick start shows it (it writes one .rrd)
    for line in (ln for _, lines in blocks[1:] for ln in lines):
        if line.startswith("lerobot-dataset-viz "):
            for cmd in shell_commands(line):
                out.append((" ".join(cmd), cmd))
    return out


COMMANDS = readme_commands()
TIMES: dict[str, float] = {}


def run_in(copy: Path, argv: list[str]) -> subprocess.CompletedProcess:
    env = {**os.environ, **ENV, "PYTHONPATH": str(copy)}
    return subprocess.run(argv, cwd=copy, env=env, capture_output=True, text=True)


def must_pass(name: str, argv: list[str], r: subprocess.CompletedProcess) -> None:
    assert r.returncode == 0, (
        f"`{name}` exited {r.returncode}\nargv: {shlex.join(argv)}\n"
        f"--- stdout ---\n{r.stdout[-4000:]}\n--- stderr ---\n{r.stderr[-4000:]}"
    )


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    """The tree as a fresh clone has it (tracked + untracked-not-ignored files), in tmp; and the
    CLI's shape there (commands, sub-commands, options)."""
    copy = copy_as_clone(tmp_path_factory.mktemp("fresh_clone"))
    assert not list(copy.glob("models/experts/*/model.zip")), "the copy has trained experts"
    assert (copy / "models/release/flight/start_bank.npz").is_file()
    probe = (
        "import json, typer, pipeline\nfrom pipeline.cli import app\n"
        "g = typer.main.get_command(app)\n"
        "def shape(c):\n"
        "    return {'opts': [o for p in c.params for o in p.opts],\n"
        "            'sub': {k: shape(v) for k, v in getattr(c, 'commands', {}).items()}}\n"
        "print(json.dumps({'file': pipeline.__file__, 'cli': shape(g)}))\n"
    )
    r = run_in(copy, [sys.executable, "-c", probe])
    must_pass("probe", [sys.executable, "-c", "..."], r)
    info = json.loads(r.stdout.strip().splitlines()[-1])
    assert Path(info["file"]).resolve().is_relative_to(copy.resolve()), (
        f"pipeline imports from {info['file']}, not from the copy {copy}"
    )
    yield copy, info["cli"]
    if TIMES:
        print("\n\nquick start on a fresh clone (wall s):")
        for name, s in TIMES.items():
            print(f"  {s:6.1f}  {name}")
        print(f"  {sum(TIMES.values()):6.1f}  total")


def data_command_missing(cli: dict, args: list[str]) -> bool:
    """``jump data SUB ...`` where ``jump data --help`` has no SUB yet (one is being written while
    the README already shows it): skipped until it lands. Any other unknown command fails."""
    return (
        args[:1] == ["data"]
        and len(args) > 1
        and not args[1].startswith("-")
        and args[1] not in cli["sub"]["data"]["sub"]
    )


@pytest.mark.parametrize(("name", "args"), COMMANDS, ids=[n for n, _ in COMMANDS])
def test_quickstart_command(clone, name, args):
    copy, cli = clone
    if args[:1] == ["lerobot-dataset-viz"]:
        args = set_option(args, "--output-dir", str(copy / "tmp" / "viz"))
        args = set_option(args, "--num-workers", "0")
        argv, shown = [VIZ, *args[1:]], shlex.join(args)
    else:
        if data_command_missing(cli, args):
            pytest.skip(f"`jump data {args[1]}` is in the README's quick start, not in the CLI yet")
        if args[:1] == ["harvest"]:
            for opt, value in HARVEST.items():
                if opt in cli["sub"]["harvest"]["opts"]:
                    args = set_option(args, opt, value)
        argv, shown = [*JUMP, *args], shlex.join(["jump", *args])
    t0 = time.perf_counter()
    r = run_in(copy, argv)
    TIMES[shown] = time.perf_counter() - t0
    must_pass(name, argv, r)
    if args[:1] == ["lerobot-dataset-viz"]:
        assert list((copy / "tmp" / "viz").glob("*.rrd")), "no .rrd written"


@pytest.mark.parametrize("phase", ["flight", "landing"])
def test_gym_make_steps(clone, phase):
    copy, _ = clone
    code = (
        "import gymnasium as gym, pipeline; "
        f"e = gym.make('OneLegJump-v0', phase={phase!r}); "
        "e.reset(seed=0); e.step(e.action_space.sample())"
    )
    t0 = time.perf_counter()
    r = run_in(copy, [sys.executable, "-c", code])
    TIMES[f"gym.make('OneLegJump-v0', phase={phase!r}) + reset + step"] = time.perf_counter() - t0
    must_pass(f"gym.make {phase}", [sys.executable, "-c", code], r)
