# HTask 7: give as early as possible; the transfer may happen while the arm still moves.
task: 7
name: early_give
description: "Give the object as early as possible."
giver: human
initiative: human
persona: mix
transfer: early
start_distance: 2.5
duration: 25
seed: 107
