"""Event-by-event ball enclosure of the exact solution of (1/K) u' + H(u) = r(t) (arXiv:2603.03891).

While u moves monotonically in direction d, every play element is either *free* (w_i constant)
or *on* its curve of that direction (gamma_r,i going up, gamma_l,i going down) on one linear
piece, so H(u) = alpha + beta u and the ODE u' = K (r - alpha - beta u) has the closed form
u(t) = e^{-lam (t - t0)} u0 + K int_{t0}^t e^{-lam (t - s)} (r(s) - alpha) ds, lam = K beta.
A stretch ends at the first of: a turning point (e = r - H changes sign: sign change proved
at both ends of a bracket, uniqueness by an enclosure of e' = r' - lam e excluding 0, then
interval Newton), a play event (u reaches a curve knot or a free element's activation point:
u is monotone there, so the crossing is unique), or a breakpoint of r.  Anything that cannot
be decided raises ``NotProved`` with the reason; nothing is guessed.
"""

from __future__ import annotations

from flint import arb, ctx

from ..work import PROOF, PROOF_BRACKET, charge
from .balls import NotProved, exact_eq, hull, interval, sign
from .signals import deriv, is_constant, kernel, phi, value

MAX_EVENTS = 20000
MAX_DEPTH = 48
HARD_DEPTH = 120
MAX_CALLS = 40000  # brackets examined per run
MAX_SPLITS = 4000  # undecided brackets refined per run (a near-tangency costs a few hundred)


class Piece:
    """One closed-form stretch: from (t0, u0) with H = alpha + beta u, or a rest (u constant)."""

    def __init__(self, flow, t0, t1, u0, alpha, beta, atoms, modes, rest=False):
        self.t0, self.t1, self.u0 = t0, t1, u0
        self.alpha, self.beta, self.lam = alpha, beta, flow.K * beta
        self.atoms, self.modes, self.rest, self.K, self.op = atoms, modes, rest, flow.K, flow.op

    def u(self, t):
        if self.rest:
            return self.u0
        tau = t - self.t0
        return (-self.lam * tau).exp() * self.u0 + self.K * (kernel(self.atoms, self.lam, self.t0, t)
                                                             - self.alpha * phi(self.lam, tau))

    def _e_constant_r(self, t):
        """r = R: e(t) = e(t0) e^{-lam (t - t0)} (no cancellation)."""
        return (-self.lam * (t - self.t0)).exp() * (value(self.atoms, self.t0) - self.alpha - self.beta * self.u0)

    def e(self, t):
        if not self.rest and is_constant(self.atoms):
            return self._e_constant_r(t)
        return value(self.atoms, t) - self.alpha - self.beta * self.u(t)

    def ue(self, t):
        """(u(t), e(t)), sharing the evaluation of u."""
        u = self.u(t)
        if not self.rest and is_constant(self.atoms):
            return u, self._e_constant_r(t)
        return u, value(self.atoms, t) - self.alpha - self.beta * u

    def w(self, t):
        u = self.u(t)
        out = []
        for i, m in enumerate(self.modes):
            if m[0] == "f":
                out.append(m[1])
            else:
                curve = (self.op.right if m[1] == "r" else self.op.left)[i]
                out.append(curve(u) if m[2] is None else curve.at_piece(m[2], u))
        return out

    def state(self, t):
        u = self.u(t)
        w = self.w(t)
        H = self.op.offset + self.op.slope * u + sum((c * wi for c, wi in zip(self.op.c, w)), arb(0))
        return {"u": u, "w": w, "H": H, "e": value(self.atoms, t) - H}


class Flow:
    """The solution from (u0, spec) over [0, t_end]; ``spec[i]`` is ("w", ball) or ("on", "l"|"r").

    ``pieces`` and ``events`` hold the enclosure; ``at(t)`` evaluates it."""

    def __init__(self, op, sig, K, u0, spec, t_end):
        self.op, self.sig, self.K = op, sig, arb(K)
        self.t, self.u = arb(0), arb(u0)
        self.t_end = arb(t_end)
        self.pieces, self.events = [], []
        self.bps = sig.breakpoints(float(self.t_end.upper())) + [self.t_end]
        self.k = 0  # index of the next breakpoint
        self.modes = self._initial_modes(spec)
        self.d, self.just_turned = 0, False
        self.activations = 0
        self.splits = 0
        self.calls = 0

    # ------------------------------------------------------------------ modes
    def _initial_modes(self, spec):
        modes = []
        for i, (kind, val) in enumerate(spec):
            if kind == "on":
                modes.append(("on", val, None))
                continue
            w = arb(val)
            gr, gl = self.op.right[i](self.u), self.op.left[i](self.u)
            if w < gr or exact_eq(w, gr):
                modes.append(("on", "r", None))
            elif w > gl or exact_eq(w, gl):
                modes.append(("on", "l", None))
            elif w > gr and w < gl:
                modes.append(("f", w, None))
            else:
                raise NotProved(f"initial state of element {i} cannot be placed against its curves")
        return modes

    def _w(self, i, m, u):
        if m[0] == "f":
            return m[1]
        curve = (self.op.right if m[1] == "r" else self.op.left)[i]
        return curve(u) if m[2] is None else curve.at_piece(m[2], u)

    def H(self, u=None):
        u = self.u if u is None else u
        return self.op.offset + self.op.slope * u + sum((c * self._w(i, m, u) for i, (c, m) in
                                                         enumerate(zip(self.op.c, self.modes))), arb(0))

    def _activation(self, i, w, d):
        """(point, piece) where free element i (value w) joins its curve of direction d; None if never."""
        if d > 0:
            res = self.op.right[i].first_reach(w)
        else:
            res = self.op.mleft[i].first_reach(-w)
            if res is not None and res[0] != "always":
                res = (-res[0], self.op.left[i].n - res[1])
        if res is not None and res[0] == "always":
            raise NotProved(f"element {i} is free but already on its curve")
        return res

    def set_direction(self, d):
        """Convert the modes for motion in direction d from the current point."""
        side = "r" if d > 0 else "l"
        u = self.u
        new = []
        for i, m in enumerate(self.modes):
            if m[0] == "on" and m[1] == side:
                j = m[2] if (m[2] is not None and self.d == d) else None
                if j is None:
                    j = (self.op.right if side == "r" else self.op.left)[i].locate(u, d)
                    if j is None:
                        raise NotProved(f"element {i}: a curve knot lies inside the enclosure of u")
                new.append(("on", side, j))
                continue
            w = self._w(i, m, u)
            other = (self.op.right if side == "r" else self.op.left)[i]
            gap = d * (w - other(u)) if d > 0 else (other(u) - w)
            if gap > 0:
                new.append(("f", w, self._activation(i, w, d)))
                continue
            # the other curve meets w at u: the element moves on it if both curves coincide there
            this = (self.op.right if m[1] == "r" else self.op.left)[i] if m[0] == "on" else None
            j_other = other.locate(u, d)
            j_this = this.locate(u, d) if this is not None else None
            if this is not None and j_other is not None and j_this is not None:
                (a1, b1), (a2, b2) = other.coef(j_other), this.coef(j_this)
                if exact_eq(a1, a2) and exact_eq(b1, b2):
                    new.append(("on", side, j_other))
                    continue
            if m[0] == "f" and j_other is not None and exact_eq(w, other.at_piece(j_other, u)):
                new.append(("on", side, j_other))
                continue
            raise NotProved(f"element {i}: at the turning point its two curves cannot be told apart")
        self.modes, self.d = new, d

    def linear_form(self):
        alpha, beta = self.op.offset, self.op.slope
        for i, (c, m) in enumerate(zip(self.op.c, self.modes)):
            if m[0] == "f":
                alpha += c * m[1]
            else:
                a, b = (self.op.right if m[1] == "r" else self.op.left)[i].coef(m[2])
                alpha += c * a
                beta += c * b
        return alpha, beta

    def next_play_event(self):
        """(point, [(i, new mode)]) of the nearest play event ahead in direction d, or (None, [])."""
        d, cands = self.d, []
        for i, m in enumerate(self.modes):
            if m[0] == "on":
                curve = (self.op.right if m[1] == "r" else self.op.left)[i]
                j = m[2]
                if d > 0 and j < curve.n:
                    cands.append((curve.x[j], i, ("on", m[1], j + 1)))
                elif d < 0 and j >= 1:
                    cands.append((curve.x[j - 1], i, ("on", m[1], j - 1)))
            elif m[2] is not None:
                cands.append((m[2][0], i, ("on", "r" if d > 0 else "l", m[2][1])))
        if not cands:
            return None, []
        cands.sort(key=lambda c: d * float(c[0].mid()))
        best, group = cands[0][0], []
        for p, i, mode in cands:
            if p is best or exact_eq(p, best):
                group.append((i, mode))
            elif not (d * (p - best) > 0):
                raise NotProved("two play events at u values that cannot be ordered")
        return best, group

    # ------------------------------------------------------------------ direction at a point
    def decide(self, atoms):
        e = value(atoms, self.t) - self.H()
        s = sign(e)
        if s is None:
            raise NotProved(f"the sign of e = r - H(u) at t ~ {float(self.t.mid()):.6g} is undecided")
        if s != 0:
            return s, False
        if is_constant(atoms):
            return 0, False
        s = sign(deriv(atoms, self.t))
        if not s:
            raise NotProved(f"e = 0 and r' = 0 at t ~ {float(self.t.mid()):.6g} (degenerate turning point)")
        return s, True

    # ------------------------------------------------------------------ the run
    def run(self):
        """Enclose the solution up to t_end (NotProved if it cannot); charges its brackets (kpverify.work)."""
        try:
            return self._run()
        finally:
            charge(PROOF_BRACKET * self.calls, PROOF)

    def _run(self):
        cur_k, atoms, n_ev = None, None, 0
        while self.k < len(self.bps):
            s_lim = self.bps[self.k]
            if not (self.t < s_lim):
                if not exact_eq(self.t, s_lim) and self.t.overlaps(s_lim) and self.k < len(self.bps) - 1:
                    raise NotProved("an event time overlaps a breakpoint of r")
                self.k += 1
                continue
            if cur_k != self.k:
                cur_k = self.k
                atoms = self.sig.atoms(self.bps[self.k - 1] if self.k > 0 else arb(0))
                if not self.just_turned:
                    d, jt = self.decide(atoms)
                    if d != 0 and d != self.d:
                        if self.d != 0:
                            self.events.append(("turn", self.t))
                        self.set_direction(d)
                    self.d, self.just_turned = d, jt
            n_ev += 1
            if n_ev > MAX_EVENTS:
                raise NotProved(f"more than {MAX_EVENTS} events")
            if self.d == 0:
                self.pieces.append(Piece(self, self.t, s_lim, self.u, self.H(), arb(0), atoms, list(self.modes),
                                         rest=True))
                self.t = s_lim
                continue
            if self.stretch(atoms, s_lim) == "limit":
                self.just_turned = False
        return self

    def stretch(self, atoms, s_lim):
        d = self.d
        alpha, beta = self.linear_form()
        piece = Piece(self, self.t, s_lim, self.u, alpha, beta, atoms, list(self.modes))
        v, group = self.next_play_event()
        U, E = piece.u, piece.e
        dE = lambda t: deriv(atoms, t) - piece.lam * E(t)

        def ok(J):
            m = J.mid()
            UJ, EJ = piece.ue(J)
            Um, Em = piece.ue(m)
            mean_value = Em + (deriv(atoms, J) - piece.lam * EJ) * (J - m)  # e(m) + e'(J) (J - m), e' = dE
            EJ = EJ.intersection(mean_value) if EJ.overlaps(mean_value) else EJ
            if not (d * EJ > 0):
                return False
            if v is None:
                return True
            UC = Um + self.K * EJ * (J - m)
            return bool(d * (v - (UJ.intersection(UC) if UJ.overlaps(UC) else UJ)) > 0)

        t0 = self.t
        if self.just_turned:
            h = (s_lim.upper() - t0.upper()) / 8
            while True:
                b0 = (t0.upper() + h).mid() if (t0.upper() + h) < s_lim else s_lim
                J0 = interval(t0, b0)
                if d * dE(J0) > 0 and (v is None or d * (v - U(J0)) > 0):
                    break
                h = h / 4
                if h < (s_lim - t0).upper() * arb(2) ** (-60):
                    raise NotProved(f"cannot leave the turning point at t ~ {float(t0.mid()):.6g}")
            a = b0
        else:
            if not (d * E(t0) > 0):
                raise NotProved(f"a turning point coincides with a play event at t ~ {float(t0.mid()):.6g}")
            if v is not None and not (d * (v - self.u) > 0):
                raise NotProved("the next play event is not ahead of u")
            a = t0.upper()
        wmin = (s_lim.upper() - a) * arb(2) ** (-22)
        ev = None if not (a < s_lim) else self._first(ok, a, s_lim.upper() if not s_lim.is_exact() else s_lim,
                                                      0, wmin, piece, v, dE)
        if ev is None:
            piece.t1 = s_lim
            self.pieces.append(piece)
            self.u = U(s_lim)
            self.t = s_lim
            return "limit"
        kind, tau = ev
        piece.t1 = tau
        self.pieces.append(piece)
        self.t = tau
        if kind == "turn":
            self.u = U(tau)
            self.events.append(("turn", tau))
            self.set_direction(-d)
            self.just_turned = True
        else:
            self.u = v
            for i, mode in group:
                if self.modes[i][0] == "f":
                    self.activations += 1
                self.modes[i] = mode
            self.events.append(("play", tau))
            self.just_turned = False
        return kind

    def _first(self, ok, a, b, depth, wmin, piece, v, dE):
        self.calls += 1
        if self.calls > MAX_CALLS:
            raise NotProved(f"event search budget ({MAX_CALLS} brackets) exhausted near t ~ {float(a.mid()):.6g}")
        J = interval(a, b)
        if ok(J):
            return None
        if depth >= MAX_DEPTH or (b - a) <= wmin:
            res = self._isolate(a, b, piece, v, dE)
            if res != "split":
                return res
            self.splits += 1
            if depth >= HARD_DEPTH or self.splits > MAX_SPLITS:
                raise NotProved(f"e or the distance to the next play event touches 0 near t ~ {float(a.mid()):.6g}"
                                " without a proven sign change (tangency?)")
        m = ((a + b) / 2).mid()
        r = self._first(ok, a, m, depth + 1, wmin, piece, v, dE)
        return r if r is not None else self._first(ok, m, b, depth + 1, wmin, piece, v, dE)

    def _isolate(self, a, b, piece, v, dE):
        d, U, E = self.d, piece.u, piece.e
        w = b - a
        while not (d * E(a) > 0 and (v is None or d * (v - U(a)) > 0)):  # the event's time ball straddles a:
            a = (a - w).mid()  # widen the bracket backwards (uniqueness is then proved on the wider bracket)
            w = w * 2
            if not (a > piece.t0) or not (w > 0):
                raise NotProved(f"an event near t ~ {float(b.mid()):.6g} falls on a bracket end")
        if E(b).contains(0) and not (d * E(b) > 0):  # a root on the grid point b: bracket past it
            b2 = (b + (b - a) / 3).mid()
            if b2 < piece.t1 and not E(b2).contains(0):
                b = b2
        turn_in = bool(d * E(b) < 0)
        knot_in = v is not None and bool(d * (v - U(b)) < 0)
        J = interval(a, b)
        if turn_in:
            if not (d * dE(J) < 0):
                raise NotProved(f"turning point near t ~ {float(a.mid()):.6g} not isolated (e' not signed)")
            tau = newton(E, dE, J)
            if v is None or d * (v - U(tau)) > 0:
                return "turn", tau
            knot_in = True
            b = tau.lower()
            J = interval(a, b)
        if knot_in:
            if not (d * E(J) > 0) or not (d * (v - U(b)) < 0):
                raise NotProved(f"play event near t ~ {float(a.mid()):.6g} not isolated")
            return "play", newton(lambda t: U(t) - v, lambda t: self.K * E(t), J)
        if (d * E(b) > 0) and (dE(J) > 0 or dE(J) < 0):
            return None  # e is monotone on J and d-signed at both ends: no turning, u monotone: no play event
        if exact_eq(b, piece.t1) and E(b).is_zero() and d * E(a) > 0 and d * dE(J) < 0 \
                and (v is None or d * (v - U(b)) > 0):
            # e falls strictly monotonically to exactly 0 at the stretch's end (a breakpoint of r): no turning
            # point before it, and the next stretch starts at rest or turns there (Flow.decide)
            return None
        return "split"

    # ------------------------------------------------------------------ queries
    def at(self, t):
        """Enclosure {u, w, H, e} at time t (a ball), union over the stretches that may contain t."""
        t = arb(t)
        out = None
        for p in self.pieces:
            if p.t0.lower() <= t.upper() and t.lower() <= p.t1.upper():
                s = p.state(t)
                if out is None:
                    out = s
                else:
                    out = {k: ([hull(x, y) for x, y in zip(out[k], s[k])] if k == "w" else hull(out[k], s[k]))
                           for k in out}
        if out is None:
            raise NotProved(f"time {float(t.mid()):.6g} is outside the computed horizon")
        return out

    def sup_abs_e(self, n_sub: int = 64):
        """An upper bound of |e(t)| over [0, t_end]."""
        best = arb(0)
        for p in self.pieces:
            a, b = p.t0.lower(), p.t1.upper()
            for k in range(n_sub):
                J = interval(a + (b - a) * k / n_sub, a + (b - a) * (k + 1) / n_sub)
                best = best.max(abs(p.e(J)).upper())
        return best


def newton(f, fp, X):
    """Interval Newton on X (a ball known to hold exactly one root of f, fp excluding 0 on X)."""
    target = arb(2) ** (-(ctx.prec - 16))
    stalls = 0
    for _ in range(100):
        if X.rad() < target * (1 + abs(X.mid())) or stalls >= 2:
            break
        m = X.mid()
        N = m - f(m) / fp(X)
        if not N.overlaps(X):
            raise NotProved("interval Newton lost the root")
        Y = X.intersection(N)
        stalls = stalls + 1 if Y.rad() > X.rad() * 0.5 else 0
        X = Y
    return X


def _cross(flow, v, group):
    """Move the flow to the play event at v: u = v, the elements of ``group`` in their new modes."""
    flow.u = v
    for i, mode in group:
        flow.modes[i] = mode


def _past_knot(flow, R, v, group, d):
    """With r = R: the limit of u if it reaches the knot v moving in direction d (the flow is moved past v),
    "short" if e at v is proved of sign -d there (then u cannot reach v), or None when that is not decided."""
    _cross(flow, v, group)
    alpha, beta = flow.linear_form()
    e_v = R - alpha - beta * v
    if e_v.is_zero():
        return v  # an exact rest at the knot
    if d * e_v < 0:
        return "short"
    if not (d * e_v > 0) or not beta > 0:
        return None
    u_eq = (R - alpha) / beta
    v2, _ = flow.next_play_event()
    if v2 is None or d * (v2 - u_eq) > 0:
        return u_eq
    return None


def terminal(flow, max_steps: int = 10000, limit=None):
    """After ``run()`` with r constant from the flow's end on: ("rest"|"converge", u_lim) or ("diverge", rate).

    With r = R constant the ODE is autonomous: e keeps its sign on each stretch (e' = -lam e), u is
    monotone, crosses each knot ahead at most once (exact crossing times are not needed), and either
    rests (e = 0), drifts linearly (beta = 0: rate K |e|), or tends to u_eq = (R - alpha)/beta.

    ``limit`` = R: r is not constant but increases to R with r < R after the flow's end (``limit_tail``), and
    e > 0 there.  Then e stays > 0 (at e = 0, u' = 0 so e' = r' > 0), u increases with H(u) < r < R along the
    ascending branch, so u tends to the first u where that branch reaches R (the same walk with r = R), or
    diverges when it never does."""
    if limit is not None:
        if not flow.at(flow.t_end)["e"] > 0:
            raise NotProved("e is not proved > 0 where the input's monotone tail starts")
        atoms = [("poly", limit, arb(0), arb(0))]
    else:
        atoms = flow.sig.atoms(flow.t_end.upper())
    if not is_constant(atoms):
        raise NotProved("the input is not constant after the horizon: no terminal analysis")
    R = value(atoms, flow.t)
    for _ in range(max_steps):
        d, _jt = flow.decide(atoms)
        if d == 0:
            return "rest", flow.u
        if d != flow.d:
            flow.set_direction(d)
        alpha, beta = flow.linear_form()
        v, group = flow.next_play_event()
        e = R - alpha - beta * flow.u
        if beta.is_zero():
            if v is None:
                return "diverge", flow.K * abs(e)
        else:
            u_eq = (R - alpha) / beta
            if v is None or d * (v - u_eq) > 0:
                return "converge", u_eq
            if exact_eq(v, u_eq):
                return "converge", u_eq
            if not (d * (v - u_eq) < 0):
                # u_eq and the knot v overlap: u tends to u_eq if it lies short of v, else it reaches v and the
                # next piece decides; enclose both (the limit is one of them)
                beyond = _past_knot(flow, R, v, group, d)
                if beyond is None:
                    raise NotProved("the equilibrium of a branch piece cannot be ordered against its end")
                return "converge", u_eq if beyond == "short" else hull(u_eq, beyond)
        _cross(flow, v, group)
    raise NotProved("too many branch pieces in the terminal analysis")
