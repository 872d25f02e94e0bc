"""Proof obligations per claim kind (arXiv:2603.03891; docs/proofs.md).

Each obligation reads the validated case, runs the checker's own enclosures (``flow.Flow``) and
returns ``(violation, steps)``: a ball containing the violation lhs - rhs *at the witness*
(for a sup-quantity the claim's violation is at least its lower end) and the list of checked
steps.  It raises ``NotProved`` when a step fails and ``Unsupported`` for kinds it cannot take.
"""

from __future__ import annotations

import numpy as np
from flint import arb

from .balls import NotProved, Unsupported, amax, amin
from .flow import Flow, terminal
from .operators import BallCurve, BallOperator
from .periodic import frozen_orbit, krawczyk
from .signals import BallSignal


class Setting:
    """A scenario's operator, signal and K as balls."""

    def __init__(self, sc):
        op, r = sc.build()
        self.sc = sc
        self.op = BallOperator.from_operator(op)
        self.sig = BallSignal(r)
        self.K = arb(sc.K)

    def spec(self, w0):
        m = self.op.m
        if w0 is None:
            return [("on", "r")] * m
        arr = np.atleast_1d(np.asarray(w0, dtype=float))
        if arr.size != m:
            raise Unsupported("an initial state whose size is not the number of play elements")
        return [("w", arb(float(x))) for x in arr]

    def flow(self, u0, spec, t_end):
        return Flow(self.op, self.sig, self.K, u0, spec, t_end).run()

    def period(self):
        T = self.sig.period()
        if T is None:
            raise Unsupported("a claim about a period with an input that has no exact period")
        return T


def state_of(flow, t):
    s = flow.at(t)
    return s["u"], s["w"]


def gap(xa, xb):
    """max-norm |xa - xb| of two states (u, [w_i])."""
    out = abs(xa[0] - xb[0])
    for a, b in zip(xa[1], xb[1]):
        out = out.max(abs(a - b))
    return out


def grid(T, n=32):
    return [arb(float(T.mid())) * k / n for k in range(n + 1)]


# --------------------------------------------------------------------------- T-periodic states


def periodic_state(st: Setting, u0, w0, steps, order: int = 1, label: str = "x_p"):
    """(u0, spec, how): a state whose solution is proved order*T-periodic, equal or next to (u0, w0).

    Rest (e = 0 and r constant), a frozen-memory orbit with H = mean r exactly (``periodic.frozen_orbit``),
    or a Krawczyk box (``periodic.krawczyk``)."""
    T = st.period() * order
    spec = st.spec(w0)
    try:
        fl = st.flow(arb(u0), spec, T)
        if all(p.rest for p in fl.pieces):
            steps.append(f"{label}: e = 0 and r constant over a period: a rest point, exactly periodic")
            return arb(u0), spec, "rest"
    except NotProved:
        pass
    w = None if w0 is None else [float(x) for x in np.atleast_1d(np.asarray(w0, dtype=float))]  # sized by st.spec
    before = len(steps)
    for how, attempt in (("frozen", frozen_orbit), ("krawczyk", krawczyk)):
        got = attempt(st, float(u0), w, order, steps, label)
        if got is not None:
            return got[0], got[1], how
    tried = "; ".join(x.split(": ", 1)[1] for x in steps[before:])
    raise NotProved(f"{label}: no periodic state proved near the stored one (not a rest point, no frozen-memory "
                    f"orbit{'; ' + tried if tried else ''})")


# --------------------------------------------------------------------------- obligations


def _ev(record, key, default=None):
    v = (record.get("evaluation") or {}).get(key, default)
    return default if v is None or isinstance(v, str) else float(v)


def drift(record, case, steps):
    """|r - H| >= delta > 0 with a fixed sign for all t, or on average over every period of r (output bounds of H
    against r, or against its mean): u drifts at K delta."""
    st = Setting(case)
    r_lo, r_hi = st.sig.bounds()
    w_lo, w_hi = st.op.output_bounds()
    cands = []  # (delta, from the mean of r over a period)
    if w_hi is not None:
        cands.append((r_lo - w_hi, False))
    if w_lo is not None:
        cands.append((w_lo - r_hi, False))
    T = st.sig.period()
    if T is not None:
        mean = st.sig.mean()
        if w_hi is not None:
            cands.append((mean - w_hi, True))
        if w_lo is not None:
            cands.append((w_lo - mean, True))
    cands = [c for c in cands if c[0] > 0]
    if not cands:
        raise NotProved("no proven drift: r - H(u) has no proven fixed sign bound")
    delta, on_average = max(cands, key=lambda c: float(c[0].lower().mid()))
    if on_average:
        steps.append("H(u)(t) lies in [inf Gamma_r, sup Gamma_l] and r has mean m over a period T: |u(t + T) - u(t)|"
                     f"/(K T) >= delta = {float(delta.mid()):.6g} > 0 with a fixed sign for all t (a mean rate)")
    else:
        steps.append("H(u)(t) lies in [inf Gamma_r, sup Gamma_l] and r in [inf r, sup r]: "
                     f"|u'|/K >= delta = {float(delta.mid()):.6g} > 0 with a fixed sign for all t")
    if record["claim"] == "periodic-existence":
        steps.append("hence u(t + T) - u(t) >= K T delta > 0: no T-periodic solution")
        return st.K * T * delta
    steps.append("hence u is unbounded (drift rate K delta" + (", on average over every period)" if on_average
                                                                 else ")"))
    return st.K * delta


def level_points(st, R):
    """(u1, u2): the highest u with Gamma_l(u) = R and the smallest with Gamma_r(u) = R (None if none)."""
    def summed(side):
        curves = st.op.left if side == "l" else st.op.right
        xs = sorted({float(x.mid()) for c in curves for x in c.x})
        ys = [st.op.offset + st.op.slope * arb(x) + sum((ci * c(arb(x)) for ci, c in zip(st.op.c, curves)), arb(0))
              for x in xs]
        sl = st.op.slope + sum((ci * c.s[0] for ci, c in zip(st.op.c, curves)), arb(0))
        sr = st.op.slope + sum((ci * c.s[-1] for ci, c in zip(st.op.c, curves)), arb(0))
        return BallCurve(xs, ys, sl, sr)  # arb(ball) keeps the ball: the summed values enter as they are
    res2 = summed("r").first_reach(R)
    u2 = None if res2 is None or res2[0] == "always" else res2[0]
    res1 = summed("l").mirrored().first_reach(-R)
    u1 = None if res1 is None or res1[0] == "always" else -res1[0]
    return u1, u2


def limit_of(st, u0, w0, steps, label="u"):
    tail, R = st.sig.tail_start(), None
    if tail is None:
        got = st.sig.limit_tail()
        if got is None:
            raise Unsupported("a limit claim whose input is neither constant after a finite time nor a lone "
                              "Fig. 4 burst with a proven monotone tail")
        tail, R = got
        steps.append(f"{label}: r is increasing with r < R = {float(R.mid()):g} on [{float(tail.mid()):g}, inf) "
                     "(the burst's tail bounds, proved at t1) and r -> R")
    fl = st.flow(arb(u0), st.spec(w0), tail)
    kind, val = terminal(fl, limit=R)
    tail = float(tail.mid()) if isinstance(tail, arb) else tail
    from_ = "r constant" if R is None else "r increasing to R (e > 0 proved there)"
    if kind == "diverge":
        steps.append(f"{label}: {from_} from t = {tail:g}; the last branch piece is flat with no knot ahead: "
                     f"u drifts at rate K|e| = {float(val.mid()):.6g} > 0, so u diverges")
        if not val > 0:
            raise NotProved("the terminal drift rate is not proved positive")
        return None
    steps.append(f"{label}: {from_} from t = {tail:g}; terminal analysis: {kind} to u = {float(val.mid()):.10g}")
    return val


def dist_set(x, pts):
    """A ball enclosing min_p |x - p| (arb's min: rigorous also where the distances' balls overlap)."""
    if x is None or not pts:
        return None
    return amin([abs(x - p) for p in pts])


def constant_limit(record, case, steps):
    st = Setting(case)
    from .signals import value
    if st.sig.tail_start() is None and st.sig.limit_tail() is not None:
        Rv = st.sig.limit_tail()[1]
    else:
        Rv = value(st.sig.atoms(arb(st.sig.tail_start() or 0)), arb(0))
    u1, u2 = level_points(st, Rv)
    steps.append(f"u1 = {None if u1 is None else float(u1.mid())}, u2 = {None if u2 is None else float(u2.mid())} "
                 "from the exact piecewise-linear boundary curves")
    pts = [p for p in (u1, u2) if p is not None]
    key = record["claim"]
    if key == "constant-input-stability":
        la = limit_of(st, case.initial.u0, case.initial.w0, steps, "u")
        lb = limit_of(st, case.second.u0, case.second.w0, steps, "u_perturbed")
        if (la is None) != (lb is None):
            return "inf"
        if la is None:
            raise NotProved("both solutions diverge: the jump of the limit map is undefined")
        return abs(la - lb)
    lim = limit_of(st, case.initial.u0, case.initial.w0, steps)
    if key == "convergent-input-proof-interval":
        if lim is None or u1 is None or u2 is None:
            raise NotProved("u1, u2 or the limit does not exist")
        return (u1 - lim).max(lim - u2).max(arb(0))
    if lim is None:
        return "inf"
    if not pts:
        return "inf"
    if key == "convergent-input-limit":
        return amax([abs(lim - p) for p in pts])
    return dist_set(lim, pts)


def _best(values):
    return max(values, key=lambda b: float(b.lower().mid()))


def two_solutions(record, case, steps):
    """The two-solution quantities.  For the periodic-stability claims u_p is an exactly periodic solution
    next to the file's x_p; the quantity must then hold for that pair *and* for the file's own pair (x_p, x),
    so a violation made by the substitution alone (x = x_p in the file) is never proved."""
    st = Setting(case)
    key = record["claim"]
    sa, sb = case.initial, case.second
    if sb is None:
        raise Unsupported("a two-solution claim without a second initial state")
    T_end = st.period() if key == "poincare-nonexpansive" else arb(case.t_end)
    fa = st.flow(arb(sa.u0), st.spec(sa.w0), T_end)
    fb = st.flow(arb(sb.u0), st.spec(sb.w0), T_end)
    steps.append(f"both solutions enclosed over [0, {float(T_end.mid()):.6g}] ({len(fa.events)} + {len(fb.events)} events)")
    tv = _ev(record, "t_violation")
    times = grid(arb(case.t_end)) + ([arb(tv)] if tv is not None and tv <= case.t_end else [])
    v = _two(st, key, fa, fb, T_end, times, steps)
    if key in ("periodic-stability", "periodic-lyapunov-stability"):
        ua0, spa, _ = periodic_state(st, sa.u0, sa.w0, steps)
        fp = st.flow(ua0, spa, T_end)
        steps.append("the same quantity with u_p the exactly periodic solution; the violation is the smaller one")
        v = v.min(_two(st, key, fp, fb, T_end, times, []))
    return v


def _two(st, key, fa, fb, T_end, times, steps):
    if key == "poincare-nonexpansive":
        ua, _ = state_of(fa, T_end)
        ub, _ = state_of(fb, T_end)
        steps.append("|u1(T) - u2(T)| - |u1(0) - u2(0)| at the exact period T")
        return abs(ua - ub) - abs(fa.at(0)["u"] - fb.at(0)["u"])
    S = {}
    for t in times:
        a, b = fa.at(t), fb.at(t)
        S[float(t.mid())] = (a["u"], a["H"], b["u"], b["H"])
    if key == "monotonicity-step":
        steps.append("-(w1 - w2)(u1 - u2) at the witness time (a lower bound of -min_t)")
        return _best([-((v[1] - v[3]) * (v[0] - v[2])) for v in S.values()])
    if key in ("periodic-contraction", "periodic-stability"):
        ts = sorted(S)
        cands = [abs(S[t][0] - S[t][2]) - abs(S[s][0] - S[s][2]) for t in ts for s in ts if s <= t]
        steps.append("|u1 - u2|(t) - |u1 - u2|(s) at a witness pair s <= t (a lower bound of the largest increase)")
        return _best(cands)
    if key == "periodic-lyapunov-stability":
        a0, b0 = fa.at(0), fb.at(0)
        bound = arb(1).max(st.op.lipschitz()) * abs(a0["u"] - b0["u"]).max(abs(a0["H"] - b0["H"]))
        steps.append("max(|u - u_p|, |w - w_p|) at the witness time against max(1, L_H) |x(0) - x_p(0)|")
        return _best([abs(v[0] - v[2]).max(abs(v[1] - v[3])) for v in S.values()]) - bound
    raise NotProved(f"no obligation for {key}")


def periodic_pair(record, case, steps):
    """Two T-periodic solutions (periodic-uniqueness): their state gap at 0 or sup |w_a - w_b|."""
    st = Setting(case)
    ua, spa, _ = periodic_state(st, case.initial.u0, case.initial.w0, steps, label="x_a")
    ub, spb, _ = periodic_state(st, case.second.u0, case.second.w0, steps, label="x_b")
    T = st.period()
    fa, fb = st.flow(ua, spa, T), st.flow(ub, spb, T)
    if as_stated(record):
        steps.append("max(|u_a(0) - u_b(0)|, |w_a(0) - w_b(0)|) of the two periodic solutions")
        return gap(state_of(fa, 0), state_of(fb, 0))
    tv = _ev(record, "t_violation")
    times = grid(T) + ([arb(tv)] if tv is not None else [])
    steps.append("|w_a(t) - w_b(t)| at the witness time (a lower bound of the sup over a period)")
    Ha = lambda t: fa.at(t)["H"]
    Hb = lambda t: fb.at(t)["H"]
    return _best([abs(Ha(t) - Hb(t)) for t in times if t < T])


def one_period(record, case, steps):
    """periodic-all-solutions: |x(T) - x(0)| (as stated), |P(x) - x| on an mT-periodic state (repaired)."""
    st = Setting(case)
    T = st.period()
    if as_stated(record):
        fl = st.flow(arb(case.initial.u0), st.spec(case.initial.w0), T)
        steps.append("|x(T) - x(0)| (max-norm) at the exact period T")
        return gap(state_of(fl, T), state_of(fl, 0))
    det = (record.get("evaluation") or {}).get("details") or {}
    state, order = det.get("state"), int(det.get("order", 1))
    if not state or order < 2:
        raise NotProved("no stored mT-periodic state of order >= 2")
    u0, spec, _ = periodic_state(st, float(state[0]), state[1] if len(state) == 2 else state[1:], steps, order)
    fl = st.flow(u0, spec, T)
    steps.append("|P(x) - x| (max-norm) over the whole box: a lower bound on the periodic state")
    return gap(state_of(fl, T), state_of(fl, 0))


def fig5(record, case, steps):
    det = (record.get("evaluation") or {}).get("details") or {}
    key = record["claim"]

    def orbit(sc, o, lab):
        st = Setting(sc)
        if not o or not o.get("established") or int(o.get("order", 1)) != 1:
            raise NotProved(f"{lab}: no stored T-periodic orbit")
        u0, spec, _ = periodic_state(st, float(o["u"]), o["state"], steps, 1, lab)
        return st, st.flow(u0, spec, st.period())

    def lower_M(st, fl, o):
        t = arb(float(o["t_max"]))
        return abs(fl.at(t)["e"])

    if key == "fig5-below-amplitude":
        st, fl = orbit(case, det.get("orbit"), "orbit")
        steps.append("|e(t_max)| on the periodic orbit (a lower bound of its max|e|) against A")
        return lower_M(st, fl, det["orbit"]) - arb(float(det["A"]))
    first, partner = case.first, case.partner
    o1, o2 = det.get("orbit1"), det.get("orbit2")
    s1, f1 = orbit(first, o1, "orbit1")
    s2, f2 = orbit(partner, o2, "orbit2")
    if key == "fig5-monotone-in-frequency":
        steps.append("M(f1) >= |e(t_max)| on orbit 1; M(f2) <= sup |e| enclosed over a period of orbit 2")
        return lower_M(s1, f1, o1) - f2.sup_abs_e()
    steps.append("M(K2) >= |e(t_max)| on orbit 2; M(K1) <= sup |e| enclosed over a period of orbit 1")
    return lower_M(s2, f2, o2) - f1.sup_abs_e()


def as_stated(record) -> bool:
    """The as-stated quantity: the as-stated variant and the readings' variants (``strongest``, ``reading-...``),
    which measure the as-stated statement on fewer cases (docs/readings.md)."""
    v = record["variant"]
    return v in ("as-stated", "strongest") or v.startswith("reading-")


#: claim id -> obligation (the variants share it unless said otherwise)
OBLIGATIONS = {
    "boundedness": drift,
    "periodic-existence": drift,
    "constant-input-limit": constant_limit,
    "constant-input-stability": constant_limit,
    "convergent-input-limit": constant_limit,
    "convergent-input-proof-interval": constant_limit,
    "monotonicity-step": two_solutions,
    "periodic-contraction": two_solutions,
    "poincare-nonexpansive": two_solutions,
    "periodic-stability": two_solutions,
    "periodic-lyapunov-stability": two_solutions,
    "periodic-uniqueness": periodic_pair,
    "periodic-all-solutions": one_period,
    "fig5-below-amplitude": fig5,
    "fig5-monotone-in-frequency": fig5,
    "fig5-monotone-in-gain": fig5,
}
