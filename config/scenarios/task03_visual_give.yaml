# HTask 3: hold the object out, no force; only the visual trigger can see the handover.
task: 3
name: visual_give
description: "Give the object by holding it out to the robot."
giver: human
initiative: human
persona: mix
transfer: hold
start_distance: 2.5
duration: 25
seed: 103
