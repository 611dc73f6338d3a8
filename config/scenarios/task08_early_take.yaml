# HTask 8: take as early as possible (in-motion handover, the expert shortcut).
task: 8
name: early_take
description: "Take the object as early as possible."
giver: robot
initiative: human
persona: mix
transfer: early
start_distance: 2.5
duration: 25
seed: 108
