"""The oil's pseudo-species every evaporating unit declares (names the `chemicals`
library knows and their mole fractions in fresh oil; no composition is published in the
seeds: a base oil as six n-alkanes from C22 to C36, mole fractions 2, 8, 25, 30, 25, 10 %,
light ends the size of a 10W base stock's, Noack-type volatility)."""
from __future__ import annotations

import numpy as np

from ...physics import liner_vapor as lv
from ..interface import parameter

N_SPECIES = 6
DEFAULT_SPECIES = "docosane, tetracosane, hexacosane, octacosane, dotriacontane, hexatriacontane"
DEFAULT_X = (0.02, 0.08, 0.25, 0.30, 0.25, 0.10)

SPECIES = (
    parameter("species", DEFAULT_SPECIES, None, f"Oil pseudo-species (names the chemicals "
              f"library knows), comma-separated, 1 to {N_SPECIES}"),
    *(parameter(f"x{k}", x, None, f"Mole fraction of species {k} in fresh oil", min=0.0, max=1.0)
      for k, x in enumerate(DEFAULT_X, start=1)),
)


def species_names(slave) -> list[str]:
    return [n.strip() for n in slave.species.split(",") if n.strip()]


def species_problems(slave) -> list[str]:
    """What is wrong with the species and their fractions, one line each."""
    problems = []
    names = species_names(slave)
    if len({n.lower() for n in names}) != len(names):
        problems.append(f"species = {slave.species!r} names a species twice; valid: each once")
    if not 1 <= len(names) <= N_SPECIES:
        problems.append(f"species = {slave.species!r} names {len(names)} species; valid: 1 to "
                        f"{N_SPECIES}")
    x = np.array([getattr(slave, f"x{k}") for k in range(1, N_SPECIES + 1)])
    if any(x[len(names):] > 0):
        problems.append(f"x{len(names) + 1}..x{N_SPECIES} must be 0: only {len(names)} species named")
    if abs(x[:len(names)].sum() - 1.0) > 1e-6:
        problems.append(f"mole fractions x1..x{len(names)} sum to {x[:len(names)].sum():.6g}; "
                        f"valid: 1 (within 1e-6)")
    for n in names:
        try:
            lv.species_from_library(n)
        except ValueError as err:
            problems.append(f"species: {err}")
    return problems


def species_data(slave):
    """(Species of the library, mole fractions in fresh oil) of the named species."""
    names = species_names(slave)
    return ([lv.species_from_library(n) for n in names],
            np.array([getattr(slave, f"x{k}") for k in range(1, len(names) + 1)]))
