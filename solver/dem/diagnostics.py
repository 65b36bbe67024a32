"""Read-outs of a floe DEM state: its energy books and a check that the run has not blown
up."""

from __future__ import annotations

import numpy as np
import warp as wp

from .energy import eval_floe_energy


class DivergenceError(RuntimeError):
    """The run blew up (NaN, runaway energy or deep interpenetration)."""


class Diagnostics:
    """Energies and checks of `state` (of `model`); `kinetic` and `potential` hold each
    floe's energy (J) as of the last `energies`."""

    def __init__(self, model, state):
        self.model, self.state = model, state
        self.kinetic = wp.zeros(model.n, dtype=wp.float64, device=model.device)
        self.potential = wp.zeros(model.n, dtype=wp.float64, device=model.device)
        self._floes = state.kernel_views(model)[0]

    def energies(self) -> dict[str, float]:
        """The floes' kinetic, potential (gravity and buoyancy) and elastic energy (J) now,
        and the books since the start (dissipated, work of the bodies; where the stepper
        tracks energy)."""
        md, st = self.model, self.state
        eval_floe_energy(md.device, md.n, self._floes, md.water_law, self.kinetic, self.potential)
        return {"kinetic_j": float(self.kinetic.numpy().sum()),
                "potential_j": float(self.potential.numpy().sum()),
                "elastic_j": float(st.elastic_energy.numpy().sum()),
                "dissipated_j": st.dissipated_j, "body_work_j": st.body_work_j}

    def check(self, time_step_s: float, max_depth_fraction: float = 1.0,
              speed_limit_m_s: float = 10.0, fields=None) -> None:
        """Stop with a clear message on NaN, runaway energy (a floe point faster than
        `speed_limit_m_s`, ten times the study's ship speeds) or deep interpenetration;
        the message quotes `time_step_s`, the step the run takes. `fields`: (slice of the
        floes, name) of each field of a batched model to check, the message naming the
        field and its own floe index; None: every floe, by its index."""
        md, st = self.model, self.state
        x, v, w = st.x.numpy(), st.v.numpy(), st.w.numpy()
        depth = st.max_depth.numpy() / (2.0 * md.host["inradius"]) if md.n else np.zeros(0)
        for floes, name in fields if fields is not None else [(slice(0, md.n), None)]:
            try:
                _check(x[floes], v[floes], w[floes], md.host["radius"][floes], depth[floes],
                       st.time, time_step_s, max_depth_fraction, speed_limit_m_s)
            except DivergenceError as err:
                if name is None:
                    raise
                raise DivergenceError(f"{name}: {err}") from None


def _check(x, v, w, radius, depth, time_s, time_step_s, max_depth_fraction, speed_limit_m_s):
    bad = np.flatnonzero(~np.isfinite(x).all(1) | ~np.isfinite(v).all(1))
    if len(bad):
        raise DivergenceError(f"floe {bad[0]}: position or velocity is not finite at "
                              f"t = {time_s:.6g} s (time step {time_step_s:.3g} s)")
    speed = np.linalg.norm(v, axis=1) + np.linalg.norm(w, axis=1) * radius
    if len(x) and speed.max() > speed_limit_m_s:
        k = int(np.argmax(speed))
        raise DivergenceError(f"floe {k}: runaway energy, moving at {speed[k]:.3g} m/s at "
                              f"t = {time_s:.6g} s (time step {time_step_s:.3g} s); "
                              "reduce the time step")
    # Overlap against the floe's width (twice its inradius; `depth` is that fraction): a
    # soft spring at ship speed (the study's 1000 N/m on a 0.4 m floe at 1.22 m/s) overlaps
    # deeply, v sqrt(m/K) = 10 cm and more when floes are jammed ahead of the hull, which is
    # the law; an overlap as deep as the floe is wide means it is passing through.
    worst = int(np.argmax(depth)) if len(x) else 0
    if len(x) and depth[worst] > max_depth_fraction:
        raise DivergenceError(f"floe {worst}: interpenetration {depth[worst]:.0%} of its "
                              f"width at t = {time_s:.6g} s (time step "
                              f"{time_step_s:.3g} s); reduce the time step")
