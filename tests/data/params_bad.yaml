object:
  mass: -0.2
  raduis: 0.02
model:
  collision:
    padding: thick
