# HTask 5: push the object into the robot's hand (contact detection by force).
task: 5
name: pushing_give
description: "Give the object by pushing it into the hand."
giver: human
initiative: human
persona: mix
transfer: push
start_distance: 2.5
duration: 25
seed: 105
