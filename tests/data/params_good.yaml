# a valid parameter file: a subset of the registry
object:
  mass: 0.35
model:
  collision:
    padding: 0.01
