# HTask 2: the person takes the object from Floka, however they like.
task: 2
name: random_take
description: "Take the object from Floka."
giver: robot
initiative: human
persona: mix
transfer: random
start_distance: 2.5
duration: 25
seed: 102
