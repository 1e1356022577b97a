"""The reproduction's run identities: a run's spec, the tuning grid, section 5.3's runs.

What the runs (:mod:`adaptarm.experiments.paper`), their variants under each open
reading (:mod:`adaptarm.experiments.sensitivity`) and the verdicts
(:mod:`adaptarm.experiments.verdicts`) all name: :class:`RunSpec`, the grid's ids, the
sampling bands and horizons of section 5.3 and their ids.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["BANDS", "GRID", "GRID_NOISE", "LONG_N1", "LONG_N2", "RunSpec", "band_id",
           "grid_c0", "grid_gamma", "grid_ids"]


@dataclass(frozen=True)
class RunSpec:
    """One run of the reproduction.

    Attributes
    ----------
    id : str
        File-safe identifier (``runs/<id>.nc``, a row of ``metrics.csv``).
    scenario : str
        Built-in scenario it starts from.
    label : str
        Legend text.
    group : str
        ``"5.1"`` or ``"5.2"``: the experiment whose conditions it keeps.
    changes : dict
        Dotted-field changes applied to the scenario.
    """

    id: str
    scenario: str
    label: str
    group: str
    changes: dict = field(default_factory=dict)


#: Constant periods a hair from T_0 = 0.6 ms [s]: how much the sample grid alone moves
#: the metrics (the verdicts' noise band, :func:`adaptarm.experiments.verdicts.noise_band`).
GRID_NOISE = (5.99e-4, 6.01e-4, 6.05e-4)

#: The tuning grid of claims 1 and 5: j = 0..6 decades of each side's adaptation-rate
#: knob from its untuned value, c_0 = 5e6 / 10^j for (13), Gamma = 10^j I for Craig.
GRID = tuple(range(7))


def grid_c0(j: int) -> float:
    """c_0 of grid point ``j`` [units of ||W F W^T||]."""
    return 5e6 / 10.0**j


def grid_gamma(j: int) -> float:
    """Craig's scalar Gamma of grid point ``j``."""
    return 10.0**j


def grid_ids(group: str) -> tuple[list[str], list[str]]:
    """Run ids of the tuning grid of ``group``: (paper's loop, Craig), j = 0 first."""
    return ([f"{group}-unsupervised"] + [f"{group}-unsupervised-c0-{grid_c0(j):g}"
                                         for j in GRID[1:]],
            [f"{group}-craig-gamma-{grid_gamma(j):g}" for j in GRID])


#: Half-widths of the sampling band of the "+-20 %" claim (section 5.3, item 3):
#: [T_min, T_max] = T_0 (1 -+ b), under Fig. 10's conditions (the paper's own band,
#: [0.5, 0.7] ms, is b = 1/6: 5.2-fig10-adaptive).
BANDS = (0.1, 0.2, 0.3, 0.5)
#: Correction horizons of the "longer horizons deteriorate" claim (N2 = 0, adaptive
#: sampling as in Fig. 11); with those of Figs 10-12 they cover N1 = 0..6, 9, 12.
LONG_N1 = (2, 4, 9, 12)
#: Prediction horizons at N1 = 2 of the same claim: N2 <= N1 against N2 > N1.
LONG_N2 = (1, 2, 4, 6)


def band_id(b: float) -> str:
    """Run id of the sampling band T_0 (1 -+ b)."""
    return f"5.2-band-{round(b * 100)}pct"
