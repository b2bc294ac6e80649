name: ur10e_mod
convention: modified
joints:
  - {alpha: 0, a: 0, d: 0.1807}
  - {alpha: pi/2, a: 0, d: 0}
  - {alpha: 0, a: -0.6127, d: 0}
  - {alpha: 0, a: -0.57155, d: 0.17415}
  - {alpha: pi/2, a: 0, d: 0.11985}
  - {alpha: -pi/2, a: 0, d: 0.11655}
