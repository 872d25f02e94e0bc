"""Ball closed forms of the supported inputs r(t) (arXiv:2603.03891, docs/proofs.md).

A signal is cut at its breakpoints into pieces on which it is a finite sum of *atoms*:
``("poly", a, b, s0[, (s1, v1)])`` = a + b (t - s0) (v1 exactly at the piece's end knot s1) and
``("sin", A, omega, phi)`` = A sin(omega t + phi).
On a piece every atom has an exact integral against e^{-lam (t - s)}.  Supported: Constant,
Step, Sine, PiecewiseLinearSignal (periodic or not) and Sum of them; anything else raises
``Unsupported``.  Only the validated signal objects' parameters are read.
"""

from __future__ import annotations

from flint import arb

from .balls import Unsupported



class BallSignal:
    """A supported signal: breakpoints, atoms of the piece starting at a breakpoint, tail, period, mean."""

    def __init__(self, sig):
        self.parts = []  # (kind, data) for the leaves of a Sum
        self._collect(sig)

    def _collect(self, sig):
        kind = getattr(sig, "kind", None)
        if kind == "sum":
            for t in sig.terms:
                self._collect(t)
        elif kind == "constant":
            self.parts.append(("pl", ([0.0], [float(sig.value)], None)))
        elif kind == "step":
            t0, rise, v0, v1 = float(sig.t0), float(sig.rise), float(sig.initial), float(sig.value)
            if t0 == 0.0 and rise == 0.0:
                self.parts.append(("pl", ([0.0], [v1], None)))
            elif rise == 0.0:
                self.parts.append(("jump", (t0, v0, v1)))
            else:
                knots_t = [0.0, t0] if t0 > 0 else [0.0]
                vals = [v0, v0] if t0 > 0 else [v0]
                self.parts.append(("pl", (knots_t, vals, None, (t0, rise, v1))))
        elif kind == "sine":
            self.parts.append(("sin", (float(sig.offset), float(sig.amplitude), float(sig.omega), float(sig.phase))))
        elif kind == "piecewise_linear":
            per = sig._period
            self.parts.append(("pl", ([float(x) for x in sig.t], [float(v) for v in sig.values],
                                      None if per is None else float(per))))
        elif kind == "saturating_burst":
            n = float(sig.n)
            if n != int(n) or not 1 <= n <= 64:
                raise Unsupported("signal kind 'saturating_burst' with a non-integer n (t^n of a ball near 0)")
            self.parts.append(("burst", tuple(float(getattr(sig, k)) for k in BURST)))
        else:
            raise Unsupported(f"signal kind {kind!r} (no rigorous closed form)")

    # ------------------------------------------------------------------ structure
    @staticmethod
    def _pl_knots(data):
        t, v, per = data[0], data[1], data[2]
        ts = [arb(x) for x in t]
        vs = [arb(x) for x in v]
        if len(data) > 3:  # a ramped step: knot t0 + rise (exact in arb)
            t0, rise, v1 = data[3]
            ts.append(arb(t0) + arb(rise))
            vs.append(arb(v1))
        return ts, vs, per

    def breakpoints(self, t_end: float):
        """Exact breakpoints in (0, t_end) (arb, sorted, unique)."""
        pts = []
        for kind, data in self.parts:
            if kind == "jump":
                if 0 < data[0] < t_end:
                    pts.append(arb(data[0]))
            elif kind == "pl":
                ts, _, per = self._pl_knots(data)
                if per is None:
                    pts += [x for x in ts if x > 0 and x < t_end]
                else:
                    P = arb(per)
                    k = 0
                    while P * k < t_end:
                        pts += [P * k + x for x in ts if P * k + x > 0 and P * k + x < t_end]
                        k += 1
                        if k > 100000:
                            raise Unsupported("a periodic input with more than 1e5 periods over the horizon")
        pts.sort(key=lambda x: float(x.mid()))
        out = []
        for p in pts:
            if not out or not (p == out[-1]):
                out.append(p)
        return out

    def atoms(self, s: arb):
        """The atoms valid on the piece that starts at the exact time s (s itself a breakpoint or 0 or inside)."""
        out = []
        for kind, data in self.parts:
            if kind == "sin":
                off, A, om, ph = data
                out.append(("poly", arb(off), arb(0), arb(0)))
                if A != 0.0:
                    out.append(("sin", arb(A), arb(om), arb(ph)))
            elif kind == "jump":
                t0, v0, v1 = data
                out.append(("poly", arb(v1 if s >= arb(t0) else v0), arb(0), arb(0)))
            elif kind == "burst":
                out.append(("burst",) + tuple(arb(x) for x in data))
            else:
                ts, vs, per = self._pl_knots(data)
                base = arb(0)
                local = s
                if per is not None:
                    P = arb(per)
                    k = (s / P).floor()
                    if not k.is_exact():
                        raise Unsupported("a periodic input whose period count at a breakpoint is not exact")
                    base = P * k
                    local = s - base
                    if local >= P:  # s at a multiple of the period
                        base, local = base + P, local - P
                j = 0
                while j + 1 < len(ts) and ts[j + 1] <= local:
                    j += 1
                if j + 1 >= len(ts):
                    out.append(("poly", vs[-1], arb(0), arb(0)))
                else:
                    slope = (vs[j + 1] - vs[j]) / (ts[j + 1] - ts[j])
                    # the piece's end knot and its exact value: a ball slope would blur r there
                    out.append(("poly", vs[j], slope, base + ts[j], (base + ts[j + 1], vs[j + 1])))
        return out

    def tail_start(self):
        """A time after which r is constant (exact float), or None (periodic or non-constant sine)."""
        t = 0.0
        for kind, data in self.parts:
            if kind == "burst":
                return None
            if kind == "sin":
                if data[1] != 0.0:
                    return None
            elif kind == "jump":
                t = max(t, data[0])
            else:
                ts, vs, per = self._pl_knots(data)
                if per is not None and any(not (v == vs[0]) for v in vs):
                    return None
                if per is None:
                    t = max(t, float(ts[-1].upper()))
        return t

    def period(self):
        """The exact period as a ball (None if aperiodic or not a common period of the parts)."""
        pers = []
        for kind, data in self.parts:
            if kind == "sin":  # its declared period 2 pi / omega, also at amplitude 0 (as Sine.period)
                pers.append(2 * arb.pi() / arb(data[2]))
            elif kind == "pl" and data[2] is not None:
                pers.append(arb(data[2]))
            elif kind in ("jump", "burst") or (kind == "pl" and len(self._pl_knots(data)[0]) > 1):
                return None  # not periodic (a ramped step's knot t0 + rise counts: _pl_knots)
        if not pers:
            return None
        P = pers[0]
        for q in pers[1:]:
            if not (q.is_exact() and P.is_exact() and q == P):
                if not P.overlaps(q):
                    return None
                raise Unsupported("a sum of periodic inputs whose common period is not exact")
        return P

    def mean(self):
        """The mean over one period (exact ball), for periodic signals."""
        m = arb(0)
        for kind, data in self.parts:
            if kind == "sin":
                m += arb(data[0])
            elif kind == "pl":
                ts, vs, per = self._pl_knots(data)
                if per is None:
                    if len(ts) > 1:
                        raise Unsupported("mean of an aperiodic input")
                    m += vs[0]
                else:
                    acc = arb(0)
                    for j in range(len(ts) - 1):
                        acc += (vs[j] + vs[j + 1]) * (ts[j + 1] - ts[j]) / 2
                    m += acc / arb(per)
            else:
                raise Unsupported(f"mean of a {'step' if kind == 'jump' else 'burst'} input")
        return m

    def bounds(self):
        """(inf r, sup r) as balls (interval sum of the parts)."""
        lo_, hi_ = arb(0), arb(0)
        for kind, data in self.parts:
            if kind == "sin":
                lo_ += arb(data[0]) - abs(arb(data[1]))
                hi_ += arb(data[0]) + abs(arb(data[1]))
            elif kind == "jump":
                lo_ += arb(min(data[1], data[2]))
                hi_ += arb(max(data[1], data[2]))
            elif kind == "burst":  # a1 g in [min(0, a1), max(0, a1)], |Gaussian term| <= |c|
                a1, c = arb(data[0]), abs(_burst_c(*(arb(x) for x in data)))
                lo_ += arb(0).min(a1) - c
                hi_ += arb(0).max(a1) + c
            else:
                vs = self._pl_knots(data)[1]
                lo_ += min(vs, key=lambda x: float(x.mid()))
                hi_ += max(vs, key=lambda x: float(x.mid()))
        return lo_, hi_


    def limit_tail(self):
        """(t1, R): r is increasing with r < R on [t1, inf) and r -> R (a lone Fig. 4 burst with a1 > 0), or None.

        With g = t^n/(h^n + t^n) and the Gaussian term G: for t >= t1 >= h, t1 > mu,
        a1 g' >= a1 n h^n/(4 t^(n+1)), |G'| <= |c| (omega + (t - mu)/sigma^2) e^{-(t - mu)^2/(2 sigma^2)},
        a1 (1 - g) >= a1 h^n/(2 t^n), |G| <= |c| e^{-(t - mu)^2/(2 sigma^2)}.  The ratios Q1 = |G'|-bound /
        g'-bound and Q2 = |G|-bound / (1 - g)-bound have log-derivatives <= 1/(t1 - mu) + (n + 1)/t1 -
        (t1 - mu)/sigma^2 on [t1, inf): when that is < 0 they decrease, so Q1(t1) < 1 and Q2(t1) < 1 suffice."""
        if len(self.parts) != 1 or self.parts[0][0] != "burst":
            return None
        a1, a2, n, h, sg, mu, om = (arb(x) for x in self.parts[0][1])
        if not a1 > 0:
            return None
        c, s2 = abs(_burst_c(a1, a2, n, h, sg, mu, om)), sg * sg
        for k in range(1, 200):
            t1 = arb(max(float(h.mid()), float(mu.mid()) + 0.1 * k * float(sg.mid())))
            x = t1 - mu
            if not (x > 0 and t1 >= h) or not (1 / x + (n + 1) / t1 - x / s2 < 0):
                continue
            gauss, k_ = (-(x * x) / (2 * s2)).exp(), int(float(n.mid()))
            q1 = 4 * c * (om + x / s2) * gauss * _pw(t1, k_ + 1) / (a1 * n * _pw(h, k_))
            q2 = 2 * c * gauss * _pw(t1, k_) / (a1 * _pw(h, k_))
            if q1 < 1 and q2 < 1:
                return t1, a1
        return None


BURST = ("a1", "a2", "n", "h", "sigma", "mu", "omega")


def _pw(x: arb, k: int) -> arb:
    """x^k by products (an integer power of a ball holding 0 can be nan in python-flint)."""
    out = arb(1)
    for _ in range(k):
        out = out * x
    return out


def _burst_c(a1, a2, n, h, sg, mu, om):
    return a2 / (sg * (2 * arb.pi()).sqrt())


def _burst(a, t):
    """(r, r') of the burst atom at the ball t: a1 t^n/(h^n + t^n) + c e^{-(t - mu)^2/(2 sigma^2)} sin(omega t)."""
    _, a1, a2, n, h, sg, mu, om = a
    k = int(float(n.mid()))
    c, hn, tn = _burst_c(a1, a2, n, h, sg, mu, om), _pw(h, k), _pw(t, k)
    z = t - mu
    G = c * (-(z * z) / (2 * sg * sg)).exp()
    sn, cs = (om * t).sin_cos()
    val = a1 * tn / (hn + tn) + G * sn
    der = a1 * n * hn * _pw(t, k - 1) / ((hn + tn) * (hn + tn)) + G * (om * cs - z / (sg * sg) * sn)
    return val, der


_PRIMITIVES: dict = {}  # (precision, burst, lam, m0) -> {m: P(m)}, P(m) = int_{m0}^{m} e^{lam (s - m0)} r(s) ds


def _key(x: arb):
    return (x.mid().man_exp(), x.rad().man_exp())


def _burst_kernel(a, lam: arb, t0: arb, t: arb) -> arb:
    """int_{t0}^{t} e^{-lam (t - s)} r_burst(s) ds: e^{-lam (t - m0)} P(m) with P integrated by acb.integral
    (rigorous) between exact points (from the nearest point already integrated), plus |length| x sup |integrand|
    over the parts inside the end balls t0 and t."""
    from flint import acb, ctx

    m0, m = t0.mid(), t.mid()
    _, a1, a2, n, h, sg, mu, om = a
    k = int(float(n.mid()))
    c, hn = acb(_burst_c(a1, a2, n, h, sg, mu, om)), acb(_pw(h, k))
    A1, MU, S2, OM, LAM, M0 = acb(a1), acb(mu), acb(2 * sg * sg), acb(om), acb(lam), acb(m0)

    def f(s, _analytic):
        sk = acb(1)
        for _ in range(k):
            sk = sk * s
        z = s - MU
        return (A1 * sk / (hn + sk) + c * (-(z * z) / S2).exp() * (OM * s).sin()) * (LAM * (s - M0)).exp()

    key = (ctx.prec, tuple(_key(x) for x in a[1:]), _key(lam), _key(m0))
    table = _PRIMITIVES.setdefault(key, {})
    if len(_PRIMITIVES) > 4096:
        _PRIMITIVES.clear()
        table = _PRIMITIVES.setdefault(key, {})
    mk = _key(m)
    if mk not in table:
        fm = float(m)
        near = min(table.items(), key=lambda kv: abs(kv[1][0] - fm), default=None)
        p, Pp = (m0, arb(0)) if near is None or abs(near[1][0] - fm) > abs(float(m0) - fm) else near[1][1:]
        table[mk] = (fm, m, Pp + (acb.integral(f, acb(p), acb(m)).real if not (p == m) else arb(0)))
    out = (-lam * (t - m0)).exp() * table[mk][2]
    for end in (t0, t):  # int over the rest of an end ball: |length| <= rad, the integrand bounded on the ball
        if not end.is_exact():
            bound = abs(_burst(a, end)[0]) * (abs(lam) * abs(t - end).upper()).exp()
            out += arb(0, 1) * (end.rad() * bound)
    return out


def is_constant(atoms) -> bool:
    return all(a[0] == "poly" and a[2].is_zero() for a in atoms)


def value(atoms, t: arb) -> arb:
    out = arb(0)
    for a in atoms:
        if a[0] == "poly":
            if len(a) > 4 and t.is_exact() and a[4][0].is_exact() and t == a[4][0]:
                out += a[4][1]  # r at the piece's end knot: exactly the knot's value (r is continuous there)
            else:
                out += a[1] + a[2] * (t - a[3])
        elif a[0] == "burst":
            out += _burst(a, t)[0]
        else:
            out += a[1] * (a[2] * t + a[3]).sin()
    return out


def deriv(atoms, t: arb) -> arb:
    out = arb(0)
    for a in atoms:
        if a[0] == "poly":
            out += a[2]
        elif a[0] == "burst":
            out += _burst(a, t)[1]
        else:
            out += a[1] * a[2] * (a[2] * t + a[3]).cos()
    return out


def phi(lam: arb, tau: arb) -> arb:
    """int_0^tau e^{-lam (tau - s)} ds."""
    if lam.is_zero():
        return tau
    return -(-lam * tau).expm1() / lam


def kernel(atoms, lam: arb, t0: arb, t: arb) -> arb:
    """int_{t0}^{t} e^{-lam (t - s)} r(s) ds, exactly (closed form per atom)."""
    tau = t - t0
    ph = phi(lam, tau)
    E = (-lam * tau).exp()
    out = arb(0)
    for a in atoms:
        if a[0] == "poly":
            c0 = a[1] + a[2] * (t0 - a[3])
            if a[2].is_zero():
                out += c0 * ph
            elif lam.is_zero():
                out += c0 * tau + a[2] * tau * tau / 2
            else:
                out += c0 * ph + a[2] * (tau - ph) / lam
        elif a[0] == "burst":
            out += _burst_kernel(a, lam, t0, t)
        else:
            A, om, p = a[1], a[2], a[3]
            s0, c0 = (om * t0 + p).sin_cos()
            s1, c1 = (om * t + p).sin_cos()
            out += A * (lam * (s1 - E * s0) - om * (c1 - E * c0)) / (lam * lam + om * om)
    return out
