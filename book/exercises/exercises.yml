# The checks of the exercises, one entry per exercise label (the grader and the student
# edition read this file; it never reaches the student edition).
#
#   points   what the exercise is worth in make grade (a share of it per test passed)
#   answer   the answer cell the student edition puts under the exercise: each name the
#            worked solution defines, set to the placeholder ...
#   tests    the tests the student sees in the check cell: [what it tests, expression, hint]
#   hidden   tests only make grade runs, after the visible ones
#   capture  (optional) for an answer that is not plain data (numbers, strings, truth values,
#            lists, dicts with string keys, numpy arrays of numbers or truth values): an
#            expression over the answer's names, run in the student's kernel, that gives
#            the plain data the grader is handed instead of the object
#   rebuild  (optional) an expression over that data, run in the grader's own process, that
#            gives back what the tests use (record(d) turns a dict into an object whose
#            attributes are its keys, recursively)
#
# The grader runs the tests, visible and hidden, in its own process on the handed-in data,
# never in the student's kernel.
#
# An expression sees the notebook's variables and np, shapely, dh, lynxmotion, trajectory,
# obstacles, arm_paths, parallel, bug and rtb (roboticstoolbox), imported afresh. A visible test never holds an expected value:
# it states a property or recomputes with lib what the exercise itself says to compare with.

ex-fk-by-hand:
  points: 1
  answer: |
    by_hand = ...   # the gripper point (x, y, z) in metres, worked out without a computer
  tests:
    - ["by_hand holds three finite coordinates",
       "np.shape(by_hand) == (3,) and bool(np.isfinite(by_hand).all())",
       "write the point as an array of three numbers, x, y and z in metres"]
    - ["by_hand is within the arm's reach of the shoulder",
       "np.shape(by_hand) == (3,) and bool(np.linalg.norm(np.subtract(by_hand, (0, 0, lynxmotion.D1))) <= lynxmotion.A3 + lynxmotion.A4 + lynxmotion.D5 + 1e-12)",
       "no point of the arm is farther from the shoulder than a3 + a4 + d5"]
  hidden:
    - ["by_hand is the gripper point",
       "np.shape(by_hand) == (3,) and bool(np.allclose(by_hand, [0.0, 0.1, 0.3], atol=1e-9))",
       "the elbow straight above the shoulder, the forearm along +y, the gripper up"]

ex-pitch-roll:
  points: 1
  answer: |
    q_a = ...      # (N, 5) random postures, N in the thousands
    q_b = ...      # q_a with only the roll q5 changed
    q_c = ...      # q_a with other q2, q3 and the q4 that keeps the pitch
    moved = ...    # largest change of the gripper point between q_a and q_b, in metres
    turned = ...   # largest change of the approach vector z5 between q_a and q_c
  tests:
    - ["q_a, q_b and q_c are arrays of postures of one shape",
       "np.ndim(q_a) == 2 and np.shape(q_a)[0] > 0 and np.shape(q_a)[1] == 5 and np.shape(q_b) == np.shape(q_a) == np.shape(q_c)",
       "each holds one posture (q1, ..., q5) per row"]
    - ["there are a few thousand postures", "len(q_a) >= 1000",
       "draw at least a thousand postures"]
    - ["q_b differs from q_a in the roll only",
       "bool((np.asarray(q_b)[:, :4] == np.asarray(q_a)[:, :4]).all() and (np.asarray(q_b)[:, 4] != np.asarray(q_a)[:, 4]).any())",
       "copy q_a and draw new values for column 4 only"]
    - ["moved and turned are distances (numbers of at least 0)",
       "float(moved) >= 0 and float(turned) >= 0",
       "take the largest absolute difference over all postures"]
  hidden:
    - ["q_c keeps q1 and the pitch of q_a but not q2",
       "bool(np.allclose(np.asarray(q_c)[:, 0], np.asarray(q_a)[:, 0]) and np.allclose(dh.wrap(lynxmotion.pitch(q_c) - lynxmotion.pitch(q_a)), 0, atol=1e-12) and (np.asarray(q_c)[:, 1] != np.asarray(q_a)[:, 1]).any())",
       "q4 = pitch - q2 - q3"]
    - ["moved is the largest change of the point, and it is zero",
       "abs(float(moved) - np.abs(lynxmotion.fk(q_b)[:, :3, 3] - lynxmotion.fk(q_a)[:, :3, 3]).max()) < 1e-15 and float(moved) < 1e-12",
       "compare the last columns of fk"]
    - ["turned is the largest change of z5, and it is zero",
       "abs(float(turned) - np.abs(lynxmotion.fk(q_c)[:, :3, 2] - lynxmotion.fk(q_a)[:, :3, 2]).max()) < 1e-15 and float(turned) < 1e-12",
       "compare the third columns of fk"]

ex-standard-dh:
  points: 2
  answer: |
    al5b_standard = ...   # the AL5B as a toolbox DHRobot of five RevoluteDH links
    pose_error = ...      # largest difference from lynxmotion.fk over random postures
  capture:
    al5b_standard: "[dict(d=float(link.d), a=float(link.a), alpha=float(link.alpha), offset=float(link.offset), theta=float(link.theta), mdh=bool(link.mdh), revolute=bool(link.isrevolute)) for link in al5b_standard]"
  rebuild:
    al5b_standard: "rtb.DHRobot([(rtb.RevoluteMDH if link['mdh'] else rtb.RevoluteDH)(d=link['d'], a=link['a'], alpha=link['alpha'], offset=link['offset']) if link['revolute'] else (rtb.PrismaticMDH if link['mdh'] else rtb.PrismaticDH)(theta=link['theta'], a=link['a'], alpha=link['alpha'], offset=link['offset']) for link in al5b_standard])"
  tests:
    - ["al5b_standard has five links", "al5b_standard.n == 5",
       "one RevoluteDH per joint"]
    - ["its gripper pose is lynxmotion.fk's at random postures",
       "bool(np.abs(np.array(al5b_standard.fkine(np.random.default_rng(7).uniform(-3, 3, (50, 5))).A).reshape(-1, 4, 4) - lynxmotion.fk(np.random.default_rng(7).uniform(-3, 3, (50, 5)))).max() < 1e-12)",
       "frame i at the far end of link i: which twist turns the shoulder's axis out of the waist's?"]
    - ["pose_error is a number of at least 0", "float(pose_error) >= 0",
       "the largest absolute difference of the 4x4 poses"]
  hidden:
    - ["no joint offsets", "al5b_standard.n == 5 and all(link.offset == 0 for link in al5b_standard)",
       "the table has no offsets"]
    - ["every link is a standard RevoluteDH", "al5b_standard.n == 5 and all(not link.mdh and link.isrevolute for link in al5b_standard)",
       "RevoluteDH, not RevoluteMDH"]
    - ["pose_error is below 1e-12", "float(pose_error) < 1e-12",
       "compare over many postures"]

ex-longer-forearm:
  points: 3
  answer: |
    reach_long = ...   # largest sampled distance of the gripper from the shoulder, in m
    below_long = ...   # share of the sampled points below the table (0 to 1)
  tests:
    - ["reach_long is below the continuous bound",
       "0 < float(reach_long) < lynxmotion.A3 + 0.15 + lynxmotion.D5",
       "no sampled posture holds the arm straight"]
    - ["below_long is a share", "0 <= float(below_long) <= 1",
       "the number of points below the table over all points"]
  hidden:
    - ["reach_long is the largest distance of the 18-sample workspace",
       "abs(float(reach_long) - np.linalg.norm(dh.chain_transform(lynxmotion.ALPHA, np.where(np.arange(5) == 3, 0.15, lynxmotion.A), lynxmotion.D, lynxmotion.workspace_configurations(samples=18))[:, :3, 3] - (0, 0, lynxmotion.D1), axis=1).max()) < 1e-9",
       "sample 18 angles per joint with a4 = 0.15 m"]
    - ["below_long is the share of the 18-sample workspace below the table",
       "abs(float(below_long) - (dh.chain_transform(lynxmotion.ALPHA, np.where(np.arange(5) == 3, 0.15, lynxmotion.A), lynxmotion.D, lynxmotion.workspace_configurations(samples=18))[:, 2, 3] < 0).mean()) < 1e-12",
       "z below 0"]

ex-every-branch:
  points: 1
  answer: |
    q_ex = ...     # ik_batch's solutions for the target, shape (1, 4, 5)
    broken = ...   # for each label of lynxmotion.IK_BRANCHES, the list of joints out of
                   # their limits, named "q1" ... "q5"
  tests:
    - ["q_ex holds the four branches of one target", "np.shape(q_ex) == (1, 4, 5)",
       "lynxmotion.ik_batch(target[None], pitch).q"]
    - ["every branch reaches the target",
       "bool(np.allclose(lynxmotion.position(np.asarray(q_ex)[0]), [0.03, 0.03, 0.32], atol=1e-9))",
       "the target is (0.03, 0.03, 0.32) m, the pitch 30 degrees"]
    - ["broken names every branch once", "sorted(broken) == sorted(lynxmotion.IK_BRANCHES)",
       "a dict keyed by the labels of lynxmotion.IK_BRANCHES"]
    - ["broken lists joint names", "all(isinstance(j, str) and j in ('q1', 'q2', 'q3', 'q4', 'q5') for v in broken.values() for j in v)",
       "name the joints q1 ... q5"]
  hidden:
    - ["the joints out of their limits, branch by branch",
       "broken == {'forward, elbow up': ['q4'], 'forward, elbow down': ['q3'], **{k: v for k, v in broken.items() if k not in ('forward, elbow up', 'forward, elbow down')}} and all('q1' in broken[k] for k in lynxmotion.IK_BRANCHES[2:])",
       "compare each angle with lynxmotion.LIMITS"]
    - ["each list is what the limits say",
       "all(broken[k] == [f'q{j + 1}' for j in np.flatnonzero((q < lynxmotion.LIMITS[:, 0] - 1e-12) | (q > lynxmotion.LIMITS[:, 1] + 1e-12))] for k, q in zip(lynxmotion.IK_BRANCHES, np.asarray(q_ex)[0], strict=True))",
       "a joint at its limit is within it"]

ex-where-m-fails:
  points: 2
  answer: |
    offset = ...   # the sweep's waist angles where m is more than 1 mm off, in degrees from 90
    below = ...    # the band's lower edge in closed form, in degrees below 90
    above = ...    # the band's upper edge in closed form, in degrees above 90
  tests:
    - ["below and above are positive angles of less than a degree",
       "0 < float(below) < 1 and 0 < float(above) < 1",
       "measure each edge in degrees from 90 degrees"]
    - ["the band is not centred on 90 degrees",
       "float(above) > float(below)",
       "c1 comes from the same noisy p_x: the two errors add on one side and partly cancel on the other"]
    - ["the sweep's band and the closed form agree",
       "abs(-float(np.min(offset)) - float(below)) < 2e-5 and abs(float(np.max(offset)) - float(above)) < 2e-5",
       "sweep q1 finely enough (steps of 1e-5 degrees) around 90 degrees"]
  hidden:
    - ["below is the closed form for a 1 micrometre error and a 1 mm tolerance",
       "abs(float(below) - np.degrees(np.arcsin(1e-6 * (lynxmotion.D5 - 1e-3) / (1e-3 * np.hypot(*lynxmotion.fk(np.radians([90, 60, -90, -60, 0]))[:2, 3]))))) < 1e-9",
       "m - (rho - d5) = d5 delta / (rho c1 + delta)"]
    - ["above is the closed form for a 1 micrometre error and a 1 mm tolerance",
       "abs(float(above) - np.degrees(np.arcsin(1e-6 * (lynxmotion.D5 + 1e-3) / (1e-3 * np.hypot(*lynxmotion.fk(np.radians([90, 60, -90, -60, 0]))[:2, 3]))))) < 1e-9",
       "m - (rho - d5) = d5 delta / (rho c1 + delta)"]

ex-back-family:
  points: 2
  answer: |
    q_pose = ...       # (1000, 5) random postures within the joint limits
    mirrored = ...     # your map applied to a forward solution of fk(q_pose[-1])
    worst_map = ...    # largest error of your map over the poses, in rad
    worst_pose = ...   # largest error of the pose of every solution of ik_pose
  tests:
    - ["q_pose holds a thousand postures within the limits",
       "np.shape(q_pose) == (1000, 5) and bool(lynxmotion.within_limits(q_pose).all())",
       "draw uniformly between lynxmotion.LIMITS[:, 0] and LIMITS[:, 1]"]
    - ["mirrored is a posture", "np.shape(mirrored) == (5,)",
       "five joint angles"]
    - ["worst_map and worst_pose are errors of at most 1e-9 rad",
       "0 <= float(worst_map) < 1e-9 and 0 <= float(worst_pose) < 1e-9",
       "the map holds exactly, up to rounding: if yours does not, think of the arm turned round"]
  hidden:
    - ["mirrored puts the gripper where the last pose has it",
       "bool(np.abs(lynxmotion.fk(np.asarray(mirrored)) - lynxmotion.fk(np.asarray(q_pose)[-1])).max() < 1e-9)",
       "the same pose"]
    - ["mirrored turns the waist round",
       "abs(dh.wrap(np.asarray(mirrored)[0] - np.asarray(q_pose)[-1, 0] - np.pi)) < 1e-9",
       "q1 + pi"]

ex-horizontal-reach:
  points: 3
  answer: |
    near = ...          # the nearest reachable x on the line, found on the grid, in m
    far = ...           # the farthest
    near_closed = ...   # both ends in closed form
    far_closed = ...
  tests:
    - ["near is nearer than far", "0 <= float(near) < float(far)",
       "the smallest and the largest reachable x of the grid"]
    - ["the grid and the closed forms agree",
       "abs(float(near) - float(near_closed)) <= 2e-5 and abs(float(far) - float(far_closed)) <= 2e-5",
       "a grid step of 1e-5 m; which joint limit sets the near end?"]
  hidden:
    - ["the far end is the stretched arm", "abs(float(far_closed) - 0.3) < 1e-12",
       "d5 + a3 + a4"]
    - ["the near end is the elbow's limit", "abs(float(near_closed) - (0.1 + 0.1 * np.sqrt(2 - np.sqrt(2)))) < 1e-12",
       "the elbow folded to -135 degrees"]

ex-quintic-velocities:
  points: 1
  answer: |
    coefficients = ...   # c0 ... c5 of q(t) = c0 + c1 t + ... + c5 t^5
  tests:
    - ["six coefficients", "np.shape(coefficients) == (6,)",
       "solve the 6 x 6 system with np.linalg.solve"]
    - ["q starts at 0 and ends at 1 rad",
       "bool(np.allclose(np.polynomial.polynomial.polyval([0.0, 2.0], coefficients), [0.0, 1.0]))",
       "the rows of the positions at t = 0 and t = T"]
  hidden:
    - ["the velocities at both ends", "bool(np.allclose(np.polynomial.polynomial.polyval([0.0, 2.0], np.polynomial.polynomial.polyder(coefficients)), [0.5, -0.5]))",
       "the velocity rows"]
    - ["no acceleration at both ends", "bool(np.allclose(np.polynomial.polynomial.polyval([0.0, 2.0], np.polynomial.polynomial.polyder(coefficients, 2)), 0))",
       "the acceleration rows"]
    - ["the same polynomial as trajectory.quintic",
       "bool(np.abs(np.polynomial.polynomial.polyval(np.linspace(0, 2, 201), coefficients) - trajectory.quintic(0.0, 1.0, 2.0, np.linspace(0, 2, 201), qd0=0.5, qd1=-0.5).q[:, 0]).max() < 1e-12)",
       "compare on a fine grid"]

ex-blend-acceleration:
  points: 1
  answer: |
    d_first = ...    # the length of the chapter's first segment, in m
    triangle = ...   # trajectory.blend_profile of that segment at u = 0.1 m/s, r = 1
  capture:
    triangle: "dict(qd=np.asarray(triangle.qd, dtype=float), qdd=np.asarray(triangle.qdd, dtype=float))"
  rebuild:
    triangle: "record(triangle)"
  tests:
    - ["d_first is a length", "float(d_first) > 0",
       "the distance between the first two via points"]
    - ["triangle is a blend profile with its acceleration",
       "hasattr(triangle, 'qdd') and hasattr(triangle, 'qd')",
       "what trajectory.blend_profile returns"]
    - ["its peak acceleration is u^2 r / d",
       "bool(np.isclose(np.max(triangle.qdd), 0.1**2 * 1.0 / float(d_first)))",
       "r = 1, u = 0.1 m/s"]
  hidden:
    - ["d_first is the first segment of the chapter's path",
       "abs(float(d_first) - np.hypot(0.05, 0.05)) < 1e-12",
       "from (0.2, 0.10, 0.10) to (0.2, 0.05, 0.15)"]
    - ["at r = 1 the speed touches u at one instant at most",
       "int(np.isclose(np.asarray(triangle.qd)[:, 0], 0.1).sum()) <= 1 and float(np.max(triangle.qd)) <= 0.1 + 1e-12",
       "a triangle, no cruise"]
    - ["triangle is trajectory.blend_profile of the first segment",
       "np.shape(triangle.qd) == np.shape((ref := trajectory.blend_profile(np.hypot(0.05, 0.05), 0.1, 1.0)).qd) and np.shape(triangle.qdd) == np.shape(ref.qdd) and bool(np.allclose(triangle.qd, ref.qd, rtol=1e-9, atol=1e-12 * 0.1) and np.allclose(triangle.qdd, ref.qdd, rtol=1e-9, atol=1e-12 * np.max(np.abs(ref.qdd))))",
       "u = 0.1 m/s, r = 1, the default samples"]

ex-branch-flip:
  points: 2
  answer: |
    back_until = ...     # the line parameter s (0 at the start, 1 at the end) up to which the back family's solution is within the limits
    forward_from = ...   # the s from which the forward family's solution is
    jump_deg = ...       # the change of q1, q2, q3, q4 between the two postures where they hand over, in degrees
    refused = ...        # True when arm_paths.line_trajectory refuses the line
  tests:
    - ["back_until and forward_from are points of the line",
       "0 <= float(back_until) <= 1 and 0 <= float(forward_from) <= 1",
       "s runs from 0 at the start to 1 at the end"]
    - ["refused is a truth value", "isinstance(refused, (bool, np.bool_))",
       "try the call and catch its ValueError"]
  hidden:
    - ["the two families hand over where the line crosses x = 0",
       "abs(float(back_until) - 0.5) <= 2e-3 and abs(float(forward_from) - 0.5) <= 2e-3",
       "behind the base axis only the back family is within the limits, in front only the forward one"]
    - ["every joint changes where they hand over, the waist by half a turn",
       "np.shape(jump_deg) == (4,) and bool(np.allclose(np.abs(np.asarray(jump_deg, dtype=float)), np.degrees(np.abs(np.diff(lynxmotion.ik_batch(np.array([[0.0, 0.06, 0.3]]), np.radians(-30)).q[0][[0, 2], :4], axis=0)))[0], atol=0.5))",
       "compare the two solutions within the limits at the middle of the line, joint by joint"]
    - ["line_trajectory refuses the line", "refused is True or refused is np.True_",
       "no solution within the limits continues along the whole line"]

ex-bigger-sphere:
  points: 3
  answer: |
    plan_big = ...   # arm_paths.plan_around's plan round the sphere of radius 1.5 cm
    sampled = ...    # the planned path's clearance from points sampled along every link, in m
    plan_2cm = ...   # the plan for a radius of 2 cm
  capture:
    plan_big: "dict(status=str(plan_big.status), corners=np.asarray(plan_big.corners, dtype=float), path=None if plan_big.path is None else dict(q=np.asarray(plan_big.path.q, dtype=float)))"
    plan_2cm: "dict(status=str(plan_2cm.status), corners=np.asarray(plan_2cm.corners, dtype=float), path=None if plan_2cm.path is None else dict(q=np.asarray(plan_2cm.path.q, dtype=float)))"
  rebuild:
    plan_big: "record(plan_big)"
    plan_2cm: "record(plan_2cm)"
  tests:
    - ["plan_big and plan_2cm are plans", "hasattr(plan_big, 'status') and hasattr(plan_2cm, 'status')",
       "what arm_paths.plan_around returns"]
    - ["sampled is a clearance above the margin", "0.005 <= float(sampled) < 0.1",
       "the smallest distance of a sampled link point from the sphere's surface"]
  hidden:
    - ["the 1.5 cm sphere is passed with a detour", "plan_big.status == 'detoured'",
       "one sphere on the middle of the second segment"]
    - ["the detour's corner is above the segment", "len(plan_big.corners) == 6 and float(plan_big.corners[2, 2]) > 0.15",
       "the corner above the midpoint"]
    - ["sampled is an upper bound, close, of the exact clearance",
       "0 <= float(sampled) - arm_paths.arm_clearance(plan_big.path.q, [obstacles.Sphere((0.2, 0.025, 0.125), 0.015)]).min() < 1e-4",
       "sample every link finely"]
    - ["no detour for 2 cm", "plan_2cm.status == 'no detour'",
       "the bounded search finds none"]

ex-leg-by-hand:
  points: 1
  answer: |
    PP_1 = ...   # leg A's platform joint (x, y), in mm
    e_1 = ...    # its distance from the base joint PB_1, in mm
    c_1 = ...    # the direction of PP_1 - PB_1, in rad
    d_1 = ...    # the angle from the law of cosines, in rad
  tests:
    - ["PP_1 is a point", "np.shape(PP_1) == (2,)", "two coordinates in mm"]
    - ["e_1 is the distance of PP_1 from PB_1",
       "np.shape(PP_1) == (2,) and abs(float(e_1) - np.linalg.norm(np.subtract(PP_1, parallel.Planar3RRR().base[0]))) < 1e-9",
       "e_1 = |PP_1 - PB_1|"]
    - ["c_1 + d_1 and c_1 - d_1 are robot.ik's two angles",
       "bool(np.allclose(np.sort([float(c_1) + float(d_1), float(c_1) - float(d_1)]), np.sort(parallel.Planar3RRR().ik([300.0, 150.0, np.radians(10)]).theta[0]), atol=1e-9))",
       "phi_1 = alpha + 30 degrees; cos d_1 = (S^2 + e_1^2 - L^2) / (2 S e_1)"]
  hidden:
    - ["PP_1 is the platform joint of leg A",
       "np.shape(PP_1) == (2,) and bool(np.allclose(PP_1, np.array([300.0, 150.0]) - 130.0 * np.array([np.cos(np.radians(40)), np.sin(np.radians(40))]), atol=1e-9))",
       "r = 130 mm at 40 degrees"]
    - ["d_1 is the law of cosines' angle", "0 < float(d_1) < np.pi",
       "arccos"]

ex-stretched-leg:
  points: 2
  answer: |
    distance = ...   # the distance of the platform's centre from PB_1 where leg A is straight, in mm
    theta_s = ...    # robot.ik's angles there, shape (3, 2)
    B_s = ...        # the matrix B there (robot.jacobians), 3 x 3
  tests:
    - ["distance is a length", "float(distance) > 0", "in mm from PB_1 = (0, 0)"]
    - ["theta_s holds two branches per leg", "np.shape(theta_s) == (3, 2)",
       "robot.ik(...).theta"]
    - ["B_s is 3 x 3", "np.shape(B_s) == (3, 3)", "the second matrix of robot.jacobians"]
  hidden:
    - ["the leg is straight at S + L + r", "abs(float(distance) - 430.0) < 1e-9",
       "the platform joint lies r from the centre toward PB_1"]
    - ["leg A's branches coincide there", "abs(float(theta_s[0][0]) - float(theta_s[0][1])) < 1e-6",
       "d_1 = 0"]
    - ["B is singular there", "abs(np.linalg.det(np.asarray(B_s, dtype=float))) < 1e-6 * np.abs(np.asarray(B_s, dtype=float)).max() ** 3",
       "leg A's entry vanishes"]

ex-small-platform:
  points: 2
  answer: |
    area_small = ...        # the workspace's area at alpha = 0 for r = 100 mm, in mm^2
    alpha_max_small = ...   # its largest orientation in closed form, in rad
  tests:
    - ["area_small is an area smaller than the chapter's robot's",
       "0 < float(area_small) < parallel.Planar3RRR().workspace(0.0).area",
       "Planar3RRR(r=100.0).workspace(0.0).area"]
    - ["alpha_max_small is an angle between 0 and 180 degrees",
       "0 < float(alpha_max_small) < np.pi",
       "the workspace is empty once the three annuli's centres are more than S + L from the centroid"]
  hidden:
    - ["area_small is the grid's area", "abs(float(area_small) - parallel.Planar3RRR(r=100.0).workspace(0.0).area) < 1e-6",
       "the chapter's grid"]
    - ["alpha_max_small is the closed form", "abs(float(alpha_max_small) - np.arccos((290.0**2 + 100.0**2 - 300.0**2) / (2 * 290.0 * 100.0))) < 1e-9",
       "law of cosines"]
    - ["the workspace is empty just beyond it", "parallel.Planar3RRR(r=100.0).workspace(float(alpha_max_small) + np.radians(0.1), 0.2).area == 0",
       "confirm with the grid"]

ex-equal-links:
  points: 3
  answer: |
    area_equal = ...     # the workspace's area at alpha = 0 with S = L = 150 mm, in mm^2
    exact_region = ...   # the exact workspace as a shapely polygon
  capture:
    exact_region: "exact_region.wkb_hex"
  rebuild:
    exact_region: "shapely.from_wkb(exact_region)"
  tests:
    - ["area_equal is larger than the chapter's robot's",
       "float(area_equal) > parallel.Planar3RRR().workspace(0.0).area",
       "with equal links a leg folds onto its base joint"]
    - ["exact_region is a shapely geometry", "hasattr(exact_region, 'area') and hasattr(exact_region, 'length')",
       "intersect the regions the three legs reach"]
    - ["the grid's area agrees with the polygon's within the grid's resolution",
       "abs(float(area_equal) - exact_region.area) <= exact_region.length * 1.0",
       "the grid's step is 1 mm"]
  hidden:
    - ["area_equal is the grid's area", "abs(float(area_equal) - parallel.Planar3RRR(S=150.0, L=150.0).workspace(0.0).area) < 1e-6",
       "Planar3RRR(S=150.0, L=150.0)"]
    - ["exact_region is the intersection of three disks of 300 mm",
       "abs(exact_region.area - shapely.intersection_all([shapely.Point(*c).buffer(300.0, quad_segs=512) for c in parallel.Planar3RRR().base + parallel.Planar3RRR().r * np.stack([np.cos(parallel.PHI_OFFSETS), np.sin(parallel.PHI_OFFSETS)], axis=1)]).area) < 5.0",
       "centres PB_i + r (cos phi_i, sin phi_i)"]

ex-square-endpoints:
  points: 1
  answer: |
    ends_sq = ...   # the endpoints O_i that bug.endpoints finds, one (x, y) per row
  tests:
    - ["ends_sq holds two points", "np.shape(ends_sq) == (2, 2)",
       "one interval of continuity has two ends"]
    - ["both lie on the square's outline",
       "bool(max(shapely.Polygon([(2, -0.5), (3, -0.5), (3, 0.5), (2, 0.5)]).boundary.distance(shapely.Point(p)) for p in np.asarray(ends_sq)) < 1e-9)",
       "the square is [2, 3] x [-0.5, 0.5]"]
  hidden:
    - ["they are the near corners, up to the rays' spacing",
       "bool(np.abs(np.asarray(ends_sq)[np.argsort(np.asarray(ends_sq)[:, 1])] - [(2, -0.5), (2, 0.5)]).max() < np.hypot(2, 0.5) * 2 * np.pi / 360)",
       "the silhouette corners"]

ex-wall-shortest:
  points: 2
  answer: |
    closed = ...   # the shortest safe length round the wall, in closed form
  tests:
    - ["closed is longer than the straight line and shorter than twice it",
       "10 < float(closed) < 20", "tangents, arcs and the top edge"]
    - ["closed is bug.shortest_path's length or a hair above it",
       "0 <= float(closed) - bug.shortest_path(bug.wall_world().obstacles, bug.wall_world().start, bug.wall_world().goal, safety=0.1).length < 1e-4",
       "two tangents, two arcs of radius rho and the top edge; the arcs turn through atan2(3, dx) + arcsin(rho / d)"]
  hidden:
    - ["closed is the tangent-arc-edge length",
       "abs(float(closed) - (np.sqrt(25 - 0.01) + 0.1 * (np.arctan2(3, 4) + np.arcsin(0.1 / 5)) + 1 + 0.1 * (np.arctan2(3, 5) + np.arcsin(0.1 / np.sqrt(34))) + np.sqrt(34 - 0.01))) < 1e-9",
       "d_1 = 5, d_2 = sqrt(34)"]

ex-tb-longer-than-bug2:
  points: 2
  answer: |
    loser = ...        # the seed of the chapter's world where Tangent Bug (R = 1) loses most to Bug2
    tb_loser = ...     # Tangent Bug's run there, R = 1, step 0.1 (a BugResult)
    bug2_loser = ...   # Bug2's run there, step 0.1
  capture:
    tb_loser: "dict(reached=bool(tb_loser.reached), length=float(tb_loser.length))"
    bug2_loser: "dict(reached=bool(bug2_loser.reached), length=float(bug2_loser.length))"
  rebuild:
    tb_loser: "record(tb_loser)"
    bug2_loser: "record(bug2_loser)"
  tests:
    - ["tb_loser and bug2_loser are runs that reach the goal",
       "bool(tb_loser.reached and bug2_loser.reached)",
       "bug.run_planners(bug.random_world(loser), [...], step=0.1)"]
    - ["Tangent Bug is the longer of the two there", "bool(tb_loser.length > bug2_loser.length)",
       "take the seed where the difference is largest"]
  hidden:
    - ["the runs are those of seed loser",
       "(lambda r: abs(r['TB R=1'].length - tb_loser.length) < 1e-9 and abs(r['Bug2'].length - bug2_loser.length) < 1e-9)(bug.run_planners(bug.random_world(int(loser)), ['TB R=1', 'Bug2'], step=0.1))",
       "run both on bug.random_world(loser) with step=0.1"]
    - ["loser is the seed of the chapter's worlds where Tangent Bug (R = 1) loses most to Bug2",
       "int(loser) == int(bug.run_experiment(range(1000, 1200), ['TB R=1', 'Bug2'], step=0.1, workers=1).worst('TB R=1', than='Bug2', k=1)[0])",
       "the largest excess of its ratio to the shortest path over Bug2's, in the chapter's 200 worlds"]

ex-range-study:
  points: 3
  answer: |
    table_s = ...    # the path lengths over the shortest, one row per range (0.5, 1, 2, inf), one column per world (seeds 200 to 207)
    inf_wins = ...   # the share of the worlds where the unlimited sensor is best, ties included
  tests:
    - ["table_s has four ranges by eight worlds", "np.shape(table_s) == (4, 8)",
       "rows R = 0.5, 1, 2, inf; columns the seeds 200 to 207"]
    - ["no path is shorter than the shortest safe path", "bool(np.min(table_s) >= 1 - 1e-9)",
       "divide each length by bug.shortest_path's"]
    - ["inf_wins is a share", "0 <= float(inf_wins) <= 1", "a number of worlds over eight"]
  hidden:
    - ["inf_wins is the share table_s gives", "abs(float(inf_wins) - np.mean(np.asarray(table_s)[-1] <= np.asarray(table_s).min(axis=0) + 1e-9)) < 1e-12",
       "ties included"]
    - ["no range alone is best on every world", "(lambda t: len(set(t.argmin(axis=0)[np.isclose(t, t.min(axis=0), rtol=0, atol=1e-9).sum(axis=0) == 1].tolist())) > 1)(np.asarray(table_s))",
       "compare column by column; a world where ranges tie crowns none"]
    - ["the first world's ratio at R = 1",
       "(lambda w: abs(float(table_s[1][0]) - bug.tangent_bug(w.obstacles, w.start, w.goal, step=0.1, sensor_range=1.0).length / bug.shortest_path(w.obstacles, w.start, w.goal).length) < 1e-9)(bug.World(tuple(bug.random_obstacles((1, 2), (7, 6), 6, seed=200)), (1, 2), (7, 6)))",
       "seed 200, step 0.1"]
