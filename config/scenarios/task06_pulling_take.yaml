# HTask 6: pull the object out of the robot's hand.
task: 6
name: pulling_take
description: "Take the object by pulling it out of the hand."
giver: robot
initiative: human
persona: mix
transfer: pull
start_distance: 2.5
duration: 25
seed: 106
