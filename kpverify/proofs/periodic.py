"""Exactly periodic solutions next to a stored state: frozen memory and a Krawczyk test on P^m (arXiv:2603.03891).

``frozen_orbit``: a state with H = mean r exactly whose memory never moves over a period (every
element free or on a flat curve piece, no play event): then H is constant and u(T) = u(0).
``krawczyk``: the reduced Poincare map z = (u, free w) -> z(mT) has a unique fixed point in a tiny
box B when the Krawczyk image of B lies inside B; the point image comes from a point run, the
derivative over B from the box run's pieces (``jacobian``).  The argument: docs/proofs.md.
"""

from __future__ import annotations

import math

from flint import arb, arb_mat, ctx

from .balls import NotProved
from .signals import kernel, phi


# --------------------------------------------------------------------------- frozen memory


def _free_interval(op, i, w):
    """[L, R] (floats): u keeps element i (value w) constant while u stays in it (L = min{gamma_l >= w},
    R = max{gamma_r <= w})."""
    res = op.left[i].first_reach(arb(w))
    L = math.inf if res is None else (-math.inf if res[0] == "always" else float(res[0].mid()))
    res = op.right[i].mirrored().first_reach(arb(-w))
    R = -math.inf if res is None else (math.inf if res[0] == "always" else -float(res[0].mid()))
    return L, R


def frozen_orbit(st, u0, w0, order, steps, label):
    """(u0*, spec) of a T-periodic frozen-memory orbit within 1e-6 (relative) of (u0, w0), or None if not applicable.

    One free element k takes w_k = (mean r - offset - sum_{i != k} c_i w_i)/c_k (a ball holding the exact
    value), so H = mean r exactly; u0 moves into the range where the orbit u0 + K int (r - mean) keeps every
    element constant.  Proved by the run: no play event, every on-curve element on a flat piece."""
    op, T = st.op, st.period() * order
    if w0 is None or not op.slope.is_zero() or op.m == 0:
        return None
    w = [float(x) for x in w0]
    mean = st.sig.mean()
    H = float(op.offset.mid()) + sum(float(c.mid()) * x for c, x in zip(op.c, w))
    if abs(H - float(mean.mid())) > 1e-9 * (1 + abs(float(mean.mid()))):
        return None
    ivs = []
    for i in range(op.m):
        try:
            ivs.append(_free_interval(op, i, w[i]))
        except NotProved:
            return None
    free = [i for i in range(op.m) if not op.c[i].is_zero()
            and op.right[i](arb(u0)) < arb(w[i]) and arb(w[i]) < op.left[i](arb(u0))]
    if not free:
        return None
    k = max(free, key=lambda i: min(u0 - ivs[i][0], ivs[i][1] - u0) * abs(float(op.c[i].mid())))
    rest = op.offset + sum((op.c[i] * arb(w[i]) for i in range(op.m) if i != k), arb(0))
    wk = (mean - rest) / op.c[k]
    # the u-range of the orbit: G(t) = K int_0^t (r - mean), sampled (a choice only; the run proves it)
    atoms_at = lambda s: st.sig.atoms(s)
    bps = [arb(0)] + st.sig.breakpoints(float(T.upper())) + [T]
    acc, gmin, gmax = arb(0), 0.0, 0.0
    for a, b in zip(bps[:-1], bps[1:]):
        atoms = atoms_at(a)
        for j in range(1, 65):
            t = a + (b - a) * j / 64
            val = st.K * (acc + kernel(atoms, arb(0), a, t) - mean * (t - a))
            gmin, gmax = min(gmin, float(val.mid())), max(gmax, float(val.mid()))
        acc += kernel(atoms, arb(0), a, b) - mean * (b - a)
    ivs[k] = _free_interval(op, k, float(wk.mid()))
    lo_u = max(iv[0] for iv in ivs) - gmin
    hi_u = min(iv[1] for iv in ivs) - gmax
    if not lo_u < hi_u:
        return None
    margin = min(1e-9 * max(1.0, abs(u0)), (hi_u - lo_u) / 4)
    u_star = min(max(u0, lo_u + margin), hi_u - margin)
    if abs(u_star - u0) > 1e-6 * max(1.0, abs(u0)):  # not the file's orbit any more
        return None
    spec = [("w", wk if i == k else arb(w[i])) for i in range(op.m)]
    try:
        fl = st.flow(arb(u_star), spec, T)
    except NotProved:
        return None
    if any(kind == "play" for kind, _ in fl.events):
        return None
    for p in fl.pieces:
        for i, m in enumerate(p.modes):
            if m[0] == "on" and not (op.right if m[1] == "r" else op.left)[i].coef(m[2])[1].is_zero():
                return None
    if not fl.u.overlaps(arb(u_star)):  # u(T) = u(0) must hold for the exact state: a failed consistency
        raise NotProved(f"{label}: the frozen orbit does not return (checker inconsistency)")
    steps.append(f"{label}: frozen-memory orbit: w_{k} = (mean r - offset - sum_(i != {k}) c_i w_i)/c_{k} exactly "
                 f"(file: {w[k]!r}), u0 = {u_star!r} (file: {u0!r}); no play event and every on-curve element on a "
                 "flat piece over the period (proved), so H = mean r throughout and the orbit is exactly T-periodic")
    return arb(u_star), spec


# --------------------------------------------------------------------------- the derivative of P^m


def jacobian(fl, spec, free, u0):
    """d z(mT) / d z(0) over every state of the run, z = (u, w_i for i in ``free``) (list of rows).

    Valid when the run isolated the same event sequence for every state (``Flow`` proves that): on a piece
    dz/dt is linear (du' = -lam du - K sum_free c_i dw_i), at a turn u' = 0 so an element leaving its curve
    takes dw = b du, at a play event u' is continuous and the element's dw becomes b du (slaved)."""
    op, K = fl.op, fl.K
    n = 1 + len(free)
    unit = lambda j: [arb(1) if q == j else arb(0) for q in range(n)]
    Su, Sw = unit(0), {i: unit(1 + q) for q, i in enumerate(free)}

    def slope(i, m):
        return (op.right if m[1] == "r" else op.left)[i].coef(m[2])[1]

    first = fl.pieces[0].modes
    for i, (kind, val) in enumerate(spec):
        if kind == "on" and first[i][0] == "f":
            c = op.right[i] if val == "r" else op.left[i]
            j = c.locate(u0, 1)
            if j is None or j != c.locate(u0, -1):
                raise NotProved("the periodic state sits on a curve knot")
            Sw[i] = [c.coef(j)[1] * x for x in Su]
        elif kind != "on" and first[i][0] != "f":
            raise NotProved("a free element of the periodic state is on its curve at once")
    for k, p in enumerate(fl.pieces):
        if p.rest:
            raise NotProved("a rest stretch in the period (no derivative of the Poincare map)")
        tau = p.t1 - p.t0
        E, ph = (-p.lam * tau).exp(), phi(p.lam, tau)
        acc = [arb(0)] * n
        for i, m in enumerate(p.modes):
            if m[0] == "f":
                acc = [a + op.c[i] * s for a, s in zip(acc, Sw[i])]
        Su = [E * s - K * ph * a for s, a in zip(Su, acc)]
        if k + 1 < len(fl.pieces):
            for i, (pm, qm) in enumerate(zip(p.modes, fl.pieces[k + 1].modes)):
                if pm[0] == "on" and qm[0] == "f":
                    Sw[i] = [slope(i, pm) * s for s in Su]
                elif pm[0] == "f" and qm[0] == "on":
                    Sw.pop(i, None)
    if fl.pieces[-1].t1 is not fl.t_end:  # the last stretch ended at the period, not at an event
        raise NotProved("an event at the end of the period")
    last = fl.pieces[-1].modes
    for i, (kind, val) in enumerate(spec):
        if (kind == "on") != (last[i][0] == "on") or (kind == "on" and last[i][1] != val):
            raise NotProved(f"the memory does not return to the same chart after the period (element {i})")
    return [Su] + [Sw[i] for i in free]


def _eye(n):
    return arb_mat([[1 if i == j else 0 for j in range(n)] for i in range(n)])


def _state(fl, free):
    return [fl.u] + [fl.modes[i][1] for i in free]


def charts(st, u0, w) -> list[str]:
    """Each element's chart at the stored state: "l" on gamma_l, "r" on gamma_r (within 1e-9), else "w" (free)."""
    kinds = []
    for i in range(st.op.m):
        if w[i] is None:
            kinds.append("r")
            continue
        gl, gr = float(st.op.left[i](arb(u0)).mid()), float(st.op.right[i](arb(u0)).mid())
        kinds.append("l" if abs(w[i] - gl) <= 1e-9 * max(1.0, abs(gl)) else
                     "r" if abs(w[i] - gr) <= 1e-9 * max(1.0, abs(gr)) else "w")
    return kinds


def krawczyk(st, u0, w0, order, steps, label):
    """(ball u, spec) around the stored state holding a unique exactly mT-periodic state, or None.

    z = (u, free w); F(z) = P^m(z) - z.  Newton steps on point runs refine the stored z; then for the box
    B = z +- rho: K(B) = z - C F(z) + (I - C (J(B) - I)) (B - z) inside B proves a unique zero in B
    (Krawczyk), J(B) enclosing DP^m over B (``jacobian`` on the box run), C = (J(z) - I)^{-1} (any matrix)."""
    T = st.period() * order
    w = [None] * st.op.m if w0 is None else [float(x) for x in w0]
    kinds = charts(st, u0, w)
    free = [i for i, k in enumerate(kinds) if k == "w"]
    n = 1 + len(free)

    def spec_of(z):
        return [("w", z[1 + free.index(i)]) if k == "w" else ("on", k) for i, k in enumerate(kinds)]

    z = [arb(u0)] + [arb(w[i]) for i in free]
    try:
        for it in range(7):
            fl = st.flow(z[0], spec_of(z), T)
            J = arb_mat(jacobian(fl, spec_of(z), free, z[0]))
            F = [a - b for a, b in zip(_state(fl, free), z)]
            C = (J - _eye(n)).mid().inv().mid()
            dz = C * arb_mat([[f] for f in F])
            if all(float(abs(dz[q, 0]).upper()) <= 2.0 ** (-(ctx.prec - 24)) * (1 + abs(float(z[q].mid())))
                   for q in range(n)) or it == 6:
                break
            z = [(z[q] - dz[q, 0]).mid() for q in range(n)]
        moved = max(abs(float((x - x0).mid())) / (1 + abs(x0)) for x, x0 in zip(z, [u0] + [w[i] for i in free]))
        if moved > 1e-6:
            steps.append(f"{label}: Newton left the stored state (relative move {moved:.1e} > 1e-6)")
            return None
        rho = [2.0 ** (-(ctx.prec // 2)) * (1 + abs(float(x.mid()))) for x in z]
        B = [arb(x, r) for x, r in zip(z, rho)]
        fb = st.flow(B[0], spec_of(B), T)
        JB = arb_mat(jacobian(fb, spec_of(B), free, B[0]))
    except NotProved as exc:
        steps.append(f"{label}: Krawczyk test not completed ({exc})")
        return None
    except ZeroDivisionError:
        return None
    M = _eye(n) - C * (JB - _eye(n))
    Kz = arb_mat([[x] for x in z]) - C * arb_mat([[f] for f in F]) + M * arb_mat([[arb(0, r)] for r in rho])
    if all(Kz[q, 0].lower() > B[q].lower() and Kz[q, 0].upper() < B[q].upper() for q in range(n)):
        steps.append(f"{label}: Krawczyk: z = (u, free w) of dimension {n}, B = z +- {max(rho):.1e}, K(B) inside B "
                     f"with DP^{order} enclosed over B: a unique {order}T-periodic state in B")
        return B[0], spec_of(B)
    steps.append(f"{label}: Krawczyk image not inside B (radius {max(rho):.1e})")
    return None
