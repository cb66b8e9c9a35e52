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
    // the elbow's label is the sign of s3 in joint space, "up" for s3 <= 0 (as lib's _solve)
    const side = -1;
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


  // the pitches at which a gripper point has an IK solution, joint limits aside, as
  // lynxmotion.pitch_arcs: four arcs [start, end] (forward family's two, then the back
  // family's), null where an arc does not exist
  function pitchArcs(p) {
    const [A3, A4, D1, D5] = [ARM.a3, ARM.a4, ARM.d1, ARM.d5];
    const rho = Math.hypot(p[0], p[1]), h = p[2] - D1, dist = Math.hypot(rho, h);
    // the reach widened by half of ik's edgeTol, as lynxmotion.pitch_arcs widens it
    const slack = ARM.edgeTol / 2;
    const longest = A3 + A4 + slack, shortest = Math.max(Math.abs(A3 - A4) - slack, 0);
    let sHi, sLo;
    if (dist === 0) {
      sHi = D5 <= longest ? Infinity : -Infinity;
      sLo = D5 >= shortest ? -Infinity : Infinity;
    } else {
      const base = dist * dist + D5 * D5, scale = 2 * D5 * dist;
      sHi = (longest * longest - base) / scale;
      sLo = (shortest * shortest - base) / scale;
    }
    const hiOn = sHi < 1, loOn = sLo > -1;
    const none = sHi < -1 || sLo > 1 || sLo > sHi;
    const clip = s => Math.min(1, Math.max(-1, s));
    const A = Math.asin(clip(sHi)), B = Math.asin(clip(sLo));
    const first = hiOn && loOn ? [B, A] : hiOn ? [-PI - A, A] : loOn ? [B, PI - B] : [-PI, PI];
    const out = [];
    for (const w of [rho, -rho]) {
      const beta = Math.atan2(h, w);
      [[first, !none], [[PI - A, PI - B], hiOn && loOn && !none]].forEach(([[s, e], exists]) => {
        const lo = wrap(s + beta);
        out.push(exists ? [lo, lo + (e - s)] : null);
      });
    }
    return out;
  }

  // their union as disjoint arcs in increasing order of start, as lynxmotion.merge_arcs
  function mergeArcs(arcs) {
    const list = arcs.filter(Boolean);
    if (list.some(([s, e]) => e - s >= 2 * PI - 1e-12)) return [[-PI, PI]];
    const sorted = list.map(([s, e]) => [wrap(s), wrap(s) + (e - s)]).sort((a, b) => a[0] - b[0]);
    const merged = [];
    for (const [s, e] of sorted) {
      if (merged.length && s <= merged[merged.length - 1][1]) {
        merged[merged.length - 1][1] = Math.max(merged[merged.length - 1][1], e);
      } else merged.push([s, e]);
    }
    while (merged.length > 1 && merged[merged.length - 1][1] >= merged[0][0] + 2 * PI) {
      const first = merged.shift();
      merged[merged.length - 1][1] = Math.max(merged[merged.length - 1][1], first[1] + 2 * PI);
    }
    if (merged.length && merged[merged.length - 1][1] - merged[merged.length - 1][0] >= 2 * PI - 1e-12) {
      return [[-PI, PI]];
    }
    return merged;
  }

  const onArcs = (arcs, psi) => arcs.some(([s, e]) => {
    const off = (psi - s) - 2 * PI * Math.floor((psi - s) / (2 * PI));
    return off <= e - s + 1e-12;
  });

  // arcs of pitch in whole degrees, as widgets.format_arcs
  function formatArcs(arcs) {
    const d = a => (a * 180 / PI).toFixed(0);
    if (arcs.length === 1 && arcs[0][1] - arcs[0][0] >= 2 * PI - 1e-12) return "every pitch";
    if (!arcs.length) return "no pitch";
    return arcs.map(([s, e]) => (e > PI ? `${d(s)} to ${d(e - 2 * PI)} deg via 180`
                                         : `${d(s)} to ${d(e)} deg`)).join("; ");
  }

  const FAMILIES = ["forward", "back"];

  // why a target has the solutions it has, as lynxmotion.ik_explain: reason "reached",
  // "limits" or "reach", the wrist centres and their distances, the arcs of pitch, the nearest
  // pitch on them, each solution's joints outside their limits, and the lines of text
  function ikExplain(p, psi) {
    const { q, ok } = ikSlots(p, psi);
    const sols = [];
    q.forEach((qk, k) => {
      if (!ok[k]) return;
      const outside = qk.map((a, j) => a < ARM.limits[j][0] - 1e-12 || a > ARM.limits[j][1] + 1e-12);
      sols.push({ q: qk, branch: ARM.branches[k], outside });
    });
    const rho = Math.hypot(p[0], p[1]);
    const q1 = rho > ARM.axisTol ? Math.atan2(p[1], p[0]) : 0;
    const [c1, s1] = [Math.cos(q1), Math.sin(q1)];
    const wrist = [1, -1].map(sign => {
      const u = sign * rho + ARM.d5 * Math.sin(psi);
      return [sign * u * c1, sign * u * s1, p[2] - ARM.d5 * Math.cos(psi)];
    });
    const distance = wrist.map(w => Math.hypot(Math.hypot(w[0], w[1]), w[2] - ARM.d1));
    const arcs = mergeArcs(pitchArcs(p));
    let nearest = NaN;
    if (arcs.length) {
      if (onArcs(arcs, psi)) nearest = wrap(psi);
      else {
        const ends = [...arcs.map(a => a[0]), ...arcs.map(a => a[1])];
        // the nearest end; of two as near (to 1e-9 rad), the lower pitch
        const gaps = ends.map(e => Math.abs(wrap(wrap(e) - psi)));
        const best = Math.min(...gaps);
        nearest = Math.min(...ends.map(wrap).filter((e, k) => gaps[k] <= best + 1e-9));
      }
    }
    const reach = [Math.abs(ARM.a3 - ARM.a4), ARM.a3 + ARM.a4];
    const reason = !sols.length ? "reach" : sols.every(s => s.outside.some(Boolean)) ? "limits"
      : "reached";
    const d = a => (a * 180 / PI).toFixed(0);
    const lines = [];
    if (reason === "reach") {
      const far = distance.map((r, f) => `${r.toFixed(3)} m (${FAMILIES[f]})`).join(" and ");
      const span = reach[0] === 0 ? `${reach[1].toFixed(3)} m`
        : `${reach[0].toFixed(3)} to ${reach[1].toFixed(3)} m`;
      lines.push(`out of reach: wrist centre ${far} from the shoulder;`, `the links reach ${span}`);
      lines.push(Number.isNaN(nearest) ? "no pitch reaches this point"
        : `nearest pitch that reaches it: ${d(nearest)} deg (of ${formatArcs(arcs)})`);
    } else if (reason === "limits") {
      lines.push("every solution breaks a joint limit:");
      sols.forEach(s => {
        const joints = s.outside.map((bad, j) => bad && `q${j + 1} = ${d(s.q[j])} deg (range `
          + `${d(ARM.limits[j][0])} to ${d(ARM.limits[j][1])})`).filter(Boolean).join(", ");
        lines.push(`${s.branch}: ${joints}`);
      });
    }
    return { reason, sols, wrist, distance, reach, arcs, nearest, lines };
  }

  // the pitches of a grid [deg] at which p has a solution within the limits, as runs
  // [first, last] of consecutive grid values (widgets.pitches_within_limits)
  function pitchesWithinLimits(p, grid) {
    const runs = [];
    let open = null;
    grid.forEach((g, k) => {
      const found = ik(p, g * PI / 180).some(s => s.inside);
      if (found) {
        if (open) open[1] = g; else { open = [g, g]; runs.push(open); }
      } else open = null;
    });
    return runs;
  }

  return { wrap, frames, fk, pitch, withinLimits, ikSlots, ik, blend, platform, rrrIk,
           pitchArcs, mergeArcs, ikExplain, pitchesWithinLimits, formatArcs };
}
