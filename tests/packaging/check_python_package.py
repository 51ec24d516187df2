"""The installed Python package on its own: imported from the prefix the packaging test names
(PYTHONPATH), it steps a scene and says where it was imported from."""

import sys

import interphase

sim = interphase.Simulation.from_file(sys.argv[1], threads=1)
sim.step(100)
assert sim.steps_done == 100 and len(sim.positions) == len(sim)
print(interphase.__file__, interphase.__version__, sim.steps_done)
