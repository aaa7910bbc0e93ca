"""Run by install.cmake: the package imported from the install prefix given as argv[1] works there."""
import os
import sys

import numpy as np

import halleyvs

site = os.path.realpath(sys.argv[1])
where = os.path.realpath(halleyvs._halleyvs.__file__)
assert where.startswith(site + os.sep), f"imported {where}, not from {site}"
L = halleyvs.point_interaction_matrix(0.1, -0.2, 0.5)
assert L.shape == (2, 6) and L[0, 0] == -2.0, L
r = halleyvs.run_servo(halleyvs.paper_scenario(), "Ki", iterations=5)
assert len(r.rows["iter"]) == 5 and np.all(r.rows["iter"] == np.arange(5)), r.rows["iter"]
print(f"halleyvs {halleyvs.__version__} from {where}: ok")
