# HTask 9: pull the object away as the hand closes, then offer it elsewhere (regrasp recovery).
task: 9
name: regrasp_give
description: "Give Floka the object but pull it away as the robot closes the hand. Afterwards give it at a different position."
giver: human
initiative: human
persona: mix
transfer: regrasp
start_distance: 2.5
duration: 35
seed: 109
