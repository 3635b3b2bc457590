"""The effective mass of the tool's z axis on the door (docs/impedance-selection.md, "The effective mass").

Two ways to the same number:

- computed: the operational-space mass along the tool's z axis of the whole door scene as MuJoCo holds it
  (safedoor._core.door_scene_dynamics): the arm's mass matrix (the tool's 0.3 kg included, no armature) and
  the door held by the rigid grip, every direction but z free of force, as the controller leaves them (15);
- identified: a lockstep run of the controller pulling the free door (no box) with a step of the commanded
  speed along z, the velocity's ringing fitted with a damped oscillation.

The breakdown says where the mass comes from: the arm alone (FRI's massMatrix and jacobian: the tool free in
its other five directions), the arm moving with the door (its twist tied to the door's turn by the grip) and
the door's inertia about its hinge seen at the handle.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from safedoor import _core
from safedoor.door.scene import KEY
from safedoor.paths import ROOT

DOOR_MASS_KG = KEY["door_mass"]["default"]  # the door key's default (door_keys.hpp), the emulator's door


def _mobility(m: np.ndarray, g: np.ndarray | None) -> np.ndarray:
    """M^-1, or with the constraint rows g (g qdd = 0) the constrained M^-1 - M^-1 g^T (g M^-1 g^T)^-1 g M^-1."""
    mi = np.linalg.inv(m)
    if g is None:
        return mi
    mg = mi @ g.T
    return mi - mg @ np.linalg.solve(g @ mg, mg.T)


@dataclass
class AxisMass:
    """Masses (kg) seen by a force along the tool's z axis at the TCP, at one configuration."""

    door_angle_deg: float
    arm_free: float        # the arm alone, the tool free in its other 5 directions (FRI's M and J)
    arm_on_door: float     # the arm with its tool's twist tied to the door's turn (the grip), self-motion free
    door: float            # the door's inertia about the hinge, seen at the TCP along z
    total: float           # the whole scene, grip as a constraint: the mass the controller's z axis moves
    arm_locked_sideways: float  # the arm alone, the TCP kept on its z line (free to turn)
    arm_locked_pure_z: float    # the arm alone, the tool moving along z only (no turn, nothing sideways)
    lever_m: float         # the TCP's distance from the hinge axis
    alignment: float       # cos of the angle between the tool's z axis and the TCP's path round the hinge


def axis_mass(hinge: str, door_width_m: float, door_angle_rad: float, arm_q=None,
              door_mass_kg: float = DOOR_MASS_KG) -> AxisMass:
    """At arm_q, or (None) at the scene's start configuration for the door open by door_angle_rad."""
    s = _core.door_scene_dynamics(str(ROOT / "models"), hinge, door_width_m, door_mass_kg, door_angle_rad,
                                  None if arm_q is None else np.asarray(arm_q, float))
    m, jac, grip = s["mass_matrix"], s["tcp_jacobian"], s["grip_jacobian"]
    arm = list(s["arm_dofs"])
    z = s["tcp_rotation"][:, 2]                       # the tool's z axis, world
    j_z = z @ jac[:3]                                 # 1 x nv: the TCP's velocity along z
    total = 1.0 / (j_z @ _mobility(m, grip) @ j_z)

    m_arm, j_arm = m[np.ix_(arm, arm)], jac[:, arm]
    arm_free = 1.0 / (j_z[arm] @ np.linalg.solve(m_arm, j_z[arm]))
    # The TCP kept on its z line (the two other linear directions as constraints), and kept from turning too.
    rot = s["tcp_rotation"]
    sideways = rot[:, :2].T @ j_arm[:3]
    arm_locked_sideways = 1.0 / (j_z[arm] @ _mobility(m_arm, sideways) @ j_z[arm])
    arm_locked_pure_z = 1.0 / (j_z[arm] @ _mobility(m_arm, np.vstack([sideways, j_arm[3:]])) @ j_z[arm])
    # Tied to the door: the TCP's twist per unit speed along z when the door turns (axis a through anchor c):
    # angular a, linear a x (p - c), scaled so that its z component is 1; the arm's 6x6 operational-space
    # inertia Lambda = (J M^-1 J^T)^-1 along it (the self-motion takes the least kinetic energy).
    a, c, p = s["hinge_axis"], s["hinge_anchor"], s["tcp_position"]
    v = np.cross(a, p - c)
    lever = float(np.linalg.norm(v))
    along = float(z @ v)
    twist = np.concatenate([v, a]) / along
    lam = np.linalg.inv(j_arm @ np.linalg.solve(m_arm, j_arm.T))
    arm_on_door = float(twist @ lam @ twist)
    h = s["hinge_dof"]
    door = float(m[h, h]) / along ** 2
    return AxisMass(math.degrees(door_angle_rad), float(arm_free), arm_on_door, door, float(total),
                    float(arm_locked_sideways), float(arm_locked_pure_z), lever, along / lever)


@dataclass
class Ringing:
    """The tool's velocity after a step of the commanded speed, fitted as v_ss + A e^(-σt) cos(ω_d t + φ)."""

    stiffness: float
    damping: float
    period_s: float            # T_d = 2π / ω_d, the period one sees
    decay_per_s: float         # σ
    omega_n: float             # sqrt(ω_d² + σ²)
    zeta: float                # σ / ω_n
    mass_from_period: float    # K (T_d / 2π)²: the damped period read as if undamped
    mass: float                # K / ω_n²: the undamped natural frequency's mass
    damping_identified: float  # 2 σ m: all damping along z (B and the joints', the hinge's)
    samples: int
    rms_mps: float             # the fit's residual
    q_start: np.ndarray        # the arm's joints and the door's angle at the motion start ...
    angle_start_rad: float
    q_mid: np.ndarray          # ... and half-way through the fitted window
    angle_mid_rad: float


def fit_ringing(t: np.ndarray, v: np.ndarray) -> tuple[float, float, float]:
    """(ω_d, σ, rms residual) of v(t) = c0 + c1 t + e^(-σt) (a cos ω_d t + b sin ω_d t), least squares: the
    linear coefficients solved for each (ω_d, σ), those two searched."""
    t, v = np.asarray(t, float) - t[0], np.asarray(v, float)

    def residual(w: float, s: float) -> float:
        e = np.exp(-s * t)
        a = np.column_stack([np.ones_like(t), t, e * np.cos(w * t), e * np.sin(w * t)])
        coef, *_ = np.linalg.lstsq(a, v, rcond=None)
        return float(np.sqrt(np.mean((a @ coef - v) ** 2)))

    # A coarse grid for the basin (periods from the window's length down to 20 samples), then a pattern
    # search: the best of the 3 x 3 neighbours, the steps halved when the centre is best.
    span = t[-1]
    grid = [(residual(w, s), w, s) for w in np.linspace(2 * math.pi / span, 2 * math.pi * len(t) / (20 * span), 200)
            for s in np.linspace(0.0, 50.0, 26)]
    r, w, s = min(grid)
    dw, ds = 2 * math.pi * len(t) / (20 * span) / 200, 2.0
    while dw > 1e-7 * w or ds > 1e-7:
        r1, w1, s1 = min((residual(w + i * dw, max(s + j * ds, 0.0)), w + i * dw, max(s + j * ds, 0.0))
                         for i in (-1, 0, 1) for j in (-1, 0, 1))
        if r1 < r:
            r, w, s = r1, w1, s1
        else:
            dw, ds = dw / 2, ds / 2
    return w, s, r


def ringing(stiffness: float, damping: float, hinge: str = "right", door_width_m: float = 0.4,
            v_max: float = 0.04, settle_s: float = 0.5, periods: float = 2.0) -> Ringing:
    """A lockstep run on the free door (no box): settle_s holding, then the commanded speed steps to v_max
    along z; the controller's measured z velocity (11), every 1 ms, is fitted by fit_ringing from its first
    peak on (before it, the joints' and the hinge's dry friction hold the arm for some 20 ms while the spring
    winds up) over `periods` expected periods (from a 13 kg guess)."""
    from safedoor.task.link import DOOR_ANGLE, LockstepLink
    from safedoor.door.scene import DoorScene
    from safedoor.task.command import Command
    from safedoor.door.tool import tool_frame

    dt = 0.001
    window = (0.5 + periods) * 2 * math.pi * math.sqrt(13.0 / stiffness)
    tool = tool_frame()
    link = LockstepLink(DoorScene(hinge=hinge, door_width=door_width_m, obstacle_mass=0.0))
    try:
        link.wait_for_command_mode()
        hold = Command.along_z(0.0, stiffness, damping, tool, dt)
        go = Command.along_z(v_max, stiffness, damping, tool, dt)
        t_end = link.now() + settle_s
        while link.now() < t_end:
            link.send(hold)
            link.advance(dt)
        q_port, angle_port = link._port("LWRSim", "truthJntPos"), link._port(*DOOR_ANGLE)
        q0, a0 = np.array(q_port.read()), float(angle_port.read())
        v, qs, angles = [], [], []
        for _ in range(int(round(window / dt))):
            link.send(go)
            link.advance(dt)
            v.append(float(link.tool_state().twist[2]))
            qs.append(np.array(q_port.read()))
            angles.append(float(angle_port.read()))
    finally:
        link.close()
    first = int(np.argmax(v[: len(v) // 2]))
    t = dt * np.arange(len(v))
    omega_d, sigma, rms = fit_ringing(t[first:], np.array(v[first:]))
    omega_n = math.hypot(omega_d, sigma)
    mass = stiffness / omega_n ** 2
    mid = (first + len(qs)) // 2
    return Ringing(stiffness, damping, 2 * math.pi / omega_d, sigma, omega_n, sigma / omega_n,
                   stiffness / omega_d ** 2, mass, 2 * sigma * mass, len(v) - first, rms, q0, a0, qs[mid],
                   angles[mid])
