"""Copies of network files with every neuron's delay set to 0 (docs/results/
evolution-that-sees.md, "Do the evolved delays make the zig-zag?").

    PYTHONPATH=src python docs/results/sees-scripts/zero_delays.py OUTDIR FILE [FILE ...]

writes OUTDIR/<round>_<seed>_orig.evb (the network as loaded) and _zero.evb (the same
network, delays 0) for each FILE (a study's RUN/best/best_GGGG.evb); then
`evbots diagnose OUTDIR/X.evb --against kb --world test3 --seed 7 --json` for each.
"""

import dataclasses
import sys
from pathlib import Path

import numpy as np

from evbots.evaluation.controller_spec import load_controller
from evbots.networks.files import save_networks

out = Path(sys.argv[1])
for f in sys.argv[2:]:
    net = load_controller(f)
    net = getattr(net, "network", net)
    tag = f.split("studies/")[-1].split("/")[0] + "_" + f.split("seed_")[1][:3]
    save_networks(out / f"{tag}_orig.evb", [net])
    save_networks(out / f"{tag}_zero.evb", [dataclasses.replace(net, delays=np.zeros_like(net.delays))])
