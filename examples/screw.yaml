kinedyn: 1
name: screwarm
description: A turntable on a lead screw (helical joint) carrying a two-link horizontal arm (HRR); made-up data.
source: >-
  An illustration of the helical (screw) joint, not a real product: every
  number below is an ASSUMPTION. Joint 1 is a turntable on a vertical lead
  screw of lead 20 mm per turn, so it rises pitch = 0.02 / (2 pi) m per radian
  as it turns; joints 2 and 3 are a shoulder and an elbow about vertical axes.
  The links are uniform rods (inertia m l^2 / 12 about the com).
convention: standard
gravity: [0, 0, -9.81]
task: xyz                           # three joints: the tool's position
joints:
  - name: screw
    type: helical
    pitch: 0.0031830988618379067    # m/rad: 20 mm per turn
    a: 0.3
    alpha: 0
    d: 0.4                          # height of the arm at q1 = 0
    theta: 0
    qlim: [-2pi, 2pi]               # one turn either way: the table moves 20 mm up or down
    link: {mass: 4.0, com: [-0.15, 0, 0], inertia: {xx: 0.002, yy: 0.03, zz: 0.03}}
  - name: shoulder
    type: R
    a: 0.25
    qlim: [-150deg, 150deg]
    link: {mass: 2.0, com: [-0.125, 0, 0], inertia: {xx: 0.001, yy: 0.0104, zz: 0.0104}}
  - name: elbow
    type: R
    a: 0.15
    qlim: [-150deg, 150deg]
    link: {mass: 1.0, com: [-0.075, 0, 0], inertia: {xx: 0.0005, yy: 0.0019, zz: 0.0019}}
configs:
  ready: [pi, pi/4, -pi/2]          # half a turn up the screw (10 mm), the arm bent
