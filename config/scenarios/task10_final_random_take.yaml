# HTask 10: the same as HTask 2, after all the others.
task: 10
name: final_random_take
description: "Take the object from Floka."
giver: robot
initiative: human
persona: mix
transfer: random
start_distance: 2.5
duration: 25
seed: 110
