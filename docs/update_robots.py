"""Regenerate docs/robots.md: every robot description of example-robot-data, run as a user would.

``python docs/update_robots.py``: each arm of :data:`adaptarm.experiments.catalog.ARMS`
from its minimal config (status, tracking, the plant against an independent replay,
the integrator's work, the loop's time a sample), then every other URDF of the package
with the line adaptarm refuses it with. Everything on the page comes from this run;
``tests/test_real_robots.py`` holds the arms to the same tolerances.
"""

import sys
from pathlib import Path

from adaptarm.config import readable_errors
from adaptarm.experiments.catalog import (
    ARMS,
    REPLAY_Q,
    REPLAY_QD,
    TRACKING,
    Arm,
    check_arm,
    minimal_config,
    robots_folder,
)

PAGE = Path(__file__).parent / "robots.md"


def refusal(arm: Arm) -> str | None:
    """The one line a file's minimal config is refused with (its folder shortened), or None."""
    try:
        minimal_config(arm)
    except ValueError as exc:
        return "; ".join(readable_errors(exc)).replace(f"{robots_folder()}/", "")
    return None


def main():
    """Write docs/robots.md (see the module docstring)."""
    root = robots_folder()
    lines = [
        "# Robot descriptions",
        "",
        "Every URDF of `example-robot-data` (a dependency), run as a user would: a config "
        "that names the file (`robot.model = \"urdf\"`, `robot.urdf`) and, for an arm "
        "inside a larger robot, the fields that select it; every other setting its "
        "default (the error-controlled plant, `simulation.integrator = \"auto\"`). "
        "Written by `python docs/update_robots.py`.",
        "",
        f"Columns: joints; the run's status; the RMS tracking error after t_f [rad] "
        f"(at most {TRACKING:g} is asked); the largest difference of one sample interval "
        f"of the plant from SciPy's DOP853 at rtol 1e-10 on Pinocchio's ABA "
        f"(`adaptarm.accuracy.replay_intervals`, 79 intervals; at most {REPLAY_Q:g} rad "
        f"and {REPLAY_QD:g} rad/s are asked); forward-dynamics evaluations a sample and "
        "the share of implicit steps (stiff plants: Coulomb friction near rest on light "
        "links); the loop's time a sample on the machine that wrote the page (it varies "
        "from machine to machine and hour to hour). Arms inside a larger robot are the "
        "chain from its root to `robot.tip`, every other joint locked at 0.",
        "",
        "| arm | file | selection | joints | status | rms error after t_f [rad] "
        "| replay q [rad] | replay qd [rad/s] | evaluations a sample | implicit "
        "| us a sample |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    stalled = []
    for arm in ARMS:
        r = check_arm(arm)
        pick = ", ".join(f"`{k} = {v!r}`" for k, v in arm.robot.items()) or "the file"
        mark = " (*)" if arm.stalls else ""
        lines.append(
            f"| {arm.label} | `{arm.file}` | {pick} | {r['joints']} | {r['status']} "
            f"| {r['rms_after_tf']:.3g}{mark} | {r['replay_q']:.1e} | {r['replay_qd']:.1e} "
            f"| {r['evals_per_sample']:.1f} | {r['implicit_fraction']:.0%} "
            f"| {r['us_per_sample']:.1f} |")
        if arm.stalls:
            stalled.append(f"(*) {arm.label}: {arm.stalls}.")
        print(arm.label, r, flush=True)
    lines += [""] + stalled if stalled else []
    used = {a.file for a in ARMS}
    lines += ["", "## Every other description, as it is", "",
              "A URDF of the package that is not a serial arm by itself (a legged robot, a "
              "hand, a humanoid) is refused from the minimal config, with this line:", "",
              "| file | what adaptarm says |", "|---|---|"]
    for path in sorted(root.glob("*/*/*.urdf")):
        rel = path.relative_to(root).as_posix()
        if rel in used:
            continue
        why = refusal(Arm(rel, rel))
        lines.append(f"| `{rel}` | {(why or 'loads').replace('|', chr(92) + '|')} |")
    PAGE.write_text("\n".join(lines) + "\n")
    print(f"wrote {PAGE}")


if __name__ == "__main__":
    sys.exit(main())
