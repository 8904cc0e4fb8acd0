"""Write docs/outputs.md, the table of a simulation's outputs, from their one
declaration (morphwing.simulation.schema.OUTPUTS).

    python scripts/outputs_table.py
"""

from __future__ import annotations

from pathlib import Path

from morphwing.simulation.schema import markdown_table

HEADER = """# Outputs of a simulation

Every output of `morphwing.simulate` (`result.<name>`, a variable of the
`.nc` file, columns `name[component][unit]` of the `.csv`), with its unit,
components and meaning. Vectors are in body axes F unless named `_ned`;
moments are about O; joint entries are per joint, in `aircraft.joint_names`
order. The table gives a revolute joint's unit; a prismatic joint's follows
from it (rad -> m, rad/s -> m/s, rad/s^2 -> m/s^2, N m -> N; W and J
stay), and every file says which: the CSV header of each column
(`q[left_wing][m]`), the NetCDF variable's `joint_units` attribute when the
joints differ, `result.unit(name, joint)` and `result.joint_types`.
`state` outputs come from the state vector and the actuators, `kernel`
outputs from the flight kernel's evaluation record, `derived` ones are
computed from those for all output times at once.

**Recorded times.** Every `output_dt` (`simulate(..., output_dt=)`,
`morphwing run --output-dt`): by default 10 ms (for the fixed-step RK4, the
multiple of the step nearest it), which resolves the actuators (a natural
frequency of 10 rad/s is sampled 63 times per period) and the flight modes.
The shipped maneuvers step at 10 ms, so every step is recorded. Against a
record every 2.5 ms (`dt = output_dt = 0.0025`), for `flatten` the peak |Q_j|
is the same (it falls on a command instant, which is an output time), the
peak |P_j| within 0.6 % and the energy drawn within 0.2 %. Where a joint
reaches its rate limit (faster actuators, e.g. `omega_scale` 1.4), the step
is split at that instant and the instant recorded twice, with the loads just
before and just after the drop of its acceleration (the loads of all joints
jump there, and a rate-limited motion's peak power lies at one side of the
jump): those times are off the output grid, and `time` repeats there.
Peaks and energies in summaries and `energy_by_phase` are those of the
recorded times; `morphwing sweep` records every step.

**Files.** `result.nc` is NetCDF-4, compressed losslessly (zlib after the
byte shuffle): 4.2 MB for the 60-s `flatten` (6001 times);
`xarray.open_dataset` reads it as the Dataset of `result.to_dataset()`.
`result.csv` (`--format nc,csv`) holds the same values as text, 21 MB for
that run.

**The wake.** A flight on the unsteady lattice (`aero="unsteady"`) keeps the
lattice and its wake at the times `simulate(..., wake_at=[...])` asks for,
in `result.wakes` (by time: a `WakeSnapshot` of the panel corners, ring
circulations, wake nodes and wake ring circulations in NED axes), not in
the files above; `morphwing run --wake-at` writes each as `wake_<t>.vtu`
(ParaView) and `wake_<t>.png`. `result.attrs["wake"]` says how the run's
wake was modelled.

This page is generated from the outputs' one declaration
(`morphwing.simulation.schema`, and `rust/core/src/record.rs` for the kernel's) by
`python scripts/outputs_table.py`.

"""


def main() -> None:
    path = Path(__file__).resolve().parents[1] / "docs" / "outputs.md"
    path.write_text(HEADER + markdown_table())


if __name__ == "__main__":
    main()
