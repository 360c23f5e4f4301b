"""``jump env info``: the robot and its batched MuJoCo environment."""

from __future__ import annotations

import json

import typer
from rich.table import Table

from pipeline.cli import app, console, user_errors

env_app = typer.Typer(help="The robot and its batched MuJoCo environment.", no_args_is_help=True)
app.add_typer(env_app, name="env")


@env_app.command("info")
@user_errors
def env_info(
    as_json: bool = typer.Option(False, "--json", help="Print JSON instead of tables."),
) -> None:
    """Print the robot's dimensions, masses, torque limits and the 22-d state layout."""
    from pipeline.robot.info import robot_info

    info = robot_info()
    if as_json:
        console.print_json(json.dumps(info))
        return
    console.print(f"[bold]MJCF[/] {info['mjcf']}")
    console.print(
        f"total mass {info['total_mass_kg']:.1f} kg, standing top height "
        f"{info['standing_top_height_m']:.2f} m, physics dt {info['physics_timestep_s']} s"
    )
    t = Table(title="joints (actuated, torque-controlled)")
    for col in ("#", "joint", "range (rad)", "torque limit (N m)"):
        t.add_column(col)
    for i, j in enumerate(info["joints"], start=1):
        lo, hi = info["joint_ranges_rad"][j]
        t.add_row(str(i), j, f"[{lo:+.2f}, {hi:+.2f}]", f"{info['torque_limits_Nm'][j]:.0f}")
    console.print(t)
    t = Table(title="bodies")
    t.add_column("body")
    t.add_column("mass (kg)")
    for b, m in info["body_masses_kg"].items():
        t.add_row(b, f"{m:.2f}")
    console.print(t)
    console.print(
        "segment lengths (m): " + ", ".join(f"{k} {v}" for k, v in info["segment_lengths_m"].items())
    )
    console.print("state s_t (22): " + " ".join(f"{i}:{n}" for i, n in enumerate(info["state_layout"])))
    console.print(f"action a_t (6): {info['action']}")
