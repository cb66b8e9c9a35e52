format: jb-book
root: intro
parts:
  - caption: "Part I: the Lynxmotion AL5B serial arm"
    numbered: true
    chapters:
      - file: chapters/01_forward_kinematics
      - file: chapters/02_inverse_kinematics
      - file: chapters/03_trajectory_planning
  - caption: "Part II: the planar 3-RRR parallel robot"
    numbered: true
    chapters:
      - file: chapters/04_parallel_robot
  - caption: "Part III: motion planning for a mobile robot"
    numbered: true
    chapters:
      - file: chapters/05_tangent_bug
  - caption: Appendix
    chapters:
      - file: appendix/exercises
      - file: appendix/errata
      - file: appendix/references
      - file: appendix/lib_reference
