# @package _global_
# Self-assembly with marXbots: IR, camera and traction; wheels and the gripper.
defaults:
  - /robot: marxbot
  - /task: assembly
  - override /engine: dynamic   # gripping is contact physics
  - _self_

task:
  sensors:
    - name: infrared
      sites: [ir0, ir2, ir4, ir6, ir8, ir10, ir12, ir14, ir16, ir18, ir20, ir22]
      range: 0.1
      saturation: 0.01
      rays: 1
    - {name: linear_camera, sectors: 8, fov: 360.0, range: 1.5}   # the others, in their body colour
    - {name: traction, max_force: 5.0}   # pushed, pulled or held by another robot
  actuators:
    - {name: wheels, max_speed: 0.3, torque: 0.5}
    - {name: gripper, force: 20.0}
