# Chapter order of the book. Every chapter is executed at build time.
format: jb-book
root: book/intro
parts:
  - caption: Foundations
    chapters:
      - file: book/rigid_motions
  - caption: From capture to ellipsoid
    chapters:
      - file: book/capture
      - file: book/conics
      - file: book/ellipsoid_fit
  - caption: Joints in SE(3)
    chapters:
      - file: book/planar_joints
      - file: book/ellipsoid_joint
  - caption: Kinematics
    chapters:
      - file: book/jacobian
      - file: book/inverse_kinematics
      - file: book/fair_test
      - file: book/real_captures
  - caption: Reference
    chapters:
      - file: book/errata
      - file: book/equations
      - file: book/instructors
