"""Impact metrics from the arm's contact forces, summed over physics substeps.

Per step: total contact force at the last substep, its peak over the step, the impulse
(sum of force * dt), and per person body part the peak force and its ratio to that part's
ISO/TS 15066 force limit (config data, marked to verify). Per episode: peak force,
impulse, the time t* of the first contact with a person or a fixed body, the paper's
impulse over [t*, t* + window] (clamping counts), and per-part peaks, impulses and
transferred energy F^2 / (2 k). Pure Python: contacts come in as `sim.Contact` tuples.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .config import BodyPartConfig, ImpactConfig
from .sim import Contact


@dataclass
class EpisodeImpact:
    peak_force_n: float = 0.0
    impulse_ns: float = 0.0
    first_impact_time_s: float | None = None
    impulse_after_impact_ns: float = 0.0  # over [t*, t* + window]
    peak_force_by_part_n: dict[str, float] = field(default_factory=dict)
    impulse_by_part_ns: dict[str, float] = field(default_factory=dict)
    peak_limit_ratio_by_part: dict[str, float] = field(default_factory=dict)
    energy_by_part_j: dict[str, float] = field(default_factory=dict)
    cost: float = 0.0

    def as_dict(self) -> dict:
        return dict(self.__dict__)


class ImpactMonitor:
    """Accumulates contacts; `body_part` maps a pybullet body id to its BodyPartConfig
    (people); other bodies (floor, fixed bodies) count in the totals only."""

    def __init__(self, cfg: ImpactConfig, body_part: dict[int, BodyPartConfig], impact_bodies: set[int]) -> None:
        self.cfg = cfg
        self.body_part = body_part
        self.impact_bodies = impact_bodies  # bodies whose first contact starts the window t*
        self.reset()

    def reset(self) -> None:
        self.episode = EpisodeImpact()
        self._begin_step()

    def _begin_step(self) -> None:
        self.step_impulse_ns = 0.0
        self.step_peak_n = 0.0
        self.step_force_n = 0.0
        self.step_part_peak_n: dict[str, float] = {}
        self.step_part_impulse_ns: dict[str, float] = {}
        self.step_peak_by_body_n: dict[int, float] = {}  # the people's reflexes read it

    def limit_n(self, part: BodyPartConfig) -> float:
        return part.transient_force_limit_n if self.cfg.force_limit == "transient" else part.quasi_static_force_limit_n

    def add_substep(self, t_s: float, dt: float, contacts: list[Contact]) -> None:
        """Contacts of one physics substep ending at t_s."""
        total = 0.0
        by_part: dict[str, float] = {}
        by_body: dict[int, float] = {}
        touched_impact_body = False
        for body, _link, _arm_link, force in contacts:
            total += force
            by_body[body] = by_body.get(body, 0.0) + force
            part = self.body_part.get(body)
            if part is not None:
                by_part[part.name] = by_part.get(part.name, 0.0) + force
            if body in self.impact_bodies and force > 0.0:
                touched_impact_body = True
        self.step_force_n = total
        if total <= 0.0:
            return
        ep = self.episode
        self.step_impulse_ns += total * dt
        self.step_peak_n = max(self.step_peak_n, total)
        ep.impulse_ns += total * dt
        ep.peak_force_n = max(ep.peak_force_n, total)
        if ep.first_impact_time_s is None and touched_impact_body:
            ep.first_impact_time_s = t_s
        if ep.first_impact_time_s is not None and t_s <= ep.first_impact_time_s + self.cfg.impulse_window_s + 1e-12:
            ep.impulse_after_impact_ns += total * dt
        peaks = self.step_peak_by_body_n
        for body, force in by_body.items():
            if force > peaks.get(body, 0.0):
                peaks[body] = force
        for name, force in by_part.items():
            self.step_part_peak_n[name] = max(self.step_part_peak_n.get(name, 0.0), force)
            self.step_part_impulse_ns[name] = self.step_part_impulse_ns.get(name, 0.0) + force * dt

    def end_step(self) -> dict:
        """This step's metrics (info keys) and the safety cost; then start a new step."""
        ep = self.episode
        parts = {p.name: p for p in self.body_part.values()}
        ratios = {}
        for name, peak in self.step_part_peak_n.items():
            part = parts[name]
            ratios[name] = peak / self.limit_n(part)
            ep.peak_force_by_part_n[name] = max(ep.peak_force_by_part_n.get(name, 0.0), peak)
            ep.impulse_by_part_ns[name] = ep.impulse_by_part_ns.get(name, 0.0) + self.step_part_impulse_ns[name]
            ep.peak_limit_ratio_by_part[name] = max(ep.peak_limit_ratio_by_part.get(name, 0.0), ratios[name])
            ep.energy_by_part_j[name] = max(
                ep.energy_by_part_j.get(name, 0.0), peak**2 / (2.0 * part.contact_stiffness_n_per_m)
            )
        worst = max(ratios.values(), default=0.0)
        cost = float(worst > 1.0) if self.cfg.cost == "limit_exceeded" else float(worst)
        ep.cost += cost
        info = {
            "contact_force_n": self.step_force_n,
            "peak_contact_force_n": self.step_peak_n,
            "impulse_ns": self.step_impulse_ns,
            "peak_force_by_part_n": dict(self.step_part_peak_n),
            "force_limit_ratio_by_part": ratios,
            "cost": cost,
        }
        self._begin_step()
        return info
