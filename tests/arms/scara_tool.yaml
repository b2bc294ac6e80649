name: scara_tool
tool: [[1,0,0,0.05],[0,1,0,0],[0,0,1,0.02],[0,0,0,1]]
joints:
  - {type: revolute, a: 0.35, alpha: 0, d: 0.2}
  - {type: revolute, a: 0.3, alpha: pi, d: 0}
  - {type: prismatic, a: 0, alpha: 0, d: 0, limits: [0, 0.3]}
  - {type: revolute, a: 0, alpha: 0, d: 0.1}
