# HTask 1 (thesis 10.1.2): the person gives Floka the object, however they like.
task: 1
name: random_give
description: "Give Floka the object."
giver: human
initiative: human
persona: mix
transfer: random
start_distance: 2.5
duration: 25
seed: 101
