# A painting arm with a 60-degree offset wrist (approximation of the hollow-wrist painting robots:
# elbow arm, then wrist axes at 60 degrees with an offset between them)
name: painter60
joints:
  - {a: 0.15, alpha: pi/2, d: 0.50}
  - {a: 0.90, alpha: 0, d: 0}
  - {a: 0.10, alpha: pi/2, d: 0}
  - {a: 0, alpha: pi/3, d: 0.80}
  - {a: 0, alpha: -pi/3, d: 0.12}
  - {a: 0, alpha: 0, d: 0.15}
