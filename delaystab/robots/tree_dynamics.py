"""M(q) and C(q, q') q' + G(q) of a URDF arm in plain loops that numba compiles: the compiled
loop of `delaystab.sim.rigid_body_compiled` runs on them instead of calling Pinocchio.

The arm is the kinematic tree of a Pinocchio model (`delaystab.robots.pinocchio_model`) whose
joints each have one coordinate (revolute or prismatic about a fixed unit axis: Pinocchio's
RX, RY, RZ, RevoluteUnaligned, PX, PY, PZ, PrismaticUnaligned); `parameters` flattens it into
one float array, read from the model Pinocchio built (joint placements, axes, the bodies'
inertias with the payload and the locked subtrees merged in, armature, gravity), so it is
the same arm, not a second reading of the URDF. The algorithms are Featherstone's
(R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008): the recursive
Newton-Euler algorithm (RNEA, sec. 5.3) at zero joint acceleration for the bias
C(q, q') q' + G(q), and the composite-rigid-body algorithm (CRBA, sec. 6.2) for M(q), with
spatial vectors written as pairs of 3-vectors (linear, angular) in each joint's frame, the
convention of Pinocchio (J. Carpentier et al., "The Pinocchio C++ library", SII 2019).
tests/robots checks both against Pinocchio's `crba` and `nonLinearEffects` to 1e-12.

Units: rad (m for prismatic joints), kg, m, kg m^2, N m (N).
"""

from __future__ import annotations

import math

import numpy as np

#: the joint kinds (`parameters`): a rotation about the axis, a translation along it
REVOLUTE, PRISMATIC = 0, 1
#: numbers per joint in the parameter array: parent, kind, axis (3), placement rotation (9,
#: row-major) and translation (3), mass, centre of mass (3), inertia about it (9), armature
PER_JOINT = 31
#: scratch numbers per joint at the array's end (the functions below overwrite them):
#: rotation (9) and translation (3) of the joint frame in its parent's, velocity (6),
#: acceleration (6), force (6), composite mass (1), first moment (3), inertia (9)
SCRATCH = 43
#: the head: gravity (3) [m/s^2], the joint count
HEAD = 4

_KINDS = {"JointModelRX": (REVOLUTE, (1.0, 0.0, 0.0)), "JointModelRY": (REVOLUTE, (0.0, 1.0, 0.0)),
          "JointModelRZ": (REVOLUTE, (0.0, 0.0, 1.0)), "JointModelPX": (PRISMATIC, (1.0, 0.0, 0.0)),
          "JointModelPY": (PRISMATIC, (0.0, 1.0, 0.0)), "JointModelPZ": (PRISMATIC, (0.0, 0.0, 1.0)),
          "JointModelRevoluteUnaligned": (REVOLUTE, None),
          "JointModelPrismaticUnaligned": (PRISMATIC, None)}


def unsupported(model) -> str | None:
    """Why the Pinocchio ``model`` has no `parameters` (a joint of another kind, or one whose
    coordinate is not its index), or None."""
    for k in range(1, model.njoints):
        joint = model.joints[k]
        if joint.shortname() not in _KINDS:
            return f"joint {model.names[k]} is a {joint.shortname()}"
        if joint.nq != 1 or joint.idx_q != k - 1 or joint.idx_v != k - 1:
            return f"joint {model.names[k]} is not coordinate {k - 1}"
    return None


def parameters(model) -> np.ndarray:
    """The flat array of the Pinocchio ``model`` that `mass_matrix` and `bias` read (layout:
    `HEAD`, then `PER_JOINT` numbers per joint, then `SCRATCH` per joint), or ValueError
    when `unsupported` says why not."""
    why = unsupported(model)
    if why:
        raise ValueError(why)
    n = model.njoints - 1
    par = np.zeros(HEAD + (PER_JOINT + SCRATCH) * n)
    par[0:3] = np.asarray(model.gravity.linear, dtype=float)
    par[3] = n
    armature = np.asarray(model.armature, dtype=float)
    for k in range(1, n + 1):
        kind, axis = _KINDS[model.joints[k].shortname()]
        if axis is None:
            axis = np.asarray(model.joints[k].extract().axis, dtype=float)
        placement = model.jointPlacements[k]
        inertia = model.inertias[k]
        row = np.concatenate([[model.parents[k] - 1, kind], axis,
                              np.asarray(placement.rotation, dtype=float).ravel(),
                              np.asarray(placement.translation, dtype=float),
                              [inertia.mass], np.asarray(inertia.lever, dtype=float),
                              np.asarray(inertia.inertia, dtype=float).ravel(),
                              [armature[k - 1]]])
        par[HEAD + PER_JOINT * (k - 1):HEAD + PER_JOINT * k] = row
    return par


# numba code ------------------------------------------------------------------------------

def tree_frames(par, q):
    """Each joint frame in its parent's at q: rotation and translation into the scratch."""
    n = int(par[3])
    base = HEAD + PER_JOINT * n
    for k in range(n):
        o = HEAD + PER_JOINT * k
        s = base + SCRATCH * k
        ax, ay, az = par[o + 2], par[o + 3], par[o + 4]
        if par[o + 1] == 0:             # revolute: Rpl Rodrigues(axis, q)
            c, sn = math.cos(q[k]), math.sin(q[k])
            v = 1.0 - c
            J00, J01, J02 = c + ax * ax * v, ax * ay * v - az * sn, ax * az * v + ay * sn
            J10, J11, J12 = ay * ax * v + az * sn, c + ay * ay * v, ay * az * v - ax * sn
            J20, J21, J22 = az * ax * v - ay * sn, az * ay * v + ax * sn, c + az * az * v
            for r in range(3):
                p0, p1, p2 = par[o + 5 + 3 * r], par[o + 6 + 3 * r], par[o + 7 + 3 * r]
                par[s + 3 * r] = p0 * J00 + p1 * J10 + p2 * J20
                par[s + 3 * r + 1] = p0 * J01 + p1 * J11 + p2 * J21
                par[s + 3 * r + 2] = p0 * J02 + p1 * J12 + p2 * J22
            for r in range(3):
                par[s + 9 + r] = par[o + 14 + r]
        else:                           # prismatic: Rpl, ppl + Rpl axis q
            for r in range(9):
                par[s + r] = par[o + 5 + r]
            for r in range(3):
                par[s + 9 + r] = par[o + 14 + r] + q[k] * (
                    par[o + 5 + 3 * r] * ax + par[o + 6 + 3 * r] * ay + par[o + 7 + 3 * r] * az)


def bias(par, q, dq, out):
    """out = C(q, q') q' + G(q) [N m]: the RNEA at zero joint acceleration, gravity as the
    base's acceleration -g (Featherstone sec. 5.3)."""
    tree_frames(par, q)
    framed_bias(par, dq, out)


def framed_bias(par, dq, out):
    """`bias` on the frames `tree_frames` left in the scratch."""
    n = int(par[3])
    base = HEAD + PER_JOINT * n
    for k in range(n):
        o = HEAD + PER_JOINT * k
        s = base + SCRATCH * k
        parent = int(par[o])
        if parent < 0:
            vp0 = vp1 = vp2 = wp0 = wp1 = wp2 = 0.0
            ap0, ap1, ap2 = -par[0], -par[1], -par[2]
            bp0 = bp1 = bp2 = 0.0
        else:
            t = base + SCRATCH * parent
            vp0, vp1, vp2 = par[t + 12], par[t + 13], par[t + 14]
            wp0, wp1, wp2 = par[t + 15], par[t + 16], par[t + 17]
            ap0, ap1, ap2 = par[t + 18], par[t + 19], par[t + 20]
            bp0, bp1, bp2 = par[t + 21], par[t + 22], par[t + 23]
        px, py, pz = par[s + 9], par[s + 10], par[s + 11]
        # the parent's motion at this frame's origin: (v + w x p, w), (a + b x p, b)
        lv0 = vp0 + wp1 * pz - wp2 * py
        lv1 = vp1 + wp2 * px - wp0 * pz
        lv2 = vp2 + wp0 * py - wp1 * px
        la0 = ap0 + bp1 * pz - bp2 * py
        la1 = ap1 + bp2 * px - bp0 * pz
        la2 = ap2 + bp0 * py - bp1 * px
        R = par[s:s + 9]
        v0 = R[0] * lv0 + R[3] * lv1 + R[6] * lv2      # R^T (...): into this joint's frame
        v1 = R[1] * lv0 + R[4] * lv1 + R[7] * lv2
        v2 = R[2] * lv0 + R[5] * lv1 + R[8] * lv2
        w0 = R[0] * wp0 + R[3] * wp1 + R[6] * wp2
        w1 = R[1] * wp0 + R[4] * wp1 + R[7] * wp2
        w2 = R[2] * wp0 + R[5] * wp1 + R[8] * wp2
        a0 = R[0] * la0 + R[3] * la1 + R[6] * la2
        a1 = R[1] * la0 + R[4] * la1 + R[7] * la2
        a2 = R[2] * la0 + R[5] * la1 + R[8] * la2
        b0 = R[0] * bp0 + R[3] * bp1 + R[6] * bp2
        b1 = R[1] * bp0 + R[4] * bp1 + R[7] * bp2
        b2 = R[2] * bp0 + R[5] * bp1 + R[8] * bp2
        sx, sy, sz = par[o + 2] * dq[k], par[o + 3] * dq[k], par[o + 4] * dq[k]
        if par[o + 1] == 0:             # revolute: w += axis q'; a += v x S q', b += w x S q'
            w0 += sx
            w1 += sy
            w2 += sz
            a0 += v1 * sz - v2 * sy
            a1 += v2 * sx - v0 * sz
            a2 += v0 * sy - v1 * sx
            b0 += w1 * sz - w2 * sy
            b1 += w2 * sx - w0 * sz
            b2 += w0 * sy - w1 * sx
        else:                           # prismatic: v += axis q'; a += w x S q'
            v0 += sx
            v1 += sy
            v2 += sz
            a0 += w1 * sz - w2 * sy
            a1 += w2 * sx - w0 * sz
            a2 += w0 * sy - w1 * sx
        par[s + 12], par[s + 13], par[s + 14] = v0, v1, v2
        par[s + 15], par[s + 16], par[s + 17] = w0, w1, w2
        par[s + 18], par[s + 19], par[s + 20] = a0, a1, a2
        par[s + 21], par[s + 22], par[s + 23] = b0, b1, b2
        # f = I a + v x* (I v), I the body's spatial inertia about this frame's origin
        m = par[o + 17]
        cx, cy, cz = par[o + 18], par[o + 19], par[o + 20]
        Ic = par[o + 21:o + 30]
        hx, hy, hz = m * cx, m * cy, m * cz
        Lv0 = m * v0 - (hy * w2 - hz * w1)          # linear momentum m v - h x w
        Lv1 = m * v1 - (hz * w0 - hx * w2)
        Lv2 = m * v2 - (hx * w1 - hy * w0)
        La0 = m * a0 - (hy * b2 - hz * b1)
        La1 = m * a1 - (hz * b0 - hx * b2)
        La2 = m * a2 - (hx * b1 - hy * b0)
        cc = cx * cx + cy * cy + cz * cz            # I_O = I_c + m (|c|^2 1 - c c^T)
        I00 = Ic[0] + m * (cc - cx * cx)
        I01 = Ic[1] - m * cx * cy
        I02 = Ic[2] - m * cx * cz
        I11 = Ic[4] + m * (cc - cy * cy)
        I12 = Ic[5] - m * cy * cz
        I22 = Ic[8] + m * (cc - cz * cz)
        Av0 = I00 * w0 + I01 * w1 + I02 * w2 + (hy * v2 - hz * v1)   # I_O w + h x v
        Av1 = I01 * w0 + I11 * w1 + I12 * w2 + (hz * v0 - hx * v2)
        Av2 = I02 * w0 + I12 * w1 + I22 * w2 + (hx * v1 - hy * v0)
        Aa0 = I00 * b0 + I01 * b1 + I02 * b2 + (hy * a2 - hz * a1)
        Aa1 = I01 * b0 + I11 * b1 + I12 * b2 + (hz * a0 - hx * a2)
        Aa2 = I02 * b0 + I12 * b1 + I22 * b2 + (hx * a1 - hy * a0)
        # (v, w) x* (L, A) = (w x L, w x A + v x L)
        par[s + 24] = La0 + (w1 * Lv2 - w2 * Lv1)
        par[s + 25] = La1 + (w2 * Lv0 - w0 * Lv2)
        par[s + 26] = La2 + (w0 * Lv1 - w1 * Lv0)
        par[s + 27] = Aa0 + (w1 * Av2 - w2 * Av1) + (v1 * Lv2 - v2 * Lv1)
        par[s + 28] = Aa1 + (w2 * Av0 - w0 * Av2) + (v2 * Lv0 - v0 * Lv2)
        par[s + 29] = Aa2 + (w0 * Av1 - w1 * Av0) + (v0 * Lv1 - v1 * Lv0)
    for k in range(n - 1, -1, -1):
        o = HEAD + PER_JOINT * k
        s = base + SCRATCH * k
        f0, f1, f2 = par[s + 24], par[s + 25], par[s + 26]
        n0, n1, n2 = par[s + 27], par[s + 28], par[s + 29]
        if par[o + 1] == 0:
            out[k] = par[o + 2] * n0 + par[o + 3] * n1 + par[o + 4] * n2
        else:
            out[k] = par[o + 2] * f0 + par[o + 3] * f1 + par[o + 4] * f2
        parent = int(par[o])
        if parent >= 0:
            _force_to_parent(par, s, base + SCRATCH * parent + 24, f0, f1, f2, n0, n1, n2)


def _force_to_parent(par, s, t, f0, f1, f2, n0, n1, n2):
    """Add the force (f, n) of the frame at scratch s to the 6 numbers at t, in the parent's
    frame: (R f, R n + p x R f)."""
    R = par[s:s + 9]
    px, py, pz = par[s + 9], par[s + 10], par[s + 11]
    g0 = R[0] * f0 + R[1] * f1 + R[2] * f2
    g1 = R[3] * f0 + R[4] * f1 + R[5] * f2
    g2 = R[6] * f0 + R[7] * f1 + R[8] * f2
    par[t] += g0
    par[t + 1] += g1
    par[t + 2] += g2
    par[t + 3] += R[0] * n0 + R[1] * n1 + R[2] * n2 + (py * g2 - pz * g1)
    par[t + 4] += R[3] * n0 + R[4] * n1 + R[5] * n2 + (pz * g0 - px * g2)
    par[t + 5] += R[6] * n0 + R[7] * n1 + R[8] * n2 + (px * g1 - py * g0)


def mass_matrix(par, q, M):
    """M = M(q) [kg m^2] (symmetric, armature on the diagonal): the CRBA (Featherstone sec.
    6.2), each composite inertia as mass, first moment h = m c and inertia about the joint
    frame's origin, moved to the parent by I' = R I R^T - p (R h)^T - (R h) p^T
    + 2 (R h . p) 1 - m (p p^T - |p|^2 1), h' = R h + m p."""
    tree_frames(par, q)
    framed_mass_matrix(par, M)


def framed_mass_matrix(par, M):
    """`mass_matrix` on the frames `tree_frames` left in the scratch."""
    n = int(par[3])
    base = HEAD + PER_JOINT * n
    for k in range(n):
        o = HEAD + PER_JOINT * k
        s = base + SCRATCH * k
        m = par[o + 17]
        cx, cy, cz = par[o + 18], par[o + 19], par[o + 20]
        cc = cx * cx + cy * cy + cz * cz
        par[s + 30] = m
        par[s + 31], par[s + 32], par[s + 33] = m * cx, m * cy, m * cz
        c = (cx, cy, cz)
        for r in range(3):
            for col in range(3):
                par[s + 34 + 3 * r + col] = (par[o + 21 + 3 * r + col]
                                             + m * ((cc if r == col else 0.0) - c[r] * c[col]))
    for k in range(n - 1, -1, -1):
        o = HEAD + PER_JOINT * k
        s = base + SCRATCH * k
        m = par[s + 30]
        hx, hy, hz = par[s + 31], par[s + 32], par[s + 33]
        I = par[s + 34:s + 43]
        ax, ay, az = par[o + 2], par[o + 3], par[o + 4]
        if par[o + 1] == 0:             # F = I_c S, S = (0, axis): (axis x h, I_O axis)
            f0, f1, f2 = ay * hz - az * hy, az * hx - ax * hz, ax * hy - ay * hx
            n0 = I[0] * ax + I[1] * ay + I[2] * az
            n1 = I[3] * ax + I[4] * ay + I[5] * az
            n2 = I[6] * ax + I[7] * ay + I[8] * az
            M[k, k] = ax * n0 + ay * n1 + az * n2 + par[o + 30]
        else:                           # S = (axis, 0): (m axis, h x axis)
            f0, f1, f2 = m * ax, m * ay, m * az
            n0, n1, n2 = hy * az - hz * ay, hz * ax - hx * az, hx * ay - hy * ax
            M[k, k] = m + par[o + 30]
        j = k
        parent = int(par[o])
        while parent >= 0:
            sj = base + SCRATCH * j
            R = par[sj:sj + 9]
            px, py, pz = par[sj + 9], par[sj + 10], par[sj + 11]
            g0 = R[0] * f0 + R[1] * f1 + R[2] * f2
            g1 = R[3] * f0 + R[4] * f1 + R[5] * f2
            g2 = R[6] * f0 + R[7] * f1 + R[8] * f2
            e0 = R[0] * n0 + R[1] * n1 + R[2] * n2 + (py * g2 - pz * g1)
            e1 = R[3] * n0 + R[4] * n1 + R[5] * n2 + (pz * g0 - px * g2)
            e2 = R[6] * n0 + R[7] * n1 + R[8] * n2 + (px * g1 - py * g0)
            f0, f1, f2, n0, n1, n2 = g0, g1, g2, e0, e1, e2
            j = parent
            oj = HEAD + PER_JOINT * j
            if par[oj + 1] == 0:
                value = par[oj + 2] * n0 + par[oj + 3] * n1 + par[oj + 4] * n2
            else:
                value = par[oj + 2] * f0 + par[oj + 3] * f1 + par[oj + 4] * f2
            M[k, j] = value
            M[j, k] = value
            parent = int(par[oj])
        parent = int(par[o])
        if parent >= 0:                 # the composite moves into its parent
            t = base + SCRATCH * parent
            R = par[s:s + 9]
            px, py, pz = par[s + 9], par[s + 10], par[s + 11]
            g0 = R[0] * hx + R[1] * hy + R[2] * hz
            g1 = R[3] * hx + R[4] * hy + R[5] * hz
            g2 = R[6] * hx + R[7] * hy + R[8] * hz
            p = (px, py, pz)
            g = (g0, g1, g2)
            gp = g0 * px + g1 * py + g2 * pz
            pp = px * px + py * py + pz * pz
            for r in range(3):
                ri0 = R[3 * r] * I[0] + R[3 * r + 1] * I[3] + R[3 * r + 2] * I[6]   # (R I)[r]
                ri1 = R[3 * r] * I[1] + R[3 * r + 1] * I[4] + R[3 * r + 2] * I[7]
                ri2 = R[3 * r] * I[2] + R[3 * r + 1] * I[5] + R[3 * r + 2] * I[8]
                for col in range(3):
                    rot = ri0 * R[3 * col] + ri1 * R[3 * col + 1] + ri2 * R[3 * col + 2]
                    diag = (2.0 * gp + m * pp) if r == col else 0.0
                    par[t + 34 + 3 * r + col] += (rot - p[r] * g[col] - g[r] * p[col] + diag
                                                  - m * p[r] * p[col])
            par[t + 30] += m
            par[t + 31] += g0 + m * px
            par[t + 32] += g1 + m * py
            par[t + 33] += g2 + m * pz


def rigid_arm_terms(model, q, dq, par, M, h, G):
    """The closed loop's ``arm_terms`` for URDF arms (`delaystab.sim.closed_loop`): M(q),
    h = C(q, q') q' + G(q) and G = 0 (the loop uses h + G only); ``model`` is unused."""
    tree_frames(par, q)
    framed_mass_matrix(par, M)
    framed_bias(par, dq, h)
    for k in range(G.shape[0]):
        G[k] = 0.0
