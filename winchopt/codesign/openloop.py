"""An open-loop bound for the co-designed hardware (issue 17, docs/co-design.md 'Open-loop
bound'): the same realisation with the sea known in advance and a free command, optimised for
the compensation efficiency under the same dynamic constraints.

The free command is the operator line-speed reference v(t) [m/s], linear between knots every
KNOT_STEP seconds, added in front of the co-designed speed loop (which keeps the motion sensor's
measured heave). Any open-loop drum-speed reference the loop can follow is reachable this way,
so the bound covers every reference trajectory with the future sea known, not every swivel
command: the speed loop's own tracking lag stays in it. It is a local optimum (IPOPT from the
known-sea command, known_sea_command; the better of that start and IPOPT's last iterate is kept),
so the efficiency it reaches is attainable. The true bound is at least as high, and the gap
reported is a lower estimate of the gap.
Gradients: CVODES adjoint (reverse) sensitivities through the one realisation (CasADi picks
reverse mode for the few outputs over the many knots).
"""
from __future__ import annotations

from typing import Any

import numpy as np

KNOT_STEP = 0.5
"""Spacing of the free command's knots [s] (a twentieth of the peak period at Tp 10 s)."""
COMMAND_SCALE = 0.05
"""Scale of the knot values [m/s]: the corrections are centimetres per second against a heave
velocity of about 1 m/s, so IPOPT's first L-BFGS steps stay of that size."""


def open_loop_bound(est, variables: dict[str, float], gains, *, seed: int = 11, length: float = 30.0,
                    max_iter: int = 40, settings=None) -> dict[str, Any]:
    """The open-loop bound on realisation ``seed`` for the design ``est`` with the co-designed
    ``variables`` (gas volume, kp, ki, horizon) and the sequential ``gains`` (kx, reference
    scales).  Returns the efficiencies (co-designed controller, open-loop optimum), the gap,
    the constraint values and multipliers, the iterations, the command at the knots [m/s] and
    both runs again on the standard model."""
    import casadi as ca

    from ..dynamics.simulate import jit_workdir
    from ..dynamics.verify import CASE_START
    from .nlp import FEASIBLE_TOL, VARIABLES, IterateLog, dynamic_function, scaled

    req = est.requirements
    t_end = CASE_START + length + 2.0 * req.tp
    knots = int(round(t_end / KNOT_STEP)) + 1
    fun, names, ref, p, g0 = dynamic_function(est, seeds=(seed,), length=length, settings=settings, gains=gains, knots=knots)
    u_design = [scaled(k, variables[k], ref, p.p_max - p.p_min) for k in VARIABLES]
    U = ca.MX.sym("U", knots)
    eff, ks, relief = fun(ca.vertcat(ca.DM(u_design), COMMAND_SCALE * U))[:3]
    need = req.ahc_efficiency
    g = ca.vertcat(need - eff, ks, relief)
    v_max = req.max_line_speed
    log = IterateLog(knots, int(g.numel()))
    with jit_workdir():  # the compiled integrator's adjoint, for the gradients, is compiled here
        solver = ca.nlpsol("openloop", "ipopt", {"x": U, "f": -eff[0], "g": g},
                           {"iteration_callback": log.callback(), "ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.max_iter": max_iter,
                            "ipopt.hessian_approximation": "limited-memory", "ipopt.tol": 1e-6,
                            "ipopt.acceptable_tol": 1e-4, "ipopt.acceptable_iter": 3})
    closed_out = fun(np.concatenate([u_design, np.zeros(knots)]))
    closed = float(closed_out[0])
    # the start: the command that hands the loop the true heave speed in place of the sensor's
    # prediction (v_op - v_measured = -v_heave at every knot: the sensor's lag, noise and scale
    # error removed, the loop's own lag left), the first thing a known sea offers; IPOPT
    # improves on it (a zero start, the controller itself, stalled below it in 40 iterations)
    x0 = known_sea_command(est, variables, gains, seed, length, t_end, knots, settings) / COMMAND_SCALE
    start_out = fun(np.concatenate([u_design, COMMAND_SCALE * x0]))
    with jit_workdir():
        sol = solver(x0=x0, lbx=-v_max / COMMAND_SCALE, ubx=v_max / COMMAND_SCALE, ubg=0.0)
    st = solver.stats()
    x = COMMAND_SCALE * np.array(sol["x"]).ravel()
    lam_g = np.array(sol["lam_g"]).ravel()
    source = "IPOPT"
    # L-BFGS on the knots oscillates: the best feasible iterate it passed (its run evaluated
    # again here) is as attainable as its last one
    it = log.best_feasible(FEASIBLE_TOL)
    if it is not None and it[1] < float(sol["f"]) - 1e-12:
        x, lam_g, source = COMMAND_SCALE * it[2], it[4], f"IPOPT iteration {it[0]}"
    out = fun(np.concatenate([u_design, x]))
    best = float(out[0])
    if source != "IPOPT" and not (np.all(np.array(out[1]).ravel() <= FEASIBLE_TOL)
                                  and np.all(np.array(out[2]).ravel() <= FEASIBLE_TOL) and best >= need):
        x = COMMAND_SCALE * np.array(sol["x"]).ravel()
        lam_g, source = np.array(sol["lam_g"]).ravel(), "IPOPT"
        out = fun(np.concatenate([u_design, x]))
        best = float(out[0])
    # both commands are attainable: an unconverged IPOPT can end below its start, so the bound
    # is the better of the two
    if float(start_out[0]) > best and np.all(np.array(start_out[1]).ravel() <= 0.0) and float(start_out[0]) >= need:
        x, out, best, source = COMMAND_SCALE * x0, start_out, float(start_out[0]), "known-sea start"
    gnames = [f"dyn.ahc.efficiency[{seed}]"] + names + [f"dyn.relief.energy[{seed}]"]
    gv = np.concatenate([[need - best], np.array(out[1]).ravel(), np.array(out[2]).ravel()])  # at the command kept
    lam = lam_g if source.startswith("IPOPT") else np.zeros(len(gv))
    rows = [{"id": n, "value": float(v), "multiplier": float(m)} for n, v, m in zip(gnames, gv, lam)]
    standard = _standard_model_check(est, variables, gains, seed, length, t_end, x, settings)
    return {"seed": seed, "length": length, "knots": knots, "knot_step": KNOT_STEP, "status": str(st["return_status"]),
            "iterations": int(st["iter_count"]), "efficiency_co_design": closed, "efficiency_open_loop": best,
            "efficiency_known_sea_start": float(start_out[0]), "best_command": source,
            "co_design_constraints_max": float(np.max(np.concatenate([np.array(closed_out[1]).ravel(),
                                                                      np.array(closed_out[2]).ravel()]))),
            "gap": best - closed, "command_rms": float(np.sqrt(np.mean(x**2))), "constraints": rows,
            "standard_model": standard, "command": [round(float(v), 6) for v in x]}


def known_sea_command(est, variables, gains, seed, length, t_end, knots, settings=None):
    """The line-speed reference [m/s] at the ``knots`` that replaces the sensor's predicted heave
    speed by the true one in the speed loop's demand: v_op = v_measured - v_heave, sampled from
    the co-designed controller's run on the realisation (model output heave_speed_measured is
    the loop's predicted heave speed, docs/dynamics.md; the drum demand is v_op - v_measured)."""
    from ..dynamics.params import ModelSettings
    from ..dynamics.simulate import simulate
    from .nlp import _scenario, gains_of

    s = (settings or ModelSettings()).replace(mru_seed=int(seed), pump_setpoint=float(variables["pump_setting"]),
                                              smooth_friction=True)
    sc = _scenario(est, (est.requirements.hs, est.requirements.tp), seed, length)
    res = simulate(est, sc, settings=s, gains=gains_of(variables))
    at = np.linspace(0.0, t_end, knots)
    t = np.asarray(res.t)
    return np.interp(at, t, np.asarray(res.signals["heave_speed_measured"]) - np.asarray(res.signals["heave_speed"]))


def _standard_model_check(est, variables, gains, seed, length, t_end, command, settings=None) -> dict[str, Any]:
    """Both runs again on the project's standard model (the laminar/turbulent friction switch,
    the bank as built): the co-designed controller alone and with the open-loop command, their
    compensation efficiencies (dynamics.metrics) and whether each meets every criterion."""
    from dataclasses import replace

    import casadi as ca

    from ..dynamics.params import ModelSettings
    from ..dynamics.simulate import simulate
    from ..dynamics.verify import criteria
    from .nlp import _scenario, gains_of

    s = (settings or ModelSettings()).replace(mru_seed=int(seed), pump_setpoint=float(variables["pump_setting"]))
    sc = _scenario(est, (est.requirements.hs, est.requirements.tp), seed, length)
    at, vals = ca.DM(np.linspace(0.0, t_end, len(command))), ca.DM(command)
    sc_ol = replace(sc, line_speed=lambda t: ca.pw_lin(t, at, vals))
    g = gains_of(variables)
    out = {}
    for name, scen in (("co_design", sc), ("open_loop", sc_ol)):
        res = simulate(est, scen, settings=s, gains=g)
        out[name] = {"efficiency": float(res.metrics["compensation_efficiency"]),
                     "failed": [c["id"] for c in criteria(res, est.requirements) if not c["passed"]]}
    out["gap"] = out["open_loop"]["efficiency"] - out["co_design"]["efficiency"]
    return out
