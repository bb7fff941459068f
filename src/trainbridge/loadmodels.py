"""Load models: the train as moving forces or as vehicles coupled through the wheelsets.

Every model is reduced to one `CouplingSystem`: wheelsets (one per axle) and vehicle *units*,
small constant mass-spring-damper systems with `n_unit_dofs` degrees of freedom measured
downward from static equilibrium. Wheelset w follows the bridge on the span and a rigid track
off it, and is tied to its unit by a primary spring k_w and damper c_w acting on the unit
displacement lever_w . z_u. Its force on the bridge (eq. 9) is

    F_w = F_G,w - M_w V_w'' + k_w (lever_w . z_u - V_w) + c_w (lever_w . z_u' - V_w').

Models (docs/reproduction.md §6):
- ``moving``: F_w = F_G,w; no wheelset inertia, no units.
- ``a``: one unit per bogie, 1 DOF (bogie bounce), car body fixed; frequency = eq. (11).
- ``b``: one unit per bogie, 2 DOF: bogie M1 and half the car body M2/2 over Kvv, Cvv.
- ``c``: one unit per car, 3 DOF [front bogie, car body, rear bogie], eqs. (5)-(8).
- ``d``: one unit per car, 6 DOF, the 2-D multibody car that pitches: [front bogie bounce,
  front bogie pitch, car body bounce, car body pitch, rear bogie bounce, rear bogie pitch];
  primary springs at each wheelset (a / 2 ahead of and behind its bogie's centre, a the
  wheelbase), secondary at each bogie pivot (L_p / 2 from the body's centre). Pitch theta is
  positive when the front goes down, so a point xi ahead of a centre moves z + xi theta.
  The pitch inertias are not in the paper: a train file may give them
  (`car_body_pitch_inertia`, `bogie_pitch_inertia`), else `pitch_inertias` estimates them.
The car-body weight is always part of F_G; the units carry only the dynamic part.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trainbridge.errors import InputError
from trainbridge.trains import Train, VehicleType

MODELS = ("moving", "a", "b", "c", "d")
MODEL_LABELS = {
    "moving": "moving load",
    "a": "vehicle model a (1 DOF per bogie)",
    "b": "vehicle model b (2 DOF per bogie)",
    "c": "vehicle model c (3 DOF per car)",
    "d": "vehicle model d (6 DOF per car: bounce and pitch)",
}
#: The pitch inertias' estimate (model d): the car body as a uniform slender body over
#: the car length, J2 = M2 L^2 / 12; a bogie as a uniform frame over its wheelbase plus
#: BOGIE_OVERHANG at each end, J1 = M1 (a + 2 BOGIE_OVERHANG)^2 / 12 (the tool's choice;
#: docs/reproduction.md shows how much the results depend on them)
BOGIE_OVERHANG = 0.5  # m


def pitch_inertias(v: VehicleType) -> tuple[float, float]:
    """(J1 bogie, J2 car body) in kg m^2: the train file's `bogie_pitch_inertia` and
    `car_body_pitch_inertia` where given, else estimated as in BOGIE_OVERHANG's comment."""
    bogie_length = v.bogie_wheelbase + 2 * BOGIE_OVERHANG
    j1 = v.bogie_pitch_inertia
    j2 = v.car_body_pitch_inertia
    return (v.bogie_mass * bogie_length**2 / 12.0 if j1 is None else j1,
            v.car_body_mass * v.length**2 / 12.0 if j2 is None else j2)  # fmt: skip


def pitch_inertia_source(train: Train) -> str:
    """Which pitch inertias vehicle model d uses for `train`: the train file's, estimated,
    or some of each (for a summary)."""
    given = [(v.car_body_pitch_inertia is not None, v.bogie_pitch_inertia is not None)
             for v in train.vehicles.values()]  # fmt: skip
    if all(a and b for a, b in given):
        return "from the train file"
    body, bogie = "M2 d^2 / 12", f"M1 (b + {2 * BOGIE_OVERHANG:g} m)^2 / 12"  # pitch_inertias
    if not any(a or b for a, b in given):
        return f"estimated (car body {body}, bogie {bogie}: the train file gives none)"
    return f"from the train file where given, else estimated ({body}, {bogie})"


@dataclass(frozen=True)
class CouplingSystem:
    """Arrays the integrator needs; n_w wheelsets, n_u units of n_d DOFs each (SI units)."""

    axle_offset: np.ndarray  # (n_w,) m behind the first axle
    axle_load: np.ndarray  # (n_w,) N, static F_G
    wheel_mass: np.ndarray  # (n_w,) kg, M_w
    wheel_stiffness: np.ndarray  # (n_w,) N/m, primary k_w
    wheel_damping: np.ndarray  # (n_w,) N s/m, primary c_w
    wheel_unit: np.ndarray  # (n_w,) int, unit index, -1 for none
    wheel_lever: np.ndarray  # (n_w, n_d) unit displacement seen by the primary spring
    unit_mass: np.ndarray  # (n_u, n_d, n_d) kg
    unit_damping: np.ndarray  # (n_u, n_d, n_d) N s/m, primary dampers included
    unit_stiffness: np.ndarray  # (n_u, n_d, n_d) N/m, primary springs included
    dof_names: tuple[str, ...] = ()
    #: (n_z, n_p): the car-body displacements at the points read for comfort from the units'
    #: displacements (every body's centre; a pitching body also above its bogie pivots)
    body_readout: np.ndarray | None = None

    @property
    def n_unit_dofs(self) -> int:
        return int(self.wheel_lever.shape[1])


def _unit_matrices(model: str, v: VehicleType) -> list[tuple[np.ndarray, ...]]:
    """(M, C, K, levers of the four wheelsets) of the units of one vehicle."""
    m1, m2 = v.bogie_mass, v.car_body_mass
    kv, cv, kvv, cvv = (
        v.primary_stiffness,
        v.primary_damping,
        v.secondary_stiffness,
        v.secondary_damping,
    )
    if model == "a":
        mat = np.array([[1.0]])
        lever = np.array([1.0])
        one = (m1 * mat, (2 * cv + cvv) * mat, (2 * kv + kvv) * mat, [lever, lever])
        return [one, one]
    if model == "b":

        def two(p, s):
            return np.array([[2 * p + s, -s], [-s, s]])

        lever = np.array([1.0, 0.0])
        one = (np.diag([m1, m2 / 2]), two(cv, cvv), two(kv, kvv), [lever, lever])
        return [one, one]
    if model == "c":

        def three(p, s):  # eq. (6); the damping matrix has the same form
            return np.array([[2 * p + s, -s, 0.0], [-s, 2 * s, -s], [0.0, -s, 2 * p + s]])

        front, rear = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
        return [(np.diag([m1, m2, m1]), three(cv, cvv), three(kv, kvv), [front, front, rear, rear])]
    if model == "d":
        j1, j2 = pitch_inertias(v)
        half_a, half_p = v.bogie_wheelbase / 2, v.bogie_pivot_distance / 2

        def six(p, s):  # the potential energy's Hessian; damping of the same form
            k = np.zeros((6, 6))
            for b, xi in ((0, half_p), (4, -half_p)):  # secondary: bogie b at xi on the body
                arm = np.zeros(6)
                arm[b], arm[2], arm[3] = 1.0, -1.0, -xi
                k += s * np.outer(arm, arm)
                for w_xi in (half_a, -half_a):  # primary: wheelsets, anchored at the rail
                    arm = np.zeros(6)
                    arm[b], arm[b + 1] = 1.0, w_xi
                    k += p * np.outer(arm, arm)
            return k

        def lever(b, xi):
            out = np.zeros(6)
            out[b], out[b + 1] = 1.0, xi
            return out

        levers = [lever(0, half_a), lever(0, -half_a), lever(4, half_a), lever(4, -half_a)]
        return [(np.diag([m1, j1, m2, j2, m1, j1]), six(cv, cvv), six(kv, kvv), levers)]
    raise InputError(f"unknown load model '{model}' (accepted: {', '.join(MODELS)})")


def assemble(model: str, train: Train) -> CouplingSystem:
    """The coupling system of `train` under load model `model` (one of MODELS)."""
    if model not in MODELS:
        raise InputError(f"unknown load model '{model}' (accepted: {', '.join(MODELS)})")
    if model != "moving" and not hasattr(train, "vehicles"):
        raise InputError(
            f"model '{model}' needs vehicle data; train '{train.name}' is axle "
            "loads only (use --model moving, or a train file with vehicles)"
        )
    offsets, loads = train.axle_offsets, train.axle_loads
    n_w = offsets.size
    if model == "moving":
        zeros = np.zeros(n_w)
        return CouplingSystem(
            offsets, loads, zeros, zeros, zeros,
            np.full(n_w, -1, dtype=np.int64), np.zeros((n_w, 1)),
            np.zeros((0, 1, 1)), np.zeros((0, 1, 1)), np.zeros((0, 1, 1)),
        )  # fmt: skip
    masses, damping, stiffness, levers, units = [], [], [], [], []
    wheel_m, wheel_k, wheel_c, names = [], [], [], []
    readout: list[tuple[int, ...]] = []
    n_dofs = 0
    dof_labels = {"a": ["bogie"], "b": ["bogie", "half_body"], "c": ["bogie1", "body", "bogie2"],
                  "d": ["bogie1", "bogie1_pitch", "body", "body_pitch", "bogie2",
                        "bogie2_pitch"]}  # fmt: skip
    for i, vehicle in enumerate(train.sequence):
        unit_list = _unit_matrices(model, vehicle)
        per_unit = 4 // len(unit_list)
        for j, (m, c, k, lev) in enumerate(unit_list):
            u = len(masses)
            masses.append(m)
            damping.append(c)
            stiffness.append(k)
            levers.extend(lev)
            units.extend([u] * per_unit)
            names.extend(f"car{i + 1}_{'' if model in 'cd' else f'unit{j + 1}_'}{d}"
                         for d in dof_labels[model])  # fmt: skip
        readout.extend(_body_points(model, vehicle, n_dofs, len(dof_labels[model])))
        n_dofs += len(unit_list) * len(dof_labels[model])
        wheel_m.extend([vehicle.wheelset_mass] * 4)
        wheel_k.extend([vehicle.primary_stiffness] * 4)
        wheel_c.extend([vehicle.primary_damping] * 4)
    return CouplingSystem(
        axle_offset=offsets,
        axle_load=loads,
        wheel_mass=np.array(wheel_m),
        wheel_stiffness=np.array(wheel_k),
        wheel_damping=np.array(wheel_c),
        wheel_unit=np.array(units, dtype=np.int64),
        wheel_lever=np.array(levers),
        unit_mass=np.array(masses),
        unit_damping=np.array(damping),
        unit_stiffness=np.array(stiffness),
        dof_names=tuple(names),
        body_readout=_readout_matrix(readout, n_dofs),
    )


def _body_points(model: str, v: VehicleType, first: int, per_unit: int) -> list[tuple]:
    """(dof, weight, dof, weight) pairs of one vehicle's car-body read points: z_body, and
    for model d z_body +- (L_p / 2) theta_body above the pivots (z at xi is z + xi theta)."""
    if model == "b":
        return [(first + 1, 1.0), (first + per_unit + 1, 1.0)]
    if model == "c":
        return [(first + 1, 1.0)]
    if model == "d":
        half_p = v.bogie_pivot_distance / 2
        return [(first + 2, 1.0), (first + 2, 1.0, first + 3, half_p),
                (first + 2, 1.0, first + 3, -half_p)]  # fmt: skip
    return []


def _readout_matrix(points: list[tuple], n_dofs: int) -> np.ndarray | None:
    if not points:
        return None
    out = np.zeros((n_dofs, len(points)))
    for j, pairs in enumerate(points):
        for dof, weight in zip(pairs[::2], pairs[1::2], strict=True):
            out[dof, j] += weight
    return out
