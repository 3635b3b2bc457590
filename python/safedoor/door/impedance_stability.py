"""Where the 1 ms impedance loop of the tool's z axis is stable (docs/impedance-selection.md).

Along z the controller is (12) on one axis: F = K (x_d - x) - B v, with v the backward difference of two
measured poses (11), computed from the measurement of sample k and held over [k, k+1] (zero-order hold) on
the effective mass m of the tool's axis. The sampled loop's characteristic polynomial is

    2 m z (z - 1)^2 + T^2 (z + 1) ((K + B/T) z - B/T) = 0,

stable when its three roots lie inside the unit circle. For small K T^2/m this gives B > K T / 2 (the half
sample of the backward difference eats that much damping) and B < 2 m / T (the damping alone overcorrects
within one sample), and K below about 4 m / T^2 for any B. The range must hold wherever the door is, so m is
the lightest the tool's axis gets on the doors the placement supports.
"""
from __future__ import annotations

import math

import numpy as np

from safedoor import _core

SAMPLE_TIME_S = _core.SAMPLE_TIME_S  # the FRI cycle Δι of the controller (fri_types.hpp kSampleTimeS)
# The tool axis's effective mass on the door: the arm moving with the door plus the door, from MuJoCo's model of
# the scene (safedoor/door/tool_axis_mass.py, scripts/tool_axis_mass.py). 13-14 kg at the motion start of the 0.3 and
# 0.4 m doors (the ringing identifies 12.9-13.3 kg), 20 kg at the 0.5 m door's; it falls as the door opens, to
# 4.7 kg on the 0.5 m door at 90 degrees (the lightest over both hinges, widths 0.3-0.5 m, 0-95 degrees).
TOOL_AXIS_MASS_KG = 4.7


def spectral_radius(k: float, b: float, m: float = TOOL_AXIS_MASS_KG, t: float = SAMPLE_TIME_S) -> float:
    """The largest |root| of the sampled loop's characteristic polynomial (< 1: stable)."""
    c = [2 * m, -4 * m, 2 * m, 0.0]                         # 2 m z (z - 1)^2
    c = np.polyadd(c, t * t * np.polymul([1.0, 1.0], [k + b / t, -b / t]))
    return float(max(abs(np.roots(c))))


def is_stable(k: float, b: float) -> bool:
    return spectral_radius(k, b) < 1.0


def _edge(k: float, stable_b: float, unstable_b: float) -> float:
    """The B between a stable and an unstable damping where the loop turns unstable (bisection)."""
    for _ in range(50):
        mid = (stable_b + unstable_b) / 2
        if is_stable(k, mid):
            stable_b = mid
        else:
            unstable_b = mid
    return stable_b


def stable_damping_range(k: float) -> tuple[float, float]:
    """(B_min, B_max) of the stable dampings at stiffness k; (nan, nan) when no damping makes it stable."""
    m, t = TOOL_AXIS_MASS_KG, SAMPLE_TIME_S
    b_mid = math.sqrt(max(k * t / 2, 1e-9) * 2 * m / t)   # between the two small-K limits
    if not is_stable(k, b_mid):
        return math.nan, math.nan
    b_min = 0.0 if is_stable(k, 0.0) else _edge(k, b_mid, 0.0)
    return b_min, _edge(k, b_mid, 1e3 * m / t)


def max_stable_stiffness() -> float:
    """The largest K for which some damping is stable."""
    lo, hi = 1.0, 1e3 * TOOL_AXIS_MASS_KG / SAMPLE_TIME_S ** 2
    for _ in range(80):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if not math.isnan(stable_damping_range(mid)[0]) else (lo, mid)
    return lo


def instability(k: float, b: float) -> tuple[str, str] | None:
    """Why (k, b) is outside the stable range, naming the range, as (the parameter at fault, the reason):
    "stiffness_n_per_m" when no damping makes k stable, else "damping_ns_per_m"; None when stable.
    StrategyParams.validate raises it as a ParameterError, so every caller (the command lines, the task API,
    the study) refuses it with the same words."""
    if is_stable(k, b):
        return None
    lo, hi = stable_damping_range(k)
    where = (f"the 1 ms impedance loop (T = {SAMPLE_TIME_S * 1e3:g} ms, tool axis mass {TOOL_AXIS_MASS_KG:g} kg) "
             f"is unstable")
    if math.isnan(lo):
        return ("stiffness_n_per_m", f"{where} for K above {max_stable_stiffness():.3g} N/m whatever the damping "
                f"(docs/impedance-selection.md)")
    return ("damping_ns_per_m", f"with stiffness_n_per_m {k:g} {where}; at this K, B must be within "
            f"({lo:.3g}, {hi:.3g}) Ns/m (docs/impedance-selection.md)")


def stability_summary() -> str:
    k_max = max_stable_stiffness()
    lo, hi = stable_damping_range(4000.0)
    return (f"Derived stable range (sample time {SAMPLE_TIME_S * 1e3:g} ms, tool axis mass {TOOL_AXIS_MASS_KG:g} kg): "
            f"K < {k_max:.3g} N/m; at K = 4000 N/m, {lo:.3g} < B < {hi:.3g} Ns/m; in general B > K T/2 and "
            f"B < 2 m/T = {2 * TOOL_AXIS_MASS_KG / SAMPLE_TIME_S:.3g} Ns/m (docs/impedance-selection.md).")
