// The models the static panels run, mirroring lib: the modified-DH chain and the analytic IK
// of the AL5B (lib.lynxmotion), the blend profile (lib.trajectory) and the planar 3-RRR's
// IK (lib.parallel). Every number comes from a panel's DATA, written by lib.widgets from
// lib's own tables when the notebook runs; bookModel(DATA) returns the model's functions.

function bookModel(DATA) {
  const { arm: ARM, rrr: RRR } = DATA;
  const PI = Math.PI;

  // (-pi, pi], as lynxmotion.wrap
  function wrap(angle) {
    const m = (PI - angle) - 2 * PI * Math.floor((PI - angle) / (2 * PI));
    const w = PI - m;
    return w <= -PI ? w + 2 * PI : w;
  }

  // modified-DH link transform R_x(alpha) T_x(a) R_z(theta) T_z(d), row-major 4x4
  function link(alpha, a, theta, d) {
    const ca = Math.cos(alpha), sa = Math.sin(alpha), ct = Math.cos(theta), st = Math.sin(theta);
    return [ct, -st, 0, a, st * ca, ct * ca, -sa, -d * sa, st * sa, ct * sa, ca, d * ca,
            0, 0, 0, 1];
  }

  function matmul(A, B) {
    const C = new Array(16);
    for (let i = 0; i < 4; i++) {
      for (let j = 0; j < 4; j++) {
        C[4 * i + j] = A[4 * i] * B[j] + A[4 * i + 1] * B[4 + j] + A[4 * i + 2] * B[8 + j]
          + A[4 * i + 3] * B[12 + j];
      }
    }
    return C;
  }

  // every frame T_0_0 .. T_0_5 of the chain at joint angles q [rad]
  function frames(q) {
    let T = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
    const out = [T];
    for (let i = 0; i < ARM.alpha.length; i++) {
      T = matmul(T, link(ARM.alpha[i], ARM.a[i], q[i], ARM.d[i]));
      out.push(T);
    }
    return out;
  }

  // the tool pose T_0_5 (row-major 4x4)
  function fk(q) {
    const all = frames(q);
    return all[all.length - 1];
  }

  function pitch(q) {
    return q[1] + q[2] + q[3];
  }

  function withinLimits(q) {
    const tol = 1e-12;
    return ARM.limits.every(([lo, hi], i) => q[i] >= lo - tol && q[i] <= hi + tol);
  }

  // every IK solution in the four slots of lynxmotion.IK_BRANCHES: {q: [4][5] or null, ok: [4]}
  function ikSlots(p, psi, roll = 0) {
    const [A3, A4, D1, D5] = [ARM.a3, ARM.a4, ARM.d1, ARM.d5];
    const rho = Math.hypot(p[0], p[1]);
    const q1f = rho > ARM.axisTol ? Math.atan2(p[1], p[0]) : 0;
    const q = [], ok = [];
    const longest = A3 + A4, shortest = Math.abs(A3 - A4);
    for (const [q1, w] of [[q1f, rho], [q1f + PI, -rho]]) {
      const u = w + D5 * Math.sin(psi);
      const v = p[2] - D1 - D5 * Math.cos(psi);
      const r = Math.hypot(u, v);
      const reachable = r <= longest + ARM.edgeTol && r >= shortest - ARM.edgeTol;
      const edge = reachable && (r >= longest - ARM.edgeTol || r <= shortest + ARM.edgeTol);
      const c3 = Math.min(1, Math.max(-1, (r * r - A3 * A3 - A4 * A4) / (2 * A3 * A4)));
      const s3sq = Math.max(longest - r, 0) * (longest + r) * Math.max(r - shortest, 0)
        * (r + shortest);
      const s3abs = edge ? 0 : Math.sqrt(s3sq) / (2 * A3 * A4);
      const side = u < 0 ? 1 : -1;
      const toward = Math.hypot(u, v) > ARM.axisTol ? Math.atan2(v, u) : 0;
      const along = (r * r + A3 * A3 - A4 * A4) / (2 * A3);
      [side * s3abs, -side * s3abs].forEach((s3, elbow) => {
        const good = elbow === 0 ? reachable : reachable && !edge;
        ok.push(good);
        if (!good) { q.push(null); return; }
        const q3 = Math.atan2(s3, c3);
        const q2 = toward - Math.atan2(A4 * s3, along);
        const q4 = psi - q2 - q3;
        q.push([q1, q2, q3, q4, roll].map(wrap));
      });
    }
    return { q, ok };
  }

  // the solutions alone, in slot order, each with its branch name and limit flag
  function ik(p, psi, roll = 0) {
    const { q, ok } = ikSlots(p, psi, roll);
    return q.map((qk, k) => ok[k] && { q: qk, branch: ARM.branches[k], inside: withinLimits(qk) })
      .filter(Boolean);
  }

  // the accelerate-cruise-decelerate profile of trajectory.blend_profile: its times, the
  // acceleration, and s, speed and acceleration at time t
  function blend(distance, u, r) {
    if (!(distance > 0 && u > 0 && r >= 1)) {
      throw new RangeError("blend needs distance > 0, u > 0 and r >= 1");
    }
    const t2 = distance / u, t1 = t2 / r, T = t1 + t2, a = u / t1;
    const at = t => {
      if (t < t1) return [a * t * t / 2, a * t, a];
      if (t < t2) return [a * t1 * t1 / 2 + u * (t - t1), u, 0];
      return [distance - a * (T - t) ** 2 / 2, a * (T - t), -a];
    };
    return { t1, t2, T, a, peak: u, at };
  }

  // planar 3-RRR: platform joints, and per leg both branches c + d and c - d and reachability
  function platform(x, y, alpha) {
    return RRR.phiOffsets.map(o => [x - RRR.r * Math.cos(alpha + o), y - RRR.r * Math.sin(alpha + o)]);
  }

  function rrrIk(x, y, alpha) {
    const P = platform(x, y, alpha);
    return P.map((pp, i) => {
      const S = RRR.S[i], L = RRR.L;
      const vx = pp[0] - RRR.base[i][0], vy = pp[1] - RRR.base[i][1];
      const e = Math.hypot(vx, vy);
      const ok = e > 0 && e >= Math.abs(S - L) && e <= S + L;
      const c = Math.atan2(vy, vx);
      const d = Math.acos(Math.min(1, Math.max(-1, (S * S + e * e - L * L) / (2 * S * e))));
      const theta = [c + d, c - d];
      const elbows = theta.map(t => [RRR.base[i][0] + S * Math.cos(t), RRR.base[i][1] + S * Math.sin(t)]);
      return { ok, e, theta, elbows, platform: pp };
    });
  }

  return { wrap, frames, fk, pitch, withinLimits, ikSlots, ik, blend, platform, rrrIk };
}
