# @package _global_
# Aggregation with marXbots: IR, the omnidirectional camera, signals, ground sensors; wheels, LEDs, signal.
defaults:
  - /robot: marxbot
  - /task: aggregation
  - override /engine: kinematic2d   # engine=dynamic for MuJoCo physics
  - _self_

task:
  sensors:
    - name: infrared
      sites: [ir0, ir2, ir4, ir6, ir8, ir10, ir12, ir14, ir16, ir18, ir20, ir22]   # every other one of the 24
      range: 0.1
      saturation: 0.01
      rays: 1
    - {name: linear_camera, sectors: 8, fov: 360.0, range: 3.0}   # the omnidirectional camera sees the others' LEDs
    - {name: signal_receiver, sectors: 4, range: 3.0}
    - {name: ground, sites: [ground0, ground2, ground4, ground6]}   # front, left, back, right
  actuators:
    - {name: wheels, max_speed: 0.3, torque: 0.5}
    - {name: leds, channels: [red]}
    - {name: signal}
