# HTask 4: take the object without pulling on it.
task: 4
name: visual_take
description: "Take the object from Floka without pulling on it."
giver: robot
initiative: human
persona: mix
transfer: hold
start_distance: 2.5
duration: 25
seed: 104
